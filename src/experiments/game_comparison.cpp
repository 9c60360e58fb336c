#include "experiments/game_comparison.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <thread>

#include "match/games.hpp"

namespace kicklab::experiments {

GameComparison play_comparison(const ComparisonRequest& q) {
  match::GamesConfig c;
  c.games = q.games;
  c.jobs = q.jobs > 0 ? q.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  c.first_seed = q.first_seed;
  c.executable = q.executable.empty() ? std::filesystem::read_symlink("/proc/self/exe") : q.executable;
  c.match_args = {"--left", q.left_team.string(), "--right", q.right_team.string()};
  if (q.half_time_s > 0.0) {
    c.match_args.push_back("--half-time");
    c.match_args.push_back(fmt::format("{}", q.half_time_s));
  }
  c.match_args.insert(c.match_args.end(), q.extra_match_args.begin(), q.extra_match_args.end());
  c.progress = q.progress;
  const match::GamesSummary s = match::run_games(c);
  GameComparison r;
  r.left = q.left;
  r.right = q.right;
  r.games = s.games;
  r.failed = s.failed;
  r.goal_diff_mean = s.goal_diff_mean;
  r.goal_diff_se = s.goal_diff_se;
  r.wins = s.wins;
  r.draws = s.draws;
  r.losses = s.losses;
  r.paper_mean = q.paper_mean;
  r.paper_se = q.paper_se;
  r.wall_s = s.wall_s;
  return r;
}

std::string format_game_comparisons(const std::vector<GameComparison>& rows, const std::string& title) {
  std::string out = title + "\n";
  out += fmt::format("{:<24} {:>5} {:>15} {:>9} {:>6} | {:>13}\n", "left vs right", "games", "goal difference",
                     "W/D/L", "failed", "paper");
  for (const GameComparison& r : rows) {
    out += fmt::format("{:<24} {:>5} {:>7.2f} ({:>5.2f}) {:>3}/{}/{} {:>6} | {:>5.2f} ({:.2f})\n", r.left + " vs " + r.right,
                       r.games, r.goal_diff_mean, r.goal_diff_se, r.wins, r.draws, r.losses, r.failed, r.paper_mean,
                       r.paper_se);
  }
  return out;
}

std::string game_comparisons_csv(const std::vector<GameComparison>& rows) {
  std::string csv = "left,right,games,failed,goal_diff_mean,goal_diff_se,wins,draws,losses,wall_s,paper_goal_diff_mean,"
                    "paper_goal_diff_se\n";
  for (const GameComparison& r : rows) {
    csv += fmt::format("{},{},{},{},{:.6g},{:.6g},{},{},{},{:.1f},{},{}\n", r.left, r.right, r.games, r.failed,
                       r.goal_diff_mean, r.goal_diff_se, r.wins, r.draws, r.losses, r.wall_s, r.paper_mean, r.paper_se);
  }
  return csv;
}

nlohmann::json game_comparisons_json(const std::vector<GameComparison>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const GameComparison& r : rows) {
    out.push_back({{"left", r.left},
                   {"right", r.right},
                   {"games", r.games},
                   {"failed", r.failed},
                   {"goal_diff_mean", r.goal_diff_mean},
                   {"goal_diff_se", r.goal_diff_se},
                   {"wins", r.wins},
                   {"draws", r.draws},
                   {"losses", r.losses},
                   {"wall_s", r.wall_s},
                   {"paper_goal_diff_mean", r.paper_mean},
                   {"paper_goal_diff_se", r.paper_se}});
  }
  return out;
}

}  // namespace kicklab::experiments
