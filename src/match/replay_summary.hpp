#pragma once
// What happened in a replay, read from its monitor messages alone (the way a person with a viewer would
// tell): team names, final score, goals (game time and side from the score changes), the play modes over
// time, the halves, the fouls, the duration and the number of frames. rcssserver3d's monitor stream does
// not say who scored, so a goal's unum is 0.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "match/match.hpp"
#include "protocol/monitor_decoder.hpp"

namespace kicklab::match {

struct ModeChange {
  double time = 0.0;  // game time of the first frame showing the mode
  std::string mode;   // protocol name, e.g. "KickOff_Left"
};

struct HalfChange {
  double time = 0.0;
  int half = 1;
};

struct ReplayFoul {
  double time = 0.0;
  protocol::MonitorFoul foul;  // index, type, team (1 = left, 2 = right), unum
};

struct ReplaySummary {
  std::string file;
  std::string team_left;
  std::string team_right;
  int score_left = 0;
  int score_right = 0;
  std::vector<GoalEvent> goals;        // in time order, unum 0 (the stream does not carry it)
  std::vector<ModeChange> play_modes;  // the first frame's mode, then every change
  std::vector<HalfChange> halves;      // the first frame's half, then every change
  std::vector<ReplayFoul> fouls;
  double start_time = 0.0;  // game time of the first frame
  double end_time = 0.0;    // of the last frame
  double duration() const { return end_time - start_time; }
  std::size_t frames = 0;
  std::size_t full_states = 0;  // RSG frames (the others are RDS updates)
};

// Builds the summary frame by frame. Throws ReplayError naming the file and line of a message that is not
// a monitor message (not an S-expression, an update before any full state, ...).
class ReplaySummarizer {
 public:
  explicit ReplaySummarizer(std::string file = {});
  // One message; `line` is its line in the file (for the error).
  void add(const std::string& message, std::size_t line);
  const ReplaySummary& summary() const { return summary_; }
  const protocol::MonitorDecoder& decoder() const { return decoder_; }

 private:
  ReplaySummary summary_;
  protocol::MonitorDecoder decoder_;
};

ReplaySummary summarize_replay(const std::filesystem::path& file);

std::string to_text(const ReplaySummary& s);     // `kicklab replay FILE`
nlohmann::json to_json(const ReplaySummary& s);  // `kicklab replay FILE --json`

}  // namespace kicklab::match
