// `kicklab bench kick`: the kick optimization's speed (issue 8, "Targets"):
//   trial_s                         wall seconds of one kick-distance trial (the expert's kick, measured in
//                                   the workers, mean over the expert kicks);
//   iterations_per_s                iterations (candidates of k trials) per second of an evolution of class C1
//                                   on J local workers through the run machinery of `kicklab optimize`;
//   projected_1000_iterations_min   1000 iterations at that rate (the target: <= 15 min on 2 cores;
//                                   the paper's 48 h);
//   trials, jobs, expert_distance_mean (m, over the expert kicks).
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/commands.hpp"
#include "experiments/kick_table4.hpp"
#include "experiments/kick_task.hpp"
#include "experiments/task_run.hpp"
#include "opt/eval/local_pool.hpp"
#include "opt/run/run.hpp"

namespace kicklab::apps {

namespace {

namespace fs = std::filesystem;

constexpr long kQuickIterations = 1;  // the evolution's first: the expert with k trials
constexpr int kQuickExpertKicks = 2;
constexpr double kTargetMinutes = 15.0;  // the issue's: 1000 iterations on this 2-core machine
constexpr long kPaperIterations = 1000;

struct BenchKickArgs {
  long iterations = 40;
  int jobs = 2;
  int expert_kicks = 8;
  std::uint64_t seed = 1;
  std::string task_file;
  bool quick = false;
  bool json = false;
};

int run_bench_kick(const BenchKickArgs& a) {
  auto log = spdlog::stderr_color_mt("bench-kick");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);
  const long iterations = a.quick ? kQuickIterations : a.iterations;
  const int expert_kicks = a.quick ? kQuickExpertKicks : a.expert_kicks;
  if (iterations < 1 || a.jobs < 1 || expert_kicks < 1) throw std::runtime_error("--iterations, --jobs, --expert-kicks must be >= 1");
  experiments::KickTable4Options table;
  table.task_file = a.task_file;
  const fs::path task_file = experiments::kick_table4_task_file(table);
  const opt::TaskFile file = experiments::load_kick_table4_task(table);
  const std::shared_ptr<tasks::KickDistanceTask> task = experiments::make_kick_task(file);
  const bool tty = !a.json && ::isatty(STDERR_FILENO) != 0;

  // The expert's kicks: a trial's wall time and the expert's distance.
  std::vector<experiments::KickJob> jobs;
  for (int i = 0; i < expert_kicks; ++i) jobs.push_back({file.space.initial(), opt::trial_seed(a.seed, 0, i)});
  const auto kick = [task](const std::vector<double>& x, std::uint64_t seed) { return task->run(x, seed); };
  if (tty) std::fprintf(stderr, "expert kicks on %d workers...\n", a.jobs);
  const auto kicks = experiments::run_kicks(kick, jobs, a.jobs);
  double trial_s = 0.0, distance = 0.0;
  for (const auto& k : kicks) {
    trial_s += k.wall_s / static_cast<double>(kicks.size());
    distance += k.result.distance / static_cast<double>(kicks.size());
  }

  // One class's evolution through the run machinery, in a scratch folder.
  experiments::TaskRunRequest request;
  request.task_file = task_file;
  request.subset = "C1";
  request.seed = a.seed;
  experiments::PreparedRun run = experiments::prepare_task_run(request);
  const fs::path folder = fs::temp_directory_path() / fmt::format("kicklab-bench-kick-{}", ::getpid());
  fs::remove_all(folder);
  experiments::write_run_files(run, folder);
  opt::RunSummary summary;
  {
    opt::LocalPoolEvaluator evaluator(run.trial(), a.jobs);
    opt::RunConfig config;
    config.folder = folder;
    config.seed = run.seed;
    config.max_evaluations = iterations;
    config.progress = tty;
    config.label = "C1";
    config.subspace = &run.search;
    const std::atomic<bool>& stop = opt::install_stop_signals();
    summary = opt::run_optimization(*run.optimizer, evaluator, run.search.searched, config, run.params_writer(), stop);
  }
  fs::remove_all(folder);
  const double ips = summary.seconds > 0.0 ? static_cast<double>(summary.evaluations) / summary.seconds : 0.0;
  const double projected_min = ips > 0.0 ? static_cast<double>(kPaperIterations) / ips / 60.0 : 0.0;

  if (a.json) {
    nlohmann::json j;
    j["trial_s"] = trial_s;
    j["iterations_per_s"] = ips;
    j["projected_1000_iterations_min"] = projected_min;
    j["trials"] = run.trials;
    j["jobs"] = a.jobs;
    j["expert_distance_mean"] = distance;
    j["expert_kicks"] = expert_kicks;
    j["iterations"] = summary.evaluations;
    j["target_1000_iterations_min"] = kTargetMinutes;
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("kick-distance trial: {:.3f} s wall (mean of {} expert kicks on {} workers)\n", trial_s, expert_kicks,
               a.jobs);
    fmt::print("expert mean distance: {:.3f} m\n", distance);
    fmt::print("evolution of C1, {} iterations of {} trials on {} workers: {:.3f} iterations/s\n",
               summary.evaluations, run.trials, a.jobs, ips);
    fmt::print("projected 1000 iterations: {:.1f} min (target <= {:.0f} min; the paper: 48 h)\n", projected_min,
               kTargetMinutes);
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

void register_bench_kick_command(CLI::App& bench) {
  auto a = std::make_shared<BenchKickArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "kick", "the kick-distance trial's wall time and the C1 evolution's iterations per second, projected to 1000");
  cmd->add_option("--iterations", a->iterations, "iterations of the C1 evolution measured")->capture_default_str();
  cmd->add_option("--jobs,-j", a->jobs, "local worker processes")->capture_default_str();
  cmd->add_option("--expert-kicks", a->expert_kicks, "expert kicks timed")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed")->capture_default_str();
  cmd->add_option("--task", a->task_file, "the task file (default data/opt/tasks/kick_distance.toml)");
  cmd->add_flag("--quick", a->quick, "1 iteration and 2 expert kicks: checks that it runs");
  cmd->add_flag("--json", a->json, "print the figures as one JSON object");
  cmd->callback([a] {
    try {
      finish(run_bench_kick(*a));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab bench kick: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
