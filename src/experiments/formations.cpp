#include "experiments/formations.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <stdexcept>

#include "agent/behavior/ball_formation.hpp"
#include "experiments/task_run.hpp"
#include "opt/plot/plot.hpp"
#include "opt/run/run_folder.hpp"

namespace kicklab::experiments {

namespace fs = std::filesystem;

namespace {

struct PaperRow {
  const char* variant;
  double mean, se;
};
// Paper 001 Table 1 (final - variant, 100 games); nokick: "+0.15 for not kicking" (issue 10), no error given.
constexpr PaperRow kPaper[] = {
    {"defense", 0.29, 0.06}, {"static", 0.32, 0.07}, {"allball", 0.43, 0.09}, {"boxes", 1.26, 0.10}, {"nokick", -0.15, 0.0}};

const std::vector<std::string>& default_variants() {
  static const std::vector<std::string> v{"defense", "static", "allball", "boxes", "nokick"};
  return v;
}

fs::path data_root(const FormationsOptions& o) { return o.data_dir.empty() ? fs::path(KICKLAB_DATA_DIR) : o.data_dir; }

// data/teams/final.toml with play = the strategy.
void write_team(const FormationsOptions& o, const fs::path& folder, const std::string& strategy) {
  const fs::path source = data_root(o) / "teams" / "final.toml";
  const std::string text = opt::run_folder::read_text(source);
  const std::string team =
      fmt::format("# `kicklab experiment formations`: data/teams/final.toml playing the strategy {}\n", strategy) +
      replace_top_level(text, source.string(), {{"play", "\"" + strategy + "\""}});
  opt::run_folder::write_atomically(folder / "teams" / (strategy + ".toml"), team);
}

void plot(const FormationsResult& r, const fs::path& png) {
  opt::PointSeries ours{"kicklab", opt::series_colour(0), {}}, paper{"UT Austin Villa 2011", opt::series_colour(1), {}};
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const double x = static_cast<double>(i + 1);
    double mean = 0.0, se = 0.0;
    if (paper_formation_result(r.rows[i].right, mean, se)) paper.points.emplace_back(x + 0.1, mean);
    if (r.rows[i].games == 0) continue;  // every game failed: nothing measured
    ours.points.emplace_back(x, r.rows[i].goal_diff_mean);
    ours.points.emplace_back(x, r.rows[i].goal_diff_mean + r.rows[i].goal_diff_se);
    ours.points.emplace_back(x, r.rows[i].goal_diff_mean - r.rows[i].goal_diff_se);
  }
  std::string order;
  for (std::size_t i = 0; i < r.rows.size(); ++i) order += fmt::format("{}{}={}", i ? ", " : "", i + 1, r.rows[i].right);
  opt::plot_points({ours, paper}, "variant (" + order + ")", "goal difference final - variant",
                   "final vs each variant (kicklab: mean, +-1 s.e.)", png, opt::PlotOptions{});
}

}  // namespace

bool paper_formation_result(const std::string& variant, double& mean, double& se) {
  for (const PaperRow& p : kPaper) {
    if (variant == p.variant) {
      mean = p.mean;
      se = p.se;
      return true;
    }
  }
  return false;
}

void check_formations_options(const FormationsOptions& o) {
  if (o.games < 1) throw std::invalid_argument("formations: --games must be >= 1");
  for (const std::string& v : o.variants.empty() ? default_variants() : o.variants) {
    if (v == "final") throw std::invalid_argument("formations: 'final' is what every variant plays against");
    try {
      agent::load_named_strategy(v, o.data_dir);
    } catch (const agent::FormationError& e) {
      throw std::invalid_argument(std::string("formations: ") + e.what());
    }
  }
  if (!fs::exists(data_root(o) / "teams" / "final.toml")) {
    throw std::invalid_argument("formations: " + (data_root(o) / "teams" / "final.toml").string() + " does not exist");
  }
}

FormationsResult run_formations(const FormationsOptions& o) {
  check_formations_options(o);
  const auto start = std::chrono::steady_clock::now();
  FormationsResult r;
  r.folder = o.out.empty() ? fs::path("runs") / fmt::format("formations-{}-s{}", opt::run_folder::timestamp(), o.seed)
                           : o.out;
  fs::create_directories(r.folder / "teams");
  std::ofstream(r.folder / "command.txt", std::ios::app) << o.command_line << "\n";
  const std::vector<std::string>& variants = o.variants.empty() ? default_variants() : o.variants;
  write_team(o, r.folder, "final");
  for (const std::string& v : variants) write_team(o, r.folder, v);
  for (const std::string& v : variants) {
    ComparisonRequest q;
    q.left = "final";
    q.right = v;
    q.left_team = r.folder / "teams" / "final.toml";
    q.right_team = r.folder / "teams" / (v + ".toml");
    paper_formation_result(v, q.paper_mean, q.paper_se);
    q.games = o.games;
    q.jobs = o.jobs;
    q.first_seed = o.seed;
    q.half_time_s = o.half_time_s;
    q.executable = o.executable;
    q.extra_match_args = o.extra_match_args;
    q.progress = o.progress;
    if (o.progress) std::fprintf(stderr, "final vs %s: %d games\n", v.c_str(), o.games);
    r.rows.push_back(play_comparison(q));
    // After each variant, so an interrupted experiment keeps what it played.
    opt::run_folder::write_atomically(r.folder / "formations.csv", game_comparisons_csv(r.rows));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json j = formations_json(r);
  j["seed"] = o.seed;
  j["half_time_s"] = o.half_time_s;
  j["command"] = o.command_line;
  opt::run_folder::write_atomically(r.folder / "results.json", j.dump(2) + "\n");
  plot(r, r.folder / "formations.png");
  return r;
}

nlohmann::json formations_json(const FormationsResult& r) {
  nlohmann::json rows = game_comparisons_json(r.rows);
  for (std::size_t i = 0; i < r.rows.size(); ++i) rows[i]["variant"] = r.rows[i].right;
  return {{"rows", rows}, {"wall_s", r.wall_s}};
}

std::string format_formations(const FormationsResult& r) {
  return format_game_comparisons(r.rows,
                                 "formations: goal difference final - variant, mean (standard error) (kicklab | UT "
                                 "Austin Villa 2011 Table 1, 100 games; nokick: issue 10's +0.15 for not kicking)");
}

}  // namespace kicklab::experiments
