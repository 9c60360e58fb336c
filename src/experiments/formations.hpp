#pragma once
// `kicklab experiment formations` (issue 10; paper 001 section 6.3, Table 1): kicklab's "final" team
// strategy against each variant of it over N games, the goal difference final - variant with its
// standard error beside the paper's (100 games: Defense 0.29 (0.06), Static 0.32 (0.07), AllBall 0.43
// (0.09), Boxes 1.26 (0.10)); and nokick, which the paper found better by 0.15 a game (final - nokick =
// -0.15 in this table's sign), which better kicks should reverse.
//
// Each team is data/teams/final.toml with `play` set to the strategy (data/formations/<strategy>.toml),
// written to <folder>/teams/. Games run as `kicklab match --games` child processes on `jobs` cores (a
// crashed game is counted, the others go on). Writes to the experiment folder:
//   formations.csv   one row per variant (game_comparison.hpp's columns, variant = right)
//   formations.png   goal difference per variant, kicklab's beside the paper's
//   results.json     {"rows": [{variant, games, goal_diff_mean, goal_diff_se, ...}], "wall_s", "seed", ...}
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/game_comparison.hpp"

namespace kicklab::experiments {

struct FormationsOptions {
  int games = 100;
  int jobs = 0;  // games at the same time; 0: every core
  std::uint64_t seed = 1;
  double half_time_s = 0.0;  // 0: the rules' 300 s
  std::vector<std::string> variants;  // default: defense, static, allball, boxes, nokick
  std::filesystem::path out;           // default runs/formations-<date>-<time>-s<seed>
  std::filesystem::path executable;    // the kicklab binary that plays the games (/proc/self/exe when empty)
  std::filesystem::path data_dir;      // KICKLAB_DATA_DIR when empty
  std::vector<std::string> extra_match_args;  // e.g. --physics fast
  std::string command_line;
  bool progress = false;
};

struct FormationsResult {
  std::vector<GameComparison> rows;  // left "final", right the variant
  std::filesystem::path folder;
  double wall_s = 0.0;
};

// The paper's Table 1 (and issue 10's nokick figure) for a variant; false when the paper has none.
bool paper_formation_result(const std::string& variant, double& mean, double& se);
// OptError-free check: std::invalid_argument naming an unknown variant or a bad count.
void check_formations_options(const FormationsOptions& options);
FormationsResult run_formations(const FormationsOptions& options);
// {"rows": [{variant, games, goal_diff_mean, goal_diff_se, wins, draws, losses, failed, paper_*}], "wall_s"}.
nlohmann::json formations_json(const FormationsResult& result);
std::string format_formations(const FormationsResult& result);

}  // namespace kicklab::experiments
