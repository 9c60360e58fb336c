// `kicklab optimize TASK`: one optimization run (issues 7, 8). TASK is a task file or a task name
// (`kick-distance` -> data/opt/tasks/kick_distance.toml). The task file names the scenario, the search
// space and the optimizer; --class searches one of its [subsets] (the others held at their initial values,
// which --from takes from a previous run's best), --trials sets k. The preparation is
// experiments/task_run.hpp's (shared with `kicklab experiment`); the run goes through
// opt::run_optimization (src/opt/run/run.hpp) with
// J local worker processes, or, started by mpirun/srun, with rank 0 optimizing and every other rank
// evaluating. The run folder is printed at the end; `--resume DIR` continues a stopped run exactly.
//
// Exit codes: 0 when the run ended (also by Ctrl-C/SIGTERM: the best so far is written, --resume goes
// on), 1 when it failed (a trial failing on every worker, a write error), 2 for bad flags or files.
//
// Test hook (documented, for tests/opt_optimize only): KICKLAB_TEST_KILL_TRIAL=<candidate>:<trial>:<file>
// makes the process running trial <trial> of candidate <candidate> SIGKILL itself, once: the first
// attempt creates <file> (O_EXCL) and dies; a later attempt finds it and runs the trial. This is how the
// acceptance test kills a worker mid-run without racing it from outside.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/commands.hpp"
#include "experiments/task_run.hpp"
#include "opt/eval/local_pool.hpp"
#include "opt/eval/mpi_evaluator.hpp"
#include "opt/eval/pool_settings.hpp"
#include "opt/run/factory.hpp"
#include "opt/run/run.hpp"
#include "opt/run/run_folder.hpp"
#include "opt/task_file.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::apps {

namespace {

namespace fs = std::filesystem;

// --quick without --max-evaluations: enough for a few batches of any optimizer, for tests and a first look.
constexpr long kQuickEvaluations = 12;
constexpr int kBadUsage = 2;
constexpr int kRunFailed = 1;

// A usage error: the message is printed as one line, and the command exits with 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct OptimizeArgs {
  std::string task_file;
  std::string optimizer;
  std::string subset;
  std::string from;
  std::string trials;
  std::string jobs;
  std::string seed;
  std::string max_evaluations;
  std::string budget;
  std::string trial_timeout;
  std::string out;
  std::string resume;
  bool quick = false;
  bool json = false;
  bool list = false;
  std::vector<std::string> extras;
};

template <class T>
T parse_number(const std::string& text, const std::string& flag) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || p != end) throw UsageError(flag + ": '" + text + "' is not a valid number");
  return value;
}

// The command line as typed (from /proc/self/cmdline), for command.txt.
std::string command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string line;
  std::size_t start = 0;
  while (start < all.size()) {
    std::size_t end = all.find('\0', start);
    if (end == std::string::npos) end = all.size();
    std::string arg = all.substr(start, end - start);
    if (arg.empty() || arg.find_first_of(" \t\"'$\\") != std::string::npos) {
      std::string q = "'";
      for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      arg = q + "'";
    }
    line += (line.empty() ? "" : " ") + arg;
    start = end + 1;
  }
  return line;
}

// The trial function every worker runs: the task's trial, behind the test hook above.
opt::TrialFunction trial_function(opt::TrialFunction task_trial, std::uint64_t run_seed) {
  std::optional<std::uint64_t> kill_seed;
  std::string kill_marker;
  if (const char* hook = std::getenv("KICKLAB_TEST_KILL_TRIAL")) {
    const std::string h = hook;
    const auto a = h.find(':');
    const auto b = a == std::string::npos ? a : h.find(':', a + 1);
    if (b == std::string::npos) throw UsageError("KICKLAB_TEST_KILL_TRIAL: expected <candidate>:<trial>:<file>");
    const auto candidate = parse_number<std::uint64_t>(h.substr(0, a), "KICKLAB_TEST_KILL_TRIAL");
    const auto trial = parse_number<int>(h.substr(a + 1, b - a - 1), "KICKLAB_TEST_KILL_TRIAL");
    kill_seed = opt::trial_seed(run_seed, candidate, trial);
    kill_marker = h.substr(b + 1);
  }
  return [task_trial, kill_seed, kill_marker](const std::vector<double>& x, std::uint64_t seed) {
    if (kill_seed && seed == *kill_seed) {
      const int fd = ::open(kill_marker.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
      if (fd >= 0) {
        ::close(fd);
        ::raise(SIGKILL);
      }
    }
    return task_trial(x, seed);
  };
}

int run_optimize(const OptimizeArgs& a) {
  auto log = spdlog::stderr_color_mt("optimize");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);

  if (a.list) {
    fmt::print("tasks:");
    for (const auto& n : tasks::optimization_task_names()) fmt::print(" {}", n);
    fmt::print("\ntask files (by name):");
    for (const auto& n : experiments::task_file_names()) fmt::print(" {}", n);
    fmt::print("\noptimizers:");
    for (const auto& n : opt::optimizer_names()) fmt::print(" {}", n);
    fmt::print("\n");
    return 0;
  }
  if (!a.extras.empty()) throw UsageError("unexpected argument '" + a.extras.front() + "'");
  const bool resume = !a.resume.empty();
  if (resume == !a.task_file.empty()) throw UsageError("give either TASK (a task file or name) or --resume DIR");
  if (resume && (!a.seed.empty() || !a.optimizer.empty() || !a.out.empty() || !a.subset.empty() ||
                 !a.from.empty() || !a.trials.empty())) {
    throw UsageError(
        "--resume continues a run as it was started: no --seed, --optimizer, --out, --class, --from or --trials");
  }

  opt::RunConfig config;
  config.command_line = command_line();
  config.resume = resume;
  config.progress = !a.json;
  if (!a.max_evaluations.empty()) {
    config.max_evaluations = parse_number<long>(a.max_evaluations, "--max-evaluations");
    if (config.max_evaluations < 1) throw UsageError("--max-evaluations must be >= 1");
  } else if (a.quick) {
    config.max_evaluations = kQuickEvaluations;
  }
  if (!a.budget.empty()) {
    const std::optional<double> budget = duration_seconds(a.budget);
    if (!budget) throw UsageError("--budget: '" + a.budget + "' is not a positive duration (e.g. " + kDurationExamples + ")");
    config.budget_s = *budget;
  }
  int jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  if (!a.jobs.empty()) {
    jobs = parse_number<int>(a.jobs, "--jobs");
    if (jobs < 1) throw UsageError("--jobs must be >= 1");
  }
  opt::PoolSettings pool;
  if (!a.trial_timeout.empty()) pool.timeout_s = parse_number<double>(a.trial_timeout, "--trial-timeout");

  // The task file, the searched subset and the seed: the given ones, or the run folder's on resume.
  experiments::TaskRunRequest request;
  request.optimizer = a.optimizer;
  if (!a.subset.empty()) request.subset = a.subset;
  request.from = a.from;
  if (!a.trials.empty()) {
    request.trials = parse_number<int>(a.trials, "--trials");
    if (request.trials < 1) throw UsageError("--trials must be >= 1");
  }
  if (!a.seed.empty()) request.seed = parse_number<std::uint64_t>(a.seed, "--seed");
  experiments::PreparedRun run;
  try {
    if (resume) {
      if (!fs::is_directory(a.resume)) throw UsageError("--resume " + a.resume + ": no such run folder");
      request.resume = a.resume;
    } else {
      request.task_file = experiments::resolve_task_file(a.task_file);
    }
    run = experiments::prepare_task_run(request);
  } catch (const opt::OptError& e) {
    throw UsageError(e.what());
  }
  config.seed = run.seed;
  const std::string& optimizer_name = run.optimizer_name;
  const opt::TaskFile& file = run.file;
  if (resume) {
    config.folder = a.resume;
  } else {
    const std::string subset = run.search.subset.empty() ? "" : "-" + run.search.subset;
    config.folder = a.out.empty() ? fs::path("runs") / fmt::format("{}{}-{}-{}-s{}", file.task, subset, optimizer_name,
                                                                    opt::run_folder::timestamp(), config.seed)
                                  : fs::path(a.out);
  }
  std::unique_ptr<opt::Optimizer>& optimizer = run.optimizer;
  const opt::TrialFunction trial = trial_function(run.trial(), config.seed);

  // The evaluator: under mpirun/srun rank 0 optimizes and every other rank runs trials until rank 0 is
  // done (the session outlives the evaluator: it is declared first); J local worker processes otherwise.
  std::optional<opt::MpiSession> mpi;
  std::unique_ptr<opt::Evaluator> evaluator;
  opt::MpiEvaluator* mpi_evaluator = nullptr;
  if (opt::mpi_launched()) {
    int argc = 0;
    char** argv = nullptr;
    mpi.emplace(argc, argv);
    if (mpi->rank() > 0) return opt::run_mpi_worker(trial, pool);
    if (const std::string warning = opt::mpi_recovery_warning(); !warning.empty()) {
      std::fprintf(stderr, "kicklab optimize: %s\n", warning.c_str());
    }
    auto e = std::make_unique<opt::MpiEvaluator>(trial, pool);
    mpi_evaluator = e.get();
    evaluator = std::move(e);
  } else {
    evaluator = std::make_unique<opt::LocalPoolEvaluator>(trial, jobs, pool);
  }

  if (!resume) {
    if (fs::exists(config.folder / "checkpoint.json")) {
      throw UsageError(config.folder.string() + " already holds a run: --resume it or choose another --out");
    }
    experiments::write_run_files(run, config.folder);
  }
  const std::atomic<bool>& stop = opt::install_stop_signals();
  const opt::SearchSpace& space = run.search.searched;
  config.subspace = &run.search;
  const opt::RunSummary summary =
      opt::run_optimization(*optimizer, *evaluator, space, config, run.params_writer(), stop);
  // A rank that died or hangs keeps MPI_Finalize waiting forever (OpenMPI 4.1's finalize waits for every
  // rank, --enable-recovery or not): the folder is written, so the result is printed and the job ended
  // with MPI_Abort(0) instead.
  const bool stuck =
      mpi_evaluator != nullptr && (mpi_evaluator->stuck_ranks() > 0 || mpi_evaluator->dead_ranks() > 0);
  if (mpi_evaluator == nullptr || mpi_evaluator->stuck_ranks() == 0) evaluator.reset();  // workers stopped

  nlohmann::json best = opt::run_folder::named(space, summary.best);
  if (a.json) {
    nlohmann::json j;
    j["run"] = config.folder.string();
    j["best_fitness"] = std::isfinite(summary.best_fitness) ? nlohmann::json(summary.best_fitness) : nlohmann::json();
    j["best"] = best;
    j["evaluations"] = summary.evaluations;
    j["seconds"] = summary.seconds;
    j["stopped"] = summary.stopped;
    j["optimizer"] = optimizer_name;
    j["seed"] = config.seed;
    j["class"] = run.search.subset;
    j["trials"] = run.trials;
    j["fixed"] = run.search.fixed();
    j["params"] = opt::run_folder::named(run.search.full, run.search.expand(summary.best));
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("run folder: {}\n", config.folder.string());
    std::string params;
    for (std::size_t i = 0; i < space.size(); ++i) {
      params += fmt::format("{}{} = {:.6g}", i == 0 ? "" : ", ", space[i].name, summary.best[i]);
    }
    fmt::print("best fitness {:.6g} after {} evaluations of {} trials in {:.1f} s ({}): {}\n", summary.best_fitness,
               summary.evaluations, run.trials, summary.seconds, summary.stopped, params);
    if (!run.search.is_full()) {
      std::string held;
      const nlohmann::json fixed = run.search.fixed();
      for (const auto& [name, value] : fixed.items()) {
        held += fmt::format("{}{} = {:.6g}", held.empty() ? "" : ", ", name, value.get<double>());
      }
      fmt::print("class {} searched; held: {}\n", run.search.subset, held);
    }
  }
  std::fflush(stdout);
  if (stuck) mpi->abort(0);
  return 0;
}

}  // namespace

void register_optimize_command(CLI::App& app) {
  auto a = std::make_shared<OptimizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "optimize",
      "optimize a task's parameters (CMA-ES, CLOP, the pickOut evolution) on local workers or MPI ranks; "
      "writes a run folder (history.jsonl, checkpoint.json, best.params, summary.json)");
  cmd->add_option("TASK", a->task_file,
                  "the task file, or a task name: kick-distance -> data/opt/tasks/kick_distance.toml");
  cmd->add_option("--optimizer,--method", a->optimizer, "cmaes | clop | evolution (default: the task file's)");
  cmd->add_option("--class", a->subset,
                  "search this [subsets] entry of the task file (C1, C2, C3), the others held at their initial "
                  "values (default: the file's `subset`, else every parameter)");
  cmd->add_option("--from", a->from,
                  "initial values of same-named parameters from a previous run's best (its folder or summary.json)");
  cmd->add_option("--trials", a->trials, "trials per candidate, k (default: the task file's)");
  cmd->add_option("--jobs,-j", a->jobs, "local worker processes (default: all cores; ignored under mpirun)");
  cmd->add_option("--seed", a->seed, "the run's seed: optimizer and trial seeds (default 1)");
  cmd->add_option("--max-evaluations,--iterations", a->max_evaluations,
                  "stop after this many candidates, each of k trials (Alg. 1's iterations; at the end of the batch "
                  "that reaches it)");
  cmd->add_option("--budget", a->budget, "stop after this much wall time, between batches: 12h, 90m, 600s or 600 (seconds)");
  cmd->add_option("--trial-timeout", a->trial_timeout,
                  "a worker running one trial longer is killed and the trial given to another (s)");
  cmd->add_option("--out", a->out, "the run folder (default: runs/<task>-<optimizer>-<date>-<time>-s<seed>)");
  cmd->add_option("--resume", a->resume, "continue the stopped run in this folder");
  cmd->add_flag("--quick", a->quick, "a short run (12 evaluations unless --max-evaluations): checks that it runs");
  cmd->add_flag("--json", a->json,
                "print {\"run\", \"best_fitness\", \"best\": {name: value}, \"evaluations\", ...} at the end");
  cmd->add_flag("--list", a->list, "print the known tasks and optimizers");
  // Unknown flags and bad values are this command's to report (one line, exit 2), not CLI11's.
  cmd->allow_extras();
  cmd->callback([a, cmd] {
    a->extras = cmd->remaining();
    try {
      finish(run_optimize(*a));
    } catch (const CLI::Error&) {
      throw;
    } catch (const UsageError& e) {
      std::fprintf(stderr, "kicklab optimize: %s\n", e.what());
      finish(kBadUsage);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab optimize: %s\n", e.what());
      finish(kRunFailed);
    }
  });
}

}  // namespace kicklab::apps
