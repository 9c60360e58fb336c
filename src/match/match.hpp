#pragma once
// One full game on the embedded simulator (rcssserver3d's rules, sync mode, as fast as the CPU allows):
// two teams, each either a built-in kicklab team (in-process, or one process per player over TCP with
// --tcp) or an external command line started once per player, so that any rcssserver3d team binary plays.
// The runner does what the human at rcssserver3d's monitor does: it kicks off each half once every player
// is on the field (AutomaticKickOff is off in rcssserver3d), and it can write the monitor stream as a replay.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/side.hpp"
#include "referee/game_state.hpp"
#include "referee/rules.hpp"
#include "sim/spec.hpp"

namespace kicklab::server {
class Simulation;
}  // namespace kicklab::server

namespace kicklab::match {

struct TeamSpec {
  // A built-in team ("stand", ...; see builtin_team.hpp) or, when `command` is set, an external team.
  std::string strategy = "stand";
  // The team name sent in init (built-in teams); external teams choose their own.
  std::string name;
  // External team: a command line run once per player through /bin/sh, with {host}, {port}, {unum} and
  // {team} replaced, e.g. "start.sh {host} {port} {unum}".
  std::optional<std::string> command;
  int players = 11;
};

struct MatchConfig {
  TeamSpec left;
  TeamSpec right;
  std::uint64_t seed = 0;
  bool tcp = false;  // built-in teams as separate processes over TCP (external teams always are)
  sim::PhysicsMode physics = sim::PhysicsMode::Exact;
  bool noise = true;
  referee::RefereeRules rules;                 // half_time, single_half, ... (data/referee)
  std::optional<std::filesystem::path> replay;  // write the replay here (gzip monitor log)
  // Seconds between replay frames: 0.04 = every monitor step, as a live monitor sees it. A longer step makes
  // smaller replays (each frame still carries every change since the last one).
  double replay_step = 0.04;
  std::filesystem::path data_dir;              // KICKLAB_DATA_DIR when empty
  bool progress = false;                       // a progress line on stderr (terminal only)
  double connect_timeout_s = 30.0;             // external/TCP players must all be on the field by then
  // The kicklab binary that plays a built-in team over TCP (`kicklab player`); /proc/self/exe when empty.
  std::filesystem::path player_executable;
  // Training-only: trainer commands sent at given game times (e.g. a ball shot for a scoring test).
  struct TrainerEvent {
    double game_time = 0.0;
    std::string command;
  };
  std::vector<TrainerEvent> trainer_events;
  // Called after every cycle with the game state (tests and tools that watch play modes and the clock).
  std::function<void(const referee::GameState&)> on_cycle;
  // Training-only: called after every cycle with the whole simulation (tests that watch the robots and the
  // ball, e.g. that no player stays off the field); after on_cycle.
  std::function<void(const server::Simulation&)> on_simulation;
};

struct GoalEvent {
  double time = 0.0;  // game time, s
  protocol::Side team = protocol::Side::None;  // the side credited with the goal
  int unum = 0;       // the last player of that team to touch the ball (0: none)
};

struct MatchResult {
  std::string team_left;
  std::string team_right;
  int score_left = 0;
  int score_right = 0;
  std::vector<GoalEvent> goals;
  std::string replay;  // path written, "" when none
  std::uint64_t seed = 0;
  std::uint64_t cycles = 0;
  double game_time = 0.0;  // at GameOver
  double wall_s = 0.0;
  int fouls = 0;
  bool completed = false;  // reached GameOver
};

// Runs one game to GameOver. Throws std::runtime_error with a clear message when a team cannot be started
// or its players never arrive.
MatchResult play_match(const MatchConfig& config);

// The JSON of `kicklab match --json`: score_left, score_right, goals [{time, team, unum}], replay, seed,
// cycles, game_time, wall_s, realtime_ratio, team_left, team_right, fouls, completed.
nlohmann::json to_json(const MatchResult& r);
MatchResult match_result_from_json(const nlohmann::json& j);  // throws nlohmann::json::exception

}  // namespace kicklab::match
