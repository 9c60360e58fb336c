#include "match/replay_summary.hpp"

#include <fmt/format.h>

#include <cmath>

#include "match/replay_reader.hpp"
#include "protocol/parse_error.hpp"

namespace kicklab::match {

namespace {

// "m:ss.ss" of a game time, as a person reads a match clock.
std::string clock(double t) {
  const int minutes = static_cast<int>(std::floor(t / 60.0));
  return fmt::format("{}:{:05.2f}", minutes, t - 60.0 * minutes);
}

std::string team_or(const std::string& name, const char* fallback) { return name.empty() ? fallback : name; }

}  // namespace

ReplaySummarizer::ReplaySummarizer(std::string file) { summary_.file = std::move(file); }

void ReplaySummarizer::add(const std::string& message, std::size_t line) {
  const auto& p = decoder_.predicates();
  const bool first = summary_.frames == 0;
  const int left_before = p.score_left;
  const int right_before = p.score_right;
  const int half_before = p.half;
  const std::string mode_before(p.play_mode_name());
  protocol::MonitorDecoder::Kind kind{};
  try {
    kind = decoder_.apply(message);
  } catch (const protocol::ParseError& e) {
    throw ReplayError(summary_.file, line, std::string("not a monitor message: ") + e.what());
  }
  ++summary_.frames;
  if (kind == protocol::MonitorDecoder::Kind::FullState) ++summary_.full_states;
  const double t = p.time;
  if (first) summary_.start_time = t;
  summary_.end_time = t;
  // A score that goes up is a goal of that side at this frame's time (the referee's Goal_X frame). A score
  // set lower by the trainer is no goal; the final score is what the last frame says.
  for (int g = left_before; g < p.score_left; ++g) summary_.goals.push_back({t, protocol::Side::Left, 0});
  for (int g = right_before; g < p.score_right; ++g) summary_.goals.push_back({t, protocol::Side::Right, 0});
  summary_.score_left = p.score_left;
  summary_.score_right = p.score_right;
  const std::string mode(p.play_mode_name());
  if (first || mode != mode_before) summary_.play_modes.push_back({t, mode});
  if (first || p.half != half_before) summary_.halves.push_back({t, p.half});
  for (const auto& f : p.fouls) summary_.fouls.push_back({t, f});
  summary_.team_left = p.team_left;
  summary_.team_right = p.team_right;
}

ReplaySummary summarize_replay(const std::filesystem::path& file) {
  ReplayReader reader(file);
  ReplaySummarizer summarizer(file.string());
  while (auto message = reader.next()) summarizer.add(*message, reader.line());
  if (summarizer.summary().frames == 0) throw ReplayError(file, 0, "no monitor messages");
  return summarizer.summary();
}

std::string to_text(const ReplaySummary& s) {
  const std::string left = team_or(s.team_left, "(left)");
  const std::string right = team_or(s.team_right, "(right)");
  std::string out = fmt::format("{}\n{} {} - {} {}\n", s.file, left, s.score_left, s.score_right, right);
  out += fmt::format("duration {:.2f} s of game time ({} to {}), {} frames ({} full states)\n", s.duration(),
                     clock(s.start_time), clock(s.end_time), s.frames, s.full_states);
  out += fmt::format("goals ({}):\n", s.goals.size());
  for (const auto& g : s.goals) {
    out += fmt::format("  {:>9}  {:<5}  {}\n", clock(g.time), protocol::side_name_lower(g.team),
                       g.team == protocol::Side::Left ? left : right);
  }
  out += "halves:\n";
  for (const auto& h : s.halves) out += fmt::format("  {:>9}  half {}\n", clock(h.time), h.half);
  out += fmt::format("play modes ({} changes):\n", s.play_modes.size());
  for (const auto& m : s.play_modes) out += fmt::format("  {:>9}  {}\n", clock(m.time), m.mode);
  if (!s.fouls.empty()) {
    out += fmt::format("fouls ({}):\n", s.fouls.size());
    for (const auto& f : s.fouls) {
      out += fmt::format("  {:>9}  type {} {} {}\n", clock(f.time), f.foul.type,
                         f.foul.team == 1 ? left : (f.foul.team == 2 ? right : "?"), f.foul.unum);
    }
  }
  return out;
}

nlohmann::json to_json(const ReplaySummary& s) {
  nlohmann::json j;
  j["file"] = s.file;
  j["team_left"] = s.team_left;
  j["team_right"] = s.team_right;
  j["score_left"] = s.score_left;
  j["score_right"] = s.score_right;
  j["goals"] = nlohmann::json::array();
  for (const auto& g : s.goals) {
    j["goals"].push_back({{"time", g.time}, {"team", protocol::side_name_lower(g.team)}, {"unum", g.unum}});
  }
  j["play_modes"] = nlohmann::json::array();
  for (const auto& m : s.play_modes) j["play_modes"].push_back({{"time", m.time}, {"mode", m.mode}});
  j["halves"] = nlohmann::json::array();
  for (const auto& h : s.halves) j["halves"].push_back({{"time", h.time}, {"half", h.half}});
  j["fouls"] = nlohmann::json::array();
  for (const auto& f : s.fouls) {
    j["fouls"].push_back({{"time", f.time},
                          {"index", f.foul.index},
                          {"type", f.foul.type},
                          {"team", f.foul.team == 1 ? "left" : (f.foul.team == 2 ? "right" : "none")},
                          {"unum", f.foul.unum}});
  }
  j["start_time"] = s.start_time;
  j["end_time"] = s.end_time;
  j["duration"] = s.duration();
  j["frames"] = s.frames;
  j["full_states"] = s.full_states;
  return j;
}

}  // namespace kicklab::match
