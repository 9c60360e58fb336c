// `kicklab experiment NAME ...`: the papers' experiments, one command each, printing the paper's table beside
// kicklab's and writing figures and results under a run folder printed at the end. Issue 8:
// `experiment kick-table4` (Jouandeau & Hugel's Table IV and Figs. 3-6, src/experiments/kick_table4.hpp).
//
// Exit codes: 0 when the experiment ended (also by Ctrl-C: each class's run folder keeps its history, and
// the same command with --out FOLDER continues), 1 when it failed, 2 for bad flags or files.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "apps/commands.hpp"
#include "experiments/kick_table4.hpp"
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
}

}  // namespace kicklab::apps
