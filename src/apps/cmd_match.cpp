// `kicklab match`: one full game (or --games N of them on --jobs J cores) between two teams on the embedded
// simulator, printing the score, the goals and the replay path (or one JSON object with --json).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/commands.hpp"
#include "match/games.hpp"
#include "match/match.hpp"
#include "protocol/side.hpp"
#include "referee/rules.hpp"

namespace kicklab::apps {

namespace {

struct MatchArgs {
  std::string left = "stand";
  std::string right = "stand";
  std::string left_cmd;
  std::string right_cmd;
  std::string left_name;
  std::string right_name;
  int players = 11;
  std::uint64_t seed = 0;
  bool tcp = false;
  std::string physics = "exact";
  bool no_noise = false;
  std::optional<double> half_time;
  std::string rules_file;
  std::string replay;
  double replay_step = 0.04;
  bool no_replay = false;
  bool json = false;
  int games = 1;
  int jobs = 1;
  double connect_timeout = 30.0;
};

// A team's name for folder names: its name flag, else the strategy, else "cmd" for an external team.
std::string label(const std::string& name, const std::string& cmd, const std::string& strategy) {
  std::string s = !name.empty() ? name
                  : !cmd.empty() ? "cmd"
                  : strategy.ends_with(".toml") ? std::filesystem::path(strategy).stem().string()
                                                 : strategy;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return s;
}

std::filesystem::path run_folder(const MatchArgs& a, const char* kind) {
  return std::filesystem::path("runs") / fmt::format("{}-{}-vs-{}-s{}", kind,
                                                     label(a.left_name, a.left_cmd, a.left),
                                                     label(a.right_name, a.right_cmd, a.right), a.seed);
}

match::MatchConfig to_config(const MatchArgs& a) {
  match::MatchConfig c;
  c.left.strategy = a.left;
  c.right.strategy = a.right;
  if (!a.left_cmd.empty()) c.left.command = a.left_cmd;
  if (!a.right_cmd.empty()) c.right.command = a.right_cmd;
  c.left.name = a.left_name;
  c.right.name = a.right_name;
  c.left.players = a.players;
  c.right.players = a.players;
  c.seed = a.seed;
  c.tcp = a.tcp;
  c.physics = a.physics == "fast" ? sim::PhysicsMode::Fast : sim::PhysicsMode::Exact;
  c.noise = !a.no_noise;
  // rcssserver3d's rules, a file over them, then --half-time over that.
  if (!a.rules_file.empty()) {
    try {
      c.rules = referee::load_referee_rules(a.rules_file);
    } catch (const referee::RulesError& e) {
      throw CLI::ValidationError("--rules", e.what());
    }
  }
  if (a.half_time) c.rules.half_time = *a.half_time;
  c.replay_step = a.replay_step;
  c.connect_timeout_s = a.connect_timeout;
  c.progress = !a.json;
  return c;
}

std::string goal_text(const match::GoalEvent& g, const match::MatchResult& r) {
  const std::string& team = g.team == protocol::Side::Left ? r.team_left : r.team_right;
  const std::string who = g.unum > 0 ? fmt::format("#{}", g.unum) : "no player touched it";
  return fmt::format("  {:7.2f} s  {} ({}), {}", g.time, team, protocol::side_name_lower(g.team), who);
}

int play_one(const MatchArgs& a) {
  match::MatchConfig c = to_config(a);
  if (!a.no_replay) {
    const std::filesystem::path file =
        !a.replay.empty() ? std::filesystem::path(a.replay) : run_folder(a, "match") / "replay.log.gz";
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
    c.replay = file;
  }
  const match::MatchResult r = match::play_match(c);
  if (a.json) {
    fmt::print("{}\n", match::to_json(r).dump());
  } else {
    fmt::print("{} (left) {} : {} {} (right){}\n", r.team_left, r.score_left, r.score_right, r.team_right,
               r.completed ? "" : "  [INCOMPLETE: no GameOver]");
    fmt::print("seed {}, {:.2f} s of game time in {} cycles, {} foul(s)\n", r.seed, r.game_time, r.cycles,
               r.fouls);
    if (r.goals.empty()) fmt::print("goals: none\n");
    if (!r.goals.empty()) fmt::print("goals:\n");
    for (const auto& g : r.goals) fmt::print("{}\n", goal_text(g, r));
    fmt::print("wall time {:.1f} s ({:.2f}x real time)\n", r.wall_s,
               r.wall_s > 0 ? r.game_time / r.wall_s : 0.0);
    fmt::print("replay: {}\n", r.replay.empty() ? "none (--no-replay)" : r.replay);
  }
  std::fflush(stdout);
  return r.completed ? 0 : 1;
}

// The flags every game of --games repeats (run_games adds --seed, --json and --replay).
std::vector<std::string> game_flags(const MatchArgs& a) {
  std::vector<std::string> f = {"--left",
                                a.left,
                                "--right",
                                a.right,
                                "--physics",
                                a.physics,
                                "--players",
                                std::to_string(a.players),
                                "--connect-timeout",
                                fmt::format("{}", a.connect_timeout)};
  const auto add = [&f](const char* flag, const std::string& v) {
    if (!v.empty()) {
      f.push_back(flag);
      f.push_back(v);
    }
  };
  add("--left-cmd", a.left_cmd);
  add("--right-cmd", a.right_cmd);
  add("--left-name", a.left_name);
  add("--right-name", a.right_name);
  add("--rules", a.rules_file);
  add("--replay-step", fmt::format("{}", a.replay_step));
  if (a.half_time) add("--half-time", fmt::format("{}", *a.half_time));
  if (a.tcp) f.push_back("--tcp");
  if (a.no_noise) f.push_back("--no-noise");
  if (a.no_replay) f.push_back("--no-replay");
  return f;
}

int play_many(const MatchArgs& a) {
  match::GamesConfig g;
  g.games = a.games;
  g.jobs = a.jobs;
  g.first_seed = a.seed;
  g.executable = std::filesystem::read_symlink("/proc/self/exe");
  g.match_args = game_flags(a);
  if (!a.no_replay) {
    g.replay_dir = !a.replay.empty() ? std::filesystem::path(a.replay) : run_folder(a, "games");
    std::filesystem::create_directories(*g.replay_dir);
  }
  g.progress = !a.json && ::isatty(STDERR_FILENO) == 1;
  const match::GamesSummary s = match::run_games(g);
  if (a.json) {
    fmt::print("{}\n", match::to_json(s).dump());
  } else {
    for (const auto& r : s.results) {
      fmt::print("seed {:4}: {} {} : {} {}{}\n", r.seed, r.team_left, r.score_left, r.score_right,
                 r.team_right, r.completed ? "" : "  [incomplete]");
    }
    fmt::print("{} games ({} failed): goal difference {:+.3f} +- {:.3f} (left - right, mean +- s.e.)\n",
               s.games, s.failed, s.goal_diff_mean, s.goal_diff_se);
    fmt::print("left wins {}, draws {}, losses {}; wall time {:.1f} s\n", s.wins, s.draws, s.losses,
               s.wall_s);
    if (g.replay_dir) fmt::print("replays: {}\n", g.replay_dir->string());
  }
  std::fflush(stdout);
  return s.failed == 0 ? 0 : 1;
}

}  // namespace

void register_match_command(CLI::App& app) {
  auto a = std::make_shared<MatchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "match",
      "play a full game between two teams on the embedded simulator (sync mode, as fast as possible)");
  cmd->add_option("--left", a->left, "left built-in team (a strategy: data/teams/<name>.toml, or a team file's path *.toml)")
      ->capture_default_str();
  cmd->add_option("--right", a->right, "right built-in team")->capture_default_str();
  cmd->add_option("--left-cmd", a->left_cmd,
                  "external left team: a command run once per player by /bin/sh, with {host} {port} {unum} "
                  "{team} replaced");
  cmd->add_option("--right-cmd", a->right_cmd, "external right team (as --left-cmd)");
  cmd->add_option("--left-name", a->left_name,
                  "left team name ({team} of --left-cmd; default: the strategy)");
  cmd->add_option("--right-name", a->right_name, "right team name");
  cmd->add_option("--players", a->players, "players per team")
      ->capture_default_str()
      ->check(CLI::Range(1, 11));
  cmd->add_option("--seed", a->seed, "seed of every random choice (noise); --games: the first game's")
      ->capture_default_str();
  cmd->add_flag("--tcp", a->tcp, "built-in teams as one `kicklab player` process per player over TCP");
  cmd->add_option("--physics", a->physics, "exact (as rcssserver3d) or fast")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "fast"}));
  cmd->add_flag("--no-noise", a->no_noise, "switch off vision and beam noise");
  cmd->add_option("--half-time", a->half_time, "length of a half in s (rcssserver3d: 300)")
      ->check(CLI::Range(0.1, 1e6));
  cmd->add_option("--rules", a->rules_file,
                  "referee rules over rcssserver3d's (a TOML file like data/referee/rcssserver3d.toml)")
      ->check(CLI::ExistingFile);
  auto* replay =
      cmd->add_option("--replay", a->replay,
                      "replay file (--games: folder); default runs/match-<left>-vs-<right>-s<seed>/"
                      "replay.log.gz");
  cmd->add_flag("--no-replay", a->no_replay, "write no replay")->excludes(replay);
  cmd->add_option("--replay-step", a->replay_step,
                  "s between replay frames (0.04 = every monitor step; 0.2 makes ~5x smaller replays)")
      ->capture_default_str()
      ->check(CLI::Range(0.02, 10.0));
  cmd->add_flag("--json", a->json, "print one JSON object instead of text");
  cmd->add_option("--games", a->games, "play this many games (seeds seed, seed+1, ...)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--jobs", a->jobs, "--games: games played at the same time")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--connect-timeout", a->connect_timeout, "s for a TCP/external team's players to arrive")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  cmd->callback([a] {
    try {
      finish(a->games > 1 ? play_many(*a) : play_one(*a));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      spdlog::error("kicklab match: {}", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
