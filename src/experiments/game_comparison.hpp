#pragma once
// One comparison of two teams over N games (`kicklab match --games`), as the papers report them: the mean
// goal difference left - right with its standard error, beside the paper's figure for the same pair. Shared
// by the experiments that play games (walk-progression's walk agents, formations' strategies).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kicklab::experiments {

struct GameComparison {
  std::string left, right;  // the teams' names as the tables print them
  int games = 0, failed = 0;
  double goal_diff_mean = 0.0, goal_diff_se = 0.0;  // left - right
  int wins = 0, draws = 0, losses = 0;               // of the left team
  double paper_mean = 0.0, paper_se = 0.0;           // the paper's (100 games)
  double wall_s = 0.0;
};

struct ComparisonRequest {
  std::string left, right;                        // names for the table
  std::filesystem::path left_team, right_team;    // their team files (or built-in names)
  double paper_mean = 0.0, paper_se = 0.0;
  int games = 1;
  int jobs = 0;                                   // games at the same time; 0: every core
  std::uint64_t first_seed = 0;
  double half_time_s = 0.0;                       // 0: the rules' 300 s
  std::filesystem::path executable;               // the kicklab binary (/proc/self/exe when empty)
  std::vector<std::string> extra_match_args;      // more `kicklab match` flags for every game
  bool progress = false;
};

// Plays the games (match::run_games: one child process per game, a crashed game counted in `failed`).
GameComparison play_comparison(const ComparisonRequest& request);

// The table (title line first), its CSV (left,right,games,failed,goal_diff_mean,goal_diff_se,wins,draws,
// losses,wall_s,paper_goal_diff_mean,paper_goal_diff_se) and JSON rows of the same keys.
std::string format_game_comparisons(const std::vector<GameComparison>& rows, const std::string& title);
std::string game_comparisons_csv(const std::vector<GameComparison>& rows);
nlohmann::json game_comparisons_json(const std::vector<GameComparison>& rows);

}  // namespace kicklab::experiments
