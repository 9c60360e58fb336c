#include "experiments/kick_table4.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "experiments/task_run.hpp"
#include "opt/plot/history.hpp"
#include "opt/plot/plot.hpp"
#include "opt/run/run_folder.hpp"

namespace kicklab::experiments {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The classes in the order they run (C2 starts from C1's result).
struct ClassPlan {
  const char* name;
  const char* from;  // the class whose best gives the initial values, or nullptr (the expert's)
};
constexpr ClassPlan kClasses[] = {{"C1", nullptr}, {"C2", "C1"}, {"C3", nullptr}};

// Test-kick seeds: apart from every optimization trial's (trial_seed of the run seed), the same for each class.
constexpr std::uint64_t kTestSeedSalt = 0x7e57'6b69'636bULL;
// Fig. 4: the first 100 iterations; Fig. 5: the last 200 (the paper's).
constexpr long kFirstIterations = 100;
constexpr long kLastIterations = 200;

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.3f}", v) : "nan"; }

// The values of `names` from a name -> value map (a run's params).
std::vector<double> in_order(const opt::SearchSpace& space, const std::map<std::string, double>& values,
                             const std::string& origin) {
  std::vector<double> x;
  for (const opt::Parameter& p : space.parameters()) {
    const auto it = values.find(p.name);
    if (it == values.end()) throw opt::OptError(origin + ": no value of " + p.name);
    x.push_back(it->second);
  }
  return x;
}

struct ClassOutcome {
  std::vector<double> best_full;
  long iterations = 0;
  int trials = 0;
  bool interrupted = false;
};

// One class's optimization in folder/<name>: new, resumed, or (finished before) read back.
ClassOutcome optimize_class(const KickTable4Options& o, const fs::path& task_file, const ClassPlan& plan,
                            const fs::path& folder, int jobs, const std::atomic<bool>& stop) {
  StageRequest stage;
  stage.folder = folder / plan.name;
  stage.request.seed = o.seed;
  stage.request.task_file = task_file;
  stage.request.subset = plan.name;
  stage.request.trials = o.trials;
  if (plan.from != nullptr) stage.request.from = folder / plan.from;
  stage.max_evaluations = o.iterations;
  stage.jobs = jobs;
  stage.label = plan.name;
  stage.command_line = o.command_line + "  # class " + plan.name;
  stage.progress = o.progress;
  const StageOutcome outcome = run_stage(stage, stop);
  ClassOutcome out;
  out.interrupted = outcome.interrupted;
  if (out.interrupted) return out;
  out.best_full = in_order(outcome.file.space, outcome.params, (stage.folder / "summary.json").string());
  out.iterations = outcome.evaluations;
  out.trials = outcome.trials;
  return out;
}

// Figs. 3-5 from C2's history (its first two searched parameters: xToe, zToe), Fig. 6 from the test kicks.
std::vector<fs::path> write_figures(const fs::path& folder, const std::vector<std::string>& names,
                                    const std::vector<std::vector<tasks::KickDistanceResult>>& kicks) {
  std::vector<fs::path> written;
  opt::History h = opt::read_history(folder / "C2" / "history.jsonl");
  const fs::path task = folder / "C2" / "task.toml";
  try {
    opt::reorder(h, opt::load_task_file(task).space.names());
  } catch (const opt::OptError&) {
  }
  if (h.names.size() >= 2 && !h.rows.empty()) {
    const std::string xy = h.names[0] + "_" + h.names[1];
    const long n = static_cast<long>(h.rows.size());
    struct Figure {
      std::string file;
      long from;
      long to;
    };
    const Figure figures[] = {{"fig3_c2_" + xy + "_all.png", 0, -1},
                              {"fig4_c2_" + xy + "_first100.png", 0, kFirstIterations},
                              {"fig5_c2_" + xy + "_last200.png", std::max(0L, n - kLastIterations), -1}};
    for (const Figure& f : figures) {
      opt::PlotOptions options;
      options.from = f.from;
      options.to = f.to;
      opt::plot_scatter(h, 0, 1, folder / f.file, options);
      written.push_back(folder / f.file);
    }
  }
  std::vector<opt::PointSeries> series;
  for (std::size_t c = 0; c < names.size(); ++c) {
    opt::PointSeries s;
    s.name = names[c];
    s.colour = opt::series_colour(c);
    for (const tasks::KickDistanceResult& k : kicks[c]) s.points.emplace_back(k.longitudinal, k.lateral);
    series.push_back(std::move(s));
  }
  const fs::path fig6 = folder / "fig6_ball_positions.png";
  opt::plot_points(series, "longitudinal [m]", "lateral [m]", "final ball positions of the test kicks", fig6,
                   opt::PlotOptions{});
  written.push_back(fig6);
  return written;
}

std::string kicks_csv(const std::vector<std::string>& names, const std::vector<std::vector<KickJob>>& jobs,
                      const std::vector<std::vector<tasks::KickDistanceResult>>& kicks) {
  std::string csv = "class,kick,seed,longitudinal,lateral,distance,fell,fell_after,touched,kick_s\n";
  for (std::size_t c = 0; c < names.size(); ++c) {
    for (std::size_t i = 0; i < kicks[c].size(); ++i) {
      const tasks::KickDistanceResult& k = kicks[c][i];
      csv += fmt::format("{},{},{},{:.17g},{:.17g},{:.17g},{},{},{},{:.6g}\n", names[c], i, jobs[c][i].seed,
                         k.longitudinal, k.lateral, k.distance, k.fell ? 1 : 0, k.fell_after ? 1 : 0,
                         k.touched ? 1 : 0, k.kick_s);
    }
  }
  return csv;
}

}  // namespace

Stats mean_sd(const std::vector<double>& values) {
  Stats s;
  if (values.empty()) return {std::nan(""), std::nan("")};
  for (double v : values) s.mean += v;
  s.mean /= static_cast<double>(values.size());
  if (values.size() < 2) return s;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
  return s;
}

const std::vector<Table4Row>& paper_table4() {
  static const std::vector<Table4Row> rows = [] {
    std::vector<Table4Row> r;
    const auto row = [&r](const char* name, Stats lon, Stats lat, Stats dist) {
      Table4Row t;
      t.name = name;
      t.longitudinal = lon;
      t.lateral = lat;
      t.distance = dist;
      t.iterations = std::string(name) == "expert" ? 0 : 1000;
      t.test_kicks = 50;
      r.push_back(t);
    };
    row("expert", {6.974, 0.401}, {-1.181, 0.265}, {7.076, 0.432});
    row("C1", {9.389, 0.127}, {-1.525, 0.114}, {9.512, 0.130});
    row("C2", {9.585, 0.143}, {-1.392, 0.070}, {9.686, 0.140});
    row("C3", {9.383, 0.617}, {-1.861, 0.329}, {9.572, 0.609});
    set_ratios(r);
    return r;
  }();
  return rows;
}

Table4Row table4_row(const std::string& name, const std::vector<tasks::KickDistanceResult>& kicks, long iterations,
                     int trials) {
  std::vector<double> lon, lat, dist;
  Table4Row row;
  row.name = name;
  for (const tasks::KickDistanceResult& k : kicks) {
    lon.push_back(k.longitudinal);
    lat.push_back(k.lateral);
    dist.push_back(k.distance);
    row.falls += k.fell ? 1 : 0;
  }
  row.longitudinal = mean_sd(lon);
  row.lateral = mean_sd(lat);
  row.distance = mean_sd(dist);
  row.iterations = iterations;
  row.trials = trials;
  row.test_kicks = static_cast<int>(kicks.size());
  return row;
}

void set_ratios(std::vector<Table4Row>& rows) {
  if (rows.empty()) return;
  const double expert = rows.front().distance.mean;
  for (Table4Row& r : rows) r.ratio_to_expert = expert != 0.0 ? r.distance.mean / expert : std::nan("");
}

std::string format_table4(const std::vector<Table4Row>& rows) {
  const auto cell = [](const Stats& s) { return fmt::format("{:>7} {:>6}", number(s.mean), number(s.sd)); };
  std::string out;
  out += "Table IV: mean and sd of the ball's final position [m] (kicklab | Jouandeau & Hugel 2014)\n";
  out += fmt::format("{:<7} {:>14} {:>14} {:>14} {:>6} {:>5} {:>6} | {:>14} {:>14} {:>14} {:>6}\n", "class",
                     "longitudinal", "lateral", "distance", "ratio", "falls", "kicks", "longitudinal", "lateral",
                     "distance", "ratio");
  const std::vector<Table4Row>& paper = paper_table4();
  for (const Table4Row& r : rows) {
    out += fmt::format("{:<7} {} {} {} {:>6.2f} {:>5} {:>6} |", r.name, cell(r.longitudinal), cell(r.lateral),
                       cell(r.distance), r.ratio_to_expert, r.falls, r.test_kicks);
    const auto p = std::find_if(paper.begin(), paper.end(), [&r](const Table4Row& q) { return q.name == r.name; });
    if (p != paper.end()) {
      out += fmt::format(" {} {} {} {:>6.2f}", cell(p->longitudinal), cell(p->lateral), cell(p->distance),
                         p->ratio_to_expert);
    }
    out += "\n";
  }
  if (!rows.empty()) {
    out += fmt::format("iterations per class: {}, trials per iteration: {}\n",
                       rows.size() > 1 ? rows[1].iterations : 0, rows.front().trials);
  }
  return out;
}

std::string table4_csv(const std::vector<Table4Row>& rows) {
  std::string csv =
      "class,longitudinal_mean,longitudinal_sd,lateral_mean,lateral_sd,distance_mean,distance_sd,ratio_to_expert,"
      "iterations,trials,falls,test_kicks,paper_longitudinal_mean,paper_longitudinal_sd,paper_lateral_mean,"
      "paper_lateral_sd,paper_distance_mean,paper_distance_sd,paper_ratio_to_expert\n";
  const std::vector<Table4Row>& paper = paper_table4();
  for (const Table4Row& r : rows) {
    csv += fmt::format("{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{}", r.name, r.longitudinal.mean,
                       r.longitudinal.sd, r.lateral.mean, r.lateral.sd, r.distance.mean, r.distance.sd,
                       r.ratio_to_expert, r.iterations, r.trials, r.falls, r.test_kicks);
    const auto p = std::find_if(paper.begin(), paper.end(), [&r](const Table4Row& q) { return q.name == r.name; });
    if (p != paper.end()) {
      csv += fmt::format(",{},{},{},{},{},{},{:.4g}", p->longitudinal.mean, p->longitudinal.sd, p->lateral.mean,
                         p->lateral.sd, p->distance.mean, p->distance.sd, p->ratio_to_expert);
    } else {
      csv += ",,,,,,,";
    }
    csv += "\n";
  }
  return csv;
}

nlohmann::json row_json(const Table4Row& r) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"class", r.name},
          {"longitudinal_mean", num(r.longitudinal.mean)},
          {"longitudinal_sd", num(r.longitudinal.sd)},
          {"lateral_mean", num(r.lateral.mean)},
          {"lateral_sd", num(r.lateral.sd)},
          {"distance_mean", num(r.distance.mean)},
          {"distance_sd", num(r.distance.sd)},
          {"ratio_to_expert", num(r.ratio_to_expert)},
          {"iterations", r.iterations},
          {"trials", r.trials},
          {"falls", r.falls},
          {"test_kicks", r.test_kicks}};
}

nlohmann::json table4_json(const std::vector<Table4Row>& rows, double wall_s) {
  nlohmann::json list = nlohmann::json::array();
  for (const Table4Row& r : rows) list.push_back(row_json(r));
  return {{"rows", list}, {"wall_s", wall_s}};
}

fs::path kick_table4_task_file(const KickTable4Options& o) {
  return o.task_file.empty() ? fs::path(KICKLAB_DATA_DIR) / "opt" / "tasks" / "kick_distance.toml" : o.task_file;
}

opt::TaskFile load_kick_table4_task(const KickTable4Options& o) {
  const fs::path task_file = kick_table4_task_file(o);
  opt::TaskFile file = opt::load_task_file(task_file);
  if (file.task != "kick-distance") {
    throw opt::OptError(task_file.string() + ": task '" + file.task + "', not the kick-distance task");
  }
  for (const ClassPlan& c : kClasses) {
    if (!file.subsets.contains(c.name)) {
      throw opt::OptError(task_file.string() + ": no [subsets] entry " + c.name + " (the experiment needs C1, C2, C3)");
    }
  }
  return file;
}

KickTable4Result run_kick_table4(const KickTable4Options& o, const std::atomic<bool>& stop) {
  const Clock::time_point start = Clock::now();
  KickTable4Result result;
  const fs::path task_file = kick_table4_task_file(o);
  if (o.iterations < 1) throw opt::OptError("kick-table4: iterations must be >= 1");
  if (o.test_kicks < 2) throw opt::OptError("kick-table4: at least 2 test kicks per class (a standard deviation)");
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  opt::TaskFile file = load_kick_table4_task(o);
  const int trials = o.trials > 0 ? o.trials : file.trials;
  // Built before any fork: the test-kick workers inherit it (and its simulator) as the pool's do theirs.
  const std::shared_ptr<tasks::KickDistanceTask> kick_task = make_kick_task(file);

  result.folder = o.out.empty() ? fs::path("runs") / fmt::format("kick-table4-{}-s{}", opt::run_folder::timestamp(), o.seed) : o.out;
  std::error_code ec;
  fs::create_directories(result.folder, ec);
  if (ec) throw opt::OptError(result.folder.string() + ": cannot create (" + ec.message() + ")");
  {
    std::ofstream(result.folder / "command.txt", std::ios::app) << o.command_line << "\n";
  }

  std::vector<std::string> names{"expert"};
  std::vector<std::vector<double>> params{file.space.initial()};
  std::vector<long> iterations{0};
  std::vector<int> class_trials{trials};
  for (const ClassPlan& c : kClasses) {
    const ClassOutcome outcome = optimize_class(o, task_file, c, result.folder, jobs, stop);
    if (outcome.interrupted) {
      result.interrupted = true;
      result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
      return result;
    }
    names.push_back(c.name);
    params.push_back(outcome.best_full);
    iterations.push_back(outcome.iterations);
    class_trials.push_back(outcome.trials);
  }

  // The test kicks: M per class, the same M seeds for every class, all classes in one parallel map.
  std::vector<std::vector<KickJob>> jobs_by_class(names.size());
  std::vector<KickJob> all;
  for (std::size_t c = 0; c < names.size(); ++c) {
    for (int i = 0; i < o.test_kicks; ++i) {
      KickJob job{params[c], opt::trial_seed(o.seed ^ kTestSeedSalt, 0, i)};
      jobs_by_class[c].push_back(job);
      all.push_back(job);
    }
  }
  const bool show = o.progress && ::isatty(STDERR_FILENO) != 0;
  const auto kick = [kick_task](const std::vector<double>& x, std::uint64_t seed) { return kick_task->run(x, seed); };
  const std::vector<MeasuredKick> measured = run_kicks(kick, all, jobs, &stop, [&](std::size_t n) {
    if (show) std::fprintf(stderr, "\rtest kicks %zu/%zu\33[K", n, all.size());
  });
  if (show) std::fputc('\n', stderr);
  if (measured.empty()) {
    result.interrupted = true;
    result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
  }
  std::vector<std::vector<tasks::KickDistanceResult>> kicks(names.size());
  for (std::size_t c = 0, k = 0; c < names.size(); ++c) {
    for (int i = 0; i < o.test_kicks; ++i, ++k) kicks[c].push_back(measured[k].result);
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    result.rows.push_back(table4_row(names[c], kicks[c], iterations[c], class_trials[c]));
  }
  set_ratios(result.rows);
  result.figures = write_figures(result.folder, names, kicks);
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();

  opt::run_folder::write_atomically(result.folder / "table4.csv", table4_csv(result.rows));
  opt::run_folder::write_atomically(result.folder / "kicks.csv", kicks_csv(names, jobs_by_class, kicks));
  nlohmann::json j = table4_json(result.rows, result.wall_s);
  nlohmann::json paper = nlohmann::json::array();
  for (const Table4Row& r : paper_table4()) paper.push_back(row_json(r));
  j["paper"] = paper;
  nlohmann::json named = nlohmann::json::object();
  for (std::size_t c = 0; c < names.size(); ++c) named[names[c]] = opt::run_folder::named(file.space, params[c]);
  j["params"] = named;
  j["task_file"] = task_file.string();
  j["seed"] = o.seed;
  j["jobs"] = jobs;
  nlohmann::json figures = nlohmann::json::array();
  for (const fs::path& f : result.figures) figures.push_back(f.filename().string());
  j["figures"] = figures;
  opt::run_folder::write_atomically(result.folder / "results.json", j.dump(2) + "\n");
  return result;
}

}  // namespace kicklab::experiments
