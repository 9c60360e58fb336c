// `kicklab bench opt`: the optimization framework's figures (issue 7, "Speed" and "Reported figures").
//   overhead_us_per_eval: the optimizer's own ask+tell time per evaluated candidate with a trivial trial
//     function (the worst optimizer's; each one's in overhead_us_per_eval_by_optimizer), over as many
//     evaluations as the kick paper's run (1000), on the example task's search space and trial count;
//   run_loop_us_per_eval: the same through opt::run_optimization with its history, checkpoint and
//     best.params writes (CMA-ES), i.e. what a run costs per evaluation besides its trials;
//   speedup_2_workers: wall time of N trials of the example task (data/opt/tasks/leg_swing.toml, the
//     expert's parameters, seeds varying) on 1 local worker process over the same N on 2 workers, both
//     measured in this run, alternating round by round, medians (the target: >= 1.8 on 2 cores).
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "apps/commands.hpp"
#include "opt/eval/local_pool.hpp"
#include "opt/run/factory.hpp"
#include "opt/run/run.hpp"
#include "opt/task_file.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::apps {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct BenchOptArgs {
  bool json = false;
  bool quick = false;
  fs::path task_file = fs::path(KICKLAB_DATA_DIR) / "opt" / "tasks" / "leg_swing.toml";
  long evaluations = 1000;  // per optimizer for the overhead (the kick paper's ~1000 iterations)
  int trials = 32;          // example-task trials for the speedup (even: both workers get the same share)
  int rounds = 5;           // alternating 1- and 2-worker measurements, medians taken
  std::uint64_t seed = 1;
};

// A trivial trial: a sphere with a seed-dependent term (so noise-aware optimizers see noise).
opt::TrialOutcome trivial_trial(const std::vector<double>& x, std::uint64_t seed) {
  double f = 0.0;
  for (double v : x) f -= v * v;
  return {f + 1e-3 * static_cast<double>(seed % 1024), true};
}

// Microseconds of ask()+tell() per evaluation, the trials (trivial) not counted.
double optimizer_overhead_us(const std::string& name, const opt::TaskFile& file, long evaluations,
                             std::uint64_t seed) {
  const toml::node* settings = file.optimizer_settings.get(name);
  const toml::table none;
  std::unique_ptr<opt::Optimizer> o = opt::make_optimizer(
      name, file.space, settings ? *settings->as_table() : none, file.trials, seed, file.path.string());
  double optimizer_s = 0.0;
  long done = 0;
  while (done < evaluations && !o->done()) {
    Clock::time_point t = Clock::now();
    const std::vector<opt::Candidate> batch = o->ask();
    optimizer_s += seconds_since(t);
    if (batch.empty()) break;
    std::vector<opt::Evaluation> results;
    for (const opt::Candidate& c : batch) {
      opt::Evaluation e{c, {}};
      for (int k = 0; k < c.trials; ++k)
        e.outcomes.push_back(trivial_trial(c.x, opt::trial_seed(seed, c.id, k)));
      results.push_back(std::move(e));
    }
    t = Clock::now();
    o->tell(results);
    optimizer_s += seconds_since(t);
    done += static_cast<long>(batch.size());
  }
  return done > 0 ? 1e6 * optimizer_s / static_cast<double>(done) : 0.0;
}

// An in-process evaluator of the trivial trial, for the run loop's own cost.
class TrivialEvaluator : public opt::Evaluator {
 public:
  std::optional<opt::BatchResult> evaluate(const std::vector<opt::Candidate>& candidates,
                                           std::uint64_t run_seed, const std::atomic<bool>*) override {
    opt::BatchResult r;
    for (const opt::Candidate& c : candidates) {
      opt::Evaluation e{c, {}};
      for (int k = 0; k < c.trials; ++k)
        e.outcomes.push_back(trivial_trial(c.x, opt::trial_seed(run_seed, c.id, k)));
      r.evaluations.push_back(std::move(e));
      r.records.emplace_back(static_cast<std::size_t>(c.trials));
    }
    return r;
  }
  int workers() const override { return 1; }
};

double run_loop_us(const opt::TaskFile& file, long evaluations, std::uint64_t seed) {
  const fs::path folder = fs::temp_directory_path() / fmt::format("kicklab-bench-opt-{}", ::getpid());
  fs::remove_all(folder);
  const toml::node* settings = file.optimizer_settings.get("cmaes");
  const toml::table none;
  auto o = opt::make_optimizer("cmaes", file.space, settings ? *settings->as_table() : none, file.trials,
                               seed, file.path.string());
  TrivialEvaluator eval;
  opt::RunConfig c;
  c.folder = folder;
  c.seed = seed;
  c.max_evaluations = evaluations;
  c.progress = false;
  c.command_line = "kicklab bench opt";
  const std::atomic<bool> stop{false};
  const auto writer = [](const opt::SearchSpace&, const std::vector<double>&) { return std::string("\n"); };
  const Clock::time_point t = Clock::now();
  const opt::RunSummary s = opt::run_optimization(*o, eval, file.space, c, writer, stop);
  const double wall = seconds_since(t);
  fs::remove_all(folder);
  return s.evaluations > 0 ? 1e6 * wall / static_cast<double>(s.evaluations) : 0.0;
}

// A warmed pool of `jobs` workers: every worker forked and past its first trial (which builds its
// simulator) before any timing, so a short batch does not charge the start-up to the workers.
std::unique_ptr<opt::LocalPoolEvaluator> warm_pool(const opt::TrialFunction& trial,
                                                   const opt::SearchSpace& space, int jobs,
                                                   std::uint64_t first_id, std::uint64_t seed) {
  auto pool = std::make_unique<opt::LocalPoolEvaluator>(trial, jobs);
  std::vector<opt::Candidate> warm_up;
  for (int i = 0; i < 2 * jobs; ++i)
    warm_up.push_back({first_id + static_cast<std::uint64_t>(i), space.initial(), 1});
  if (!pool->evaluate(warm_up, seed)) throw std::runtime_error("the benchmark's warm-up batch was abandoned");
  return pool;
}

// Wall seconds of `trials` example-task trials (one candidate each, at the expert's point) on the pool.
double trials_wall_s(opt::LocalPoolEvaluator& pool, const opt::SearchSpace& space, int trials,
                     std::uint64_t seed) {
  std::vector<opt::Candidate> batch;
  for (int i = 0; i < trials; ++i) batch.push_back({static_cast<std::uint64_t>(i), space.initial(), 1});
  const Clock::time_point t = Clock::now();
  const auto r = pool.evaluate(batch, seed);
  const double wall = seconds_since(t);
  if (!r) throw std::runtime_error("the benchmark's batch was abandoned");
  return wall;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int run_bench_opt(const BenchOptArgs& a) {
  auto log = spdlog::stderr_color_mt("bench");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);
  const bool progress = isatty(STDERR_FILENO) != 0;
  const long evaluations = a.quick ? std::min(a.evaluations, 100L) : a.evaluations;
  const int trials = a.quick ? std::min(a.trials, 4) : a.trials;

  const opt::TaskFile file = opt::load_task_file(a.task_file);
  nlohmann::json by_optimizer = nlohmann::json::object();
  double worst = 0.0;
  for (const std::string& name : opt::optimizer_names()) {
    if (progress) std::fprintf(stderr, "overhead: %s, %ld evaluations ...\n", name.c_str(), evaluations);
    const double us = optimizer_overhead_us(name, file, evaluations, a.seed);
    by_optimizer[name] = us;
    worst = std::max(worst, us);
  }
  if (progress) std::fprintf(stderr, "run loop: %ld evaluations ...\n", evaluations);
  const double loop_us = run_loop_us(file, evaluations, a.seed);

  std::shared_ptr<tasks::OptimizationTask> task = tasks::make_optimization_task(file);
  const opt::TrialFunction trial = [task](const std::vector<double>& x, std::uint64_t seed) {
    return task->trial(x, seed);
  };
  if (progress)
    std::fprintf(stderr, "speedup: %d %s trials on 1 then 2 workers ...\n", trials, file.task.c_str());
  // 1 and 2 workers alternate round by round and each takes its median: this machine's speed drifts by
  // 20% within seconds (shared cores), which a single pair of measurements would read as (in)efficiency.
  const int rounds = a.quick ? 1 : a.rounds;
  auto pool_one = warm_pool(trial, file.space, 1, static_cast<std::uint64_t>(trials), a.seed);
  auto pool_two = warm_pool(trial, file.space, 2, static_cast<std::uint64_t>(trials), a.seed);
  std::vector<double> ones, twos;
  for (int r = 0; r < rounds; ++r) {
    ones.push_back(trials_wall_s(*pool_one, file.space, trials, a.seed));
    twos.push_back(trials_wall_s(*pool_two, file.space, trials, a.seed));
  }
  const double one = median(ones);
  const double two = median(twos);

  nlohmann::json j;
  j["overhead_us_per_eval"] = worst;
  j["overhead_us_per_eval_by_optimizer"] = by_optimizer;
  j["overhead_evaluations"] = evaluations;
  j["run_loop_us_per_eval"] = loop_us;
  j["task"] = file.task;
  j["speedup_trials"] = trials;
  j["speedup_rounds"] = rounds;
  j["wall_s_1_worker_rounds"] = ones;
  j["wall_s_2_workers_rounds"] = twos;
  j["trial_s_1_worker"] = one / trials;
  j["wall_s_1_worker"] = one;
  j["wall_s_2_workers"] = two;
  j["speedup_2_workers"] = two > 0.0 ? one / two : 0.0;
  j["speedup_target"] = 1.8;
  j["overhead_share_of_trial"] = one > 0.0 ? 1e-6 * std::max(worst, loop_us) / (one / trials) : 0.0;
  j["hardware_threads"] = std::thread::hardware_concurrency();
  j["quick"] = a.quick;
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("optimization benchmark ({} evaluations per optimizer, {} trials of {})\n", evaluations,
               trials, file.task);
    for (const auto& [name, us] : by_optimizer.items()) {
      fmt::print("  {:<10} ask+tell {:10.1f} us per evaluation\n", name, us.get<double>());
    }
    fmt::print("  run loop   {:10.1f} us per evaluation (history, checkpoint, best.params)\n", loop_us);
    fmt::print(
        "  one trial  {:10.3f} s; {} trials: {:.2f} s on 1 worker, {:.2f} s on 2: speedup {:.2f} (target "
        "1.8)\n",
        one / trials, trials, one, two, j["speedup_2_workers"].get<double>());
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

void register_bench_opt_command(CLI::App& bench) {
  auto a = std::make_shared<BenchOptArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "opt",
      "the optimizers' overhead per evaluation and the speedup of 2 local workers on the example task");
  cmd->add_flag("--json", a->json,
                "print {\"overhead_us_per_eval\", \"speedup_2_workers\", \"run_loop_us_per_eval\", ...}");
  cmd->add_flag("--quick", a->quick, "100 evaluations and 4 trials: checks that it runs");
  cmd->add_option("--task", a->task_file, "the task file of the speedup's trials")->check(CLI::ExistingFile);
  cmd->add_option("--evaluations", a->evaluations, "evaluations per optimizer for the overhead")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--trials", a->trials, "example-task trials for the speedup")->check(CLI::PositiveNumber);
  cmd->add_option("--rounds", a->rounds, "alternating 1- and 2-worker measurements (medians)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the optimizers and trials")->capture_default_str();
  cmd->callback([a] {
    try {
      finish(run_bench_opt(*a));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab bench opt: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
