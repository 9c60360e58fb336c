#pragma once
// Many games with different seeds on several cores (`kicklab match --games N --jobs J`): each game is one
// `kicklab match ... --seed S --json` child process (no shared state; a game that crashes is reported and
// the others go on), at most J at a time. The summary is the UT Austin Villa paper's Table 2: mean goal
// difference (left - right) with its standard error, wins/draws/losses of the left team.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "match/match.hpp"

namespace kicklab::match {

struct GamesConfig {
  int games = 1;
  int jobs = 1;
  std::uint64_t first_seed = 0;      // game i plays with seed first_seed + i
  std::filesystem::path executable;  // the kicklab binary (/proc/self/exe)
  std::vector<std::string> match_args;  // `match` flags for every game, without --seed/--json/--replay
  std::optional<std::filesystem::path> replay_dir;  // game i writes replay_dir/game-<seed>.log.gz
  bool progress = false;  // a progress line on stderr (games done, rate, ETA)
};

struct GamesSummary {
  std::vector<MatchResult> results;  // in seed order
  int games = 0;
  double goal_diff_mean = 0.0;
  double goal_diff_se = 0.0;  // sample standard deviation / sqrt(games); 0 for one game
  int wins = 0, draws = 0, losses = 0;  // of the left team
  int failed = 0;  // games whose process failed (not in results)
  double wall_s = 0.0;
};

GamesSummary summarize(std::vector<MatchResult> results);
GamesSummary run_games(const GamesConfig& config);
// `--games N --jobs J --json`: games, goal_diff_mean, goal_diff_se, wins, draws, losses, failed, wall_s and
// `results` (each game's to_json).
nlohmann::json to_json(const GamesSummary& s);

}  // namespace kicklab::match
