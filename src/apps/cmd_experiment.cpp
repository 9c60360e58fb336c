// `kicklab experiment NAME ...`: the papers' experiments, one command each, printing the paper's table beside
// kicklab's and writing figures and results under a run folder printed at the end. Issue 8:
// `experiment kick-table4` (Jouandeau & Hugel's Table IV and Figs. 3-6, src/experiments/kick_table4.hpp);
// issue 9: `experiment walk-progression` (UT Austin Villa's Fig. 2, src/experiments/walk_progression.hpp);
// issue 10: `experiment formations` (UT Austin Villa's Table 1, src/experiments/formations.hpp).
//
// Exit codes: 0 when the experiment ended (also by Ctrl-C: each class's run folder keeps its history, and
// the same command with --out FOLDER continues), 1 when it failed, 2 for bad flags or files.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "apps/commands.hpp"
#include "experiments/formations.hpp"
#include "experiments/kick_table4.hpp"
#include "experiments/walk_progression.hpp"
#include "experiments/task_run.hpp"
#include "opt/eval/mpi_evaluator.hpp"
#include "opt/run/run.hpp"

namespace kicklab::apps {

namespace {

// --quick: a small experiment for tests (well under a minute on two cores).
constexpr long kQuickIterations = 4;
constexpr int kQuickTrials = 2;
constexpr int kQuickTestKicks = 3;
constexpr int kBadUsage = 2;
constexpr int kFailed = 1;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct KickTable4Args {
  experiments::KickTable4Options options;
  long iterations = -1;
  int trials = -1;
  int test_kicks = -1;
  std::string task_file;
  std::string out;
  bool quick = false;
  bool json = false;
};

std::string command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : all) c = c == '\0' ? ' ' : c;
  while (!all.empty() && all.back() == ' ') all.pop_back();
  return all;
}

int run_kick_table4(const KickTable4Args& a) {
  auto log = spdlog::stderr_color_mt("experiment");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);
  experiments::KickTable4Options o = a.options;
  o.iterations = a.iterations >= 0 ? a.iterations : (a.quick ? kQuickIterations : o.iterations);
  o.trials = a.trials >= 0 ? a.trials : (a.quick ? kQuickTrials : 0);
  o.test_kicks = a.test_kicks >= 0 ? a.test_kicks : (a.quick ? kQuickTestKicks : o.test_kicks);
  if (o.iterations < 1) throw UsageError("--iterations must be >= 1");
  if (a.trials == 0) throw UsageError("--trials must be >= 1");
  if (o.test_kicks < 2) throw UsageError("--test-kicks must be >= 2 (a standard deviation)");
  if (o.jobs < 0) throw UsageError("--jobs must be >= 1");
  if (!a.task_file.empty()) {
    if (!std::filesystem::is_regular_file(a.task_file)) throw UsageError(a.task_file + ": no such task file");
    o.task_file = a.task_file;
  }
  o.out = a.out;
  o.progress = !a.json;
  o.command_line = command_line();
  const std::atomic<bool>& stop = opt::install_stop_signals();
  try {
    experiments::load_kick_table4_task(o);
  } catch (const opt::OptError& e) {
    throw UsageError(e.what());
  }
  const experiments::KickTable4Result r = experiments::run_kick_table4(o, stop);
  if (r.interrupted) {
    std::fprintf(stderr, "kicklab experiment: interrupted; continue with --out %s\n", r.folder.c_str());
    if (!a.json) fmt::print("experiment folder: {}\n", r.folder.string());
    return 0;
  }
  if (a.json) {
    fmt::print("{}\n", experiments::table4_json(r.rows, r.wall_s).dump(2));
  } else {
    fmt::print("{}", experiments::format_table4(r.rows));
    fmt::print("figures:");
    for (const auto& f : r.figures) fmt::print(" {}", f.filename().string());
    fmt::print("\nwall time {:.1f} s; table4.csv, kicks.csv, results.json and the class runs C1/ C2/ C3/ in\n",
               r.wall_s);
    fmt::print("experiment folder: {}\n", r.folder.string());
  }
  std::fflush(stdout);
  return 0;
}

// walk-progression --quick: one CMA-ES batch per stage of one trial each, two 3 s timing runs per set.
constexpr long kQuickStageIterations = 4;
constexpr int kQuickStageTrials = 1;
constexpr int kQuickSpeedRuns = 2;
constexpr double kQuickSpeedWindow = 3.0;
constexpr int kQuickConfirmCandidates = 2;
constexpr int kQuickConfirmTrials = 1;

struct WalkProgressionArgs {
  experiments::WalkProgressionOptions options;
  long iterations = -1;
  int trials = -1;
  int speed_runs = -1;
  int confirm = -1;
  int confirm_trials = -1;
  std::string budget;
  std::string out;
  std::string install_dir;
  bool quick = false;
  bool json = false;
};

double parse_duration(const std::string& text, const char* flag) {
  const std::optional<double> seconds = duration_seconds(text);
  if (!seconds) throw UsageError(fmt::format("{} {}: not a positive duration (e.g. {})", flag, text, kDurationExamples));
  return *seconds;
}

int run_walk_progression(const WalkProgressionArgs& a) {
  auto log = spdlog::stderr_color_mt("experiment");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);
  experiments::WalkProgressionOptions o = a.options;
  if (a.quick) {
    o.iterations = kQuickStageIterations;
    o.trials = kQuickStageTrials;
    o.speed_runs = kQuickSpeedRuns;
    o.speed_window_s = kQuickSpeedWindow;
    o.confirm_candidates = kQuickConfirmCandidates;
    o.confirm_trials = kQuickConfirmTrials;
  }
  if (a.confirm >= 0) o.confirm_candidates = a.confirm;
  if (a.confirm_trials == 0) throw UsageError("--confirm-trials must be >= 1");
  if (a.confirm_trials > 0) o.confirm_trials = a.confirm_trials;
  if (!a.budget.empty()) {
    o.budget_s = parse_duration(a.budget, "--budget");
    if (a.iterations < 0) o.iterations = 0;  // the budget alone ends the stages
  }
  if (a.iterations >= 0) o.iterations = a.iterations;
  if (a.iterations == 0 && o.budget_s <= 0.0) throw UsageError("--iterations 0 needs a --budget");
  if (a.trials == 0) throw UsageError("--trials must be >= 1");
  if (a.trials > 0) o.trials = a.trials;
  if (a.speed_runs == 0) throw UsageError("--speed-runs must be >= 1");
  if (a.speed_runs > 0) o.speed_runs = a.speed_runs;
  if (o.iterations < 0 || o.jobs < 0) throw UsageError("--iterations and --jobs must be >= 1");
  o.out = a.out;
  if (!a.install_dir.empty()) {
    o.install = true;
    o.install_dir = a.install_dir;
  }
  o.progress = !a.json;
  o.command_line = command_line();
  const std::atomic<bool>& stop = opt::install_stop_signals();
  try {
    experiments::check_walk_progression_tasks(o);
  } catch (const opt::OptError& e) {
    throw UsageError(e.what());
  }
  // Under mpirun/srun: rank 0 runs the experiment, every other rank the trials of whichever stage each job's
  // context names (the session outlives the evaluator: declared first). --jobs is ignored then.
  std::optional<opt::MpiSession> mpi;
  std::unique_ptr<opt::MpiEvaluator> mpi_evaluator;
  if (opt::mpi_launched()) {
    int argc = 0;
    char** argv = nullptr;
    mpi.emplace(argc, argv);
    if (mpi->rank() > 0) return opt::run_mpi_worker(experiments::stage_trials());
    if (const std::string warning = opt::mpi_recovery_warning(); !warning.empty()) {
      std::fprintf(stderr, "kicklab experiment: %s\n", warning.c_str());
    }
    mpi_evaluator = std::make_unique<opt::MpiEvaluator>(experiments::stage_trials());
    o.evaluator = mpi_evaluator.get();
    o.set_context = [e = mpi_evaluator.get()](const std::string& context) { e->set_context(context); };
  }
  const experiments::WalkProgressionResult r = experiments::run_walk_progression(o, stop);
  // As `kicklab optimize`: a rank that hangs keeps MPI_Finalize waiting, so the job is ended by MPI_Abort(0)
  // once the results are printed.
  const bool stuck = mpi_evaluator != nullptr && (mpi_evaluator->stuck_ranks() > 0 || mpi_evaluator->dead_ranks() > 0);
  if (mpi_evaluator != nullptr && mpi_evaluator->stuck_ranks() == 0) mpi_evaluator.reset();
  const auto finish_mpi = [&] {
    std::fflush(stdout);
    if (stuck) mpi->abort(0);
  };
  if (r.interrupted) {
    std::fprintf(stderr, "kicklab experiment: interrupted; continue with --out %s\n", r.folder.c_str());
    if (!a.json) fmt::print("experiment folder: {}\n", r.folder.string());
    finish_mpi();
    return 0;
  }
  if (a.json) {
    nlohmann::json j = experiments::walk_sets_json(r.rows, r.wall_s);
    if (o.games > 0) j["games"] = experiments::game_comparisons_json(r.games);
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{}", experiments::format_walk_sets(r.rows));
    if (o.games > 0) fmt::print("{}", experiments::format_game_comparisons(
                                         r.games, "games: goal difference left - right, mean (standard error) (kicklab | UT "
                                                  "Austin Villa 2011, 100 games)"));
    for (const auto& f : r.installed) fmt::print("installed {}\n", f.string());
    fmt::print("wall time {:.1f} s; sets.csv, results.json, walk/type<N>/*.toml and the stage runs type<N>/ in\n",
               r.wall_s);
    fmt::print("experiment folder: {}\n", r.folder.string());
  }
  finish_mpi();
  return 0;
}

// formations --quick: one game per variant with 20 s halves (checks that it runs, not who is better).
constexpr int kQuickFormationGames = 1;
constexpr double kQuickFormationHalf = 20.0;

struct FormationsArgs {
  experiments::FormationsOptions options;
  int games = -1;
  std::string out;
  bool quick = false;
  bool json = false;
};

int run_formations(const FormationsArgs& a) {
  experiments::FormationsOptions o = a.options;
  if (a.quick) {
    o.games = kQuickFormationGames;
    if (o.half_time_s <= 0.0) o.half_time_s = kQuickFormationHalf;
  }
  if (a.games > 0) o.games = a.games;
  o.out = a.out;
  o.progress = !a.json;
  o.command_line = command_line();
  try {
    experiments::check_formations_options(o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const experiments::FormationsResult r = experiments::run_formations(o);
  if (a.json) {
    fmt::print("{}\n", experiments::formations_json(r).dump(2));
  } else {
    fmt::print("{}", experiments::format_formations(r));
    fmt::print("wall time {:.1f} s; formations.csv, formations.png, results.json and the teams in\n", r.wall_s);
    fmt::print("experiment folder: {}\n", r.folder.string());
  }
  std::fflush(stdout);
  return 0;
}

template <class F>
void guarded(const char* what, F&& f) {
  try {
    finish(f());
  } catch (const CLI::Error&) {
    throw;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kicklab experiment %s: %s\n", what, e.what());
    finish(kBadUsage);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kicklab experiment %s: %s\n", what, e.what());
    finish(kFailed);
  }
}

}  // namespace

void register_experiment_command(CLI::App& app) {
  CLI::App* experiment =
      app.add_subcommand("experiment", "the papers' experiments end to end: their tables beside kicklab's, figures");
  experiment->require_subcommand(1);

  auto a = std::make_shared<KickTable4Args>();
  CLI::App* kick = experiment->add_subcommand(
      "kick-table4",
      "Jouandeau & Hugel's Table IV: the expert kick, C1, C2 (from C1's result) and C3 each optimized by the "
      "evolution, then test kicks of each; prints the table beside the paper's, writes Figs. 3-6, table4.csv, "
      "results.json under the experiment folder");
  kick->add_option("--iterations", a->iterations, "iterations (candidates of k trials) per class (default 1000)");
  kick->add_option("--trials", a->trials, "k, trials per iteration (default: the task file's)");
  kick->add_option("--test-kicks", a->test_kicks, "test kicks per class (default 50)");
  kick->add_option("--jobs,-j", a->options.jobs, "local worker processes (default: all cores)");
  kick->add_option("--seed", a->options.seed, "the experiment's seed (default 1)");
  kick->add_option("--out", a->out,
                   "the experiment folder (default runs/kick-table4-<date>-<time>-s<seed>); an interrupted one "
                   "is continued");
  kick->add_option("--task", a->task_file, "the task file (default data/opt/tasks/kick_distance.toml)");
  kick->add_flag("--quick", a->quick, "a small experiment: 4 iterations of 2 trials, 3 test kicks per class");
  kick->add_flag("--json", a->json, "print {\"rows\": [...], \"wall_s\": ...} only");
  kick->callback([a] { guarded("kick-table4", [&] { return run_kick_table4(*a); }); });

  auto w = std::make_shared<WalkProgressionArgs>();
  CLI::App* walk = experiment->add_subcommand(
      "walk-progression",
      "UT Austin Villa's walk progression (paper 001 4.2, Fig. 2): goToTarget, then sprint (goToTarget held), then "
      "positioning (both held), each by CMA-ES; times every set over 10 s from standstill beside the paper's "
      "0.64 / 0.71 m/s; writes the learned sets, sets.csv and results.json under the experiment folder");
  walk->add_option("--type", w->options.types, "robot types, one progression each (repeatable; default 0)")
      ->check(CLI::Range(0, 4));
  walk->add_option("--iterations", w->iterations, "candidates per stage (default 3000; with --budget: no limit)");
  walk->add_option("--budget", w->budget,
                   "wall time for the whole experiment, shared by the stages still to run: 12h, 90m, 600s or 600");
  walk->add_option("--trials", w->trials, "trials (courses, starts) per candidate (default: each task file's)");
  walk->add_option("--jobs,-j", w->options.jobs, "local worker processes (default: all cores)");
  walk->add_option("--seed", w->options.seed, "the experiment's seed (default 1)");
  walk->add_option("--speed-runs", w->speed_runs, "timing runs per set (default 10)");
  walk->add_option("--out", w->out,
                   "the experiment folder (default runs/walk-progression-<date>-<time>-s<seed>); an interrupted one "
                   "is continued");
  walk->add_flag("--install", w->options.install,
                 "also write the learned sets into data/params/walk/type<N>/ (the agent's walk from then on), those that "
                 "fell in no timing run and none of their other walks");
  walk->add_flag("--force-install", w->options.force_install,
                 "install a learned set even when it fell in a timing run or in its other walks (backward, "
                 "sideways, turning, random commands)");
  walk->add_option("--install-dir", w->install_dir,
                   "write the learned sets into DIR/type<N>/ instead of data/params/walk (implies --install)");
  walk->add_option("--games", w->options.games,
                   "then play GoToTarget vs Initial and Final vs GoToTarget, N games each (`kicklab match --games`)")
      ->check(CLI::Range(1, 100000));
  walk->add_option("--game-jobs", w->options.game_jobs, "games at the same time (default: all cores)")
      ->check(CLI::Range(1, 4096));
  walk->add_option("--half-time", w->options.half_time_s, "the games' half in s (default: the rules' 300)")
      ->check(CLI::PositiveNumber);
  walk->add_option("--confirm", w->confirm,
                   "each stage's result: the best mean of its K best candidates evaluated again on fresh seeds "
                   "(default 5; 0: the run's best)")
      ->check(CLI::Range(0, 1000));
  walk->add_option("--confirm-trials", w->confirm_trials, "fresh seeds per confirmed candidate (default 10)")
      ->check(CLI::Range(1, 1000));
  walk->add_flag("--quick", w->quick,
                 "a small experiment: one CMA-ES batch of one trial per stage, two 3 s timing runs per set");
  walk->add_flag("--json", w->json, "print {\"sets\": [{set, type, forward_10s_mps, falls, runs, ...}], \"wall_s\"} only");
  walk->callback([w] { guarded("walk-progression", [&] { return run_walk_progression(*w); }); });

  auto f = std::make_shared<FormationsArgs>();
  CLI::App* formations = experiment->add_subcommand(
      "formations",
      "UT Austin Villa's formation evaluation (paper 001 6.3, Table 1): the team strategy final against defense, "
      "static, allball, boxes and nokick, N games each, goal difference final - variant beside the paper's; writes "
      "formations.csv, formations.png and results.json under the experiment folder");
  formations->add_option("--games", f->games, "games per variant (default 100)")->check(CLI::Range(1, 100000));
  formations->add_option("--jobs,-j", f->options.jobs, "games at the same time (default: all cores)")
      ->check(CLI::Range(1, 4096));
  formations->add_option("--seed", f->options.seed, "the first game's seed (default 1; game i plays seed + i)");
  formations->add_option("--variant", f->options.variants,
                         "play only these variants (repeatable: defense, static, allball, boxes, nokick)");
  formations->add_option("--half-time", f->options.half_time_s, "the games' half in s (default: the rules' 300)")
      ->check(CLI::PositiveNumber);
  formations->add_option("--out", f->out, "the experiment folder (default runs/formations-<date>-<time>-s<seed>)");
  formations->add_flag("--quick", f->quick, "one game of 20 s halves per variant: checks that it runs");
  formations->add_flag("--json", f->json,
                       "print {\"rows\": [{variant, games, goal_diff_mean, goal_diff_se, ...}], \"wall_s\"} only");
  formations->callback([f] { guarded("formations", [&] { return run_formations(*f); }); });
}

}  // namespace kicklab::apps
