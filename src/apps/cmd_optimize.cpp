// `kicklab optimize TASK_FILE`: one optimization run (issue 7). The task file names the scenario, the
// search space and the optimizer; the run goes through opt::run_optimization (src/opt/run/run.hpp) with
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

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", &tm);
  return buffer;
}

// The task file's text with its top-level `optimizer = ...` line replaced when --optimizer chose another,
// so that task.toml says what the run used (resume rebuilds the optimizer from it) and keeps its comments.
std::string task_copy(const opt::TaskFile& file, const std::string& text, const std::string& optimizer) {
  if (optimizer == file.optimizer) return text;
  const toml::table root = toml::parse(text, file.path.string());
  const toml::node* node = root.get("optimizer");
  const auto line_number = static_cast<long>(node->source().begin.line);
  std::istringstream in(text);
  std::string out;
  long n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (n == line_number) {
      line = fmt::format("optimizer = \"{}\"  # --optimizer {} (the task file says \"{}\")", optimizer, optimizer,
                         file.optimizer);
    }
    out += line + "\n";
  }
  return out;
}

// The trial function every worker runs: the task's trial, behind the test hook above.
opt::TrialFunction trial_function(std::shared_ptr<tasks::OptimizationTask> task, std::uint64_t run_seed) {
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
  return [task, kill_seed, kill_marker](const std::vector<double>& x, std::uint64_t seed) {
    if (kill_seed && seed == *kill_seed) {
      const int fd = ::open(kill_marker.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
      if (fd >= 0) {
        ::close(fd);
        ::raise(SIGKILL);
      }
    }
    return task->trial(x, seed);
  };
}

int run_optimize(const OptimizeArgs& a) {
  auto log = spdlog::stderr_color_mt("optimize");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);

  if (a.list) {
    fmt::print("tasks:");
    for (const auto& n : tasks::optimization_task_names()) fmt::print(" {}", n);
    fmt::print("\noptimizers:");
    for (const auto& n : opt::optimizer_names()) fmt::print(" {}", n);
    fmt::print("\n");
    return 0;
  }
  if (!a.extras.empty()) throw UsageError("unexpected argument '" + a.extras.front() + "'");
  const bool resume = !a.resume.empty();
  if (resume == !a.task_file.empty()) throw UsageError("give either TASK_FILE or --resume DIR");
  if (resume && (!a.seed.empty() || !a.optimizer.empty() || !a.out.empty())) {
    throw UsageError("--resume continues a run as it was started: no --seed, --optimizer or --out");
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
    config.budget_s = parse_number<double>(a.budget, "--budget");
    if (!(config.budget_s > 0.0)) throw UsageError("--budget must be > 0 seconds");
  }
  int jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  if (!a.jobs.empty()) {
    jobs = parse_number<int>(a.jobs, "--jobs");
    if (jobs < 1) throw UsageError("--jobs must be >= 1");
  }
  opt::PoolSettings pool;
  if (!a.trial_timeout.empty()) pool.timeout_s = parse_number<double>(a.trial_timeout, "--trial-timeout");

  // The task file and the seed: the given ones, or the run folder's on resume.
  std::string text;
  opt::TaskFile file;
  try {
    if (resume) {
      config.folder = a.resume;
      if (!fs::is_directory(config.folder)) throw UsageError("--resume " + a.resume + ": no such run folder");
      file = opt::load_task_file(config.folder / "task.toml");
      config.seed = opt::run_folder::read_checkpoint(config.folder).seed;
    } else {
      if (!fs::is_regular_file(a.task_file)) throw UsageError(a.task_file + ": no such task file");
      text = opt::run_folder::read_text(a.task_file);
      file = opt::load_task_file(a.task_file);
      config.seed = a.seed.empty() ? 1 : parse_number<std::uint64_t>(a.seed, "--seed");
    }
  } catch (const opt::OptError& e) {
    throw UsageError(e.what());
  }
  const std::string optimizer_name = a.optimizer.empty() ? file.optimizer : a.optimizer;
  if (!resume) {
    config.folder = a.out.empty() ? fs::path("runs") / fmt::format("{}-{}-{}-s{}", file.task, optimizer_name,
                                                                    timestamp(), config.seed)
                                  : fs::path(a.out);
  }

  std::shared_ptr<tasks::OptimizationTask> task;
  std::unique_ptr<opt::Optimizer> optimizer;
  try {
    task = tasks::make_optimization_task(file);
    const toml::node* settings = file.optimizer_settings.get(optimizer_name);
    const toml::table no_settings;
    optimizer = opt::make_optimizer(optimizer_name, file.space, settings ? *settings->as_table() : no_settings,
                                    file.trials, config.seed,
                                    file.path.string() + ": [optimizer_settings." + optimizer_name + "]");
  } catch (const opt::OptError& e) {
    throw UsageError(e.what());
  }
  const opt::TrialFunction trial = trial_function(task, config.seed);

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
    fs::create_directories(config.folder);
    opt::run_folder::write_atomically(config.folder / "task.toml", task_copy(file, text, optimizer_name));
  }
  const std::atomic<bool>& stop = opt::install_stop_signals();
  const opt::SearchSpace& space = file.space;
  const auto write_params = [&task](const opt::SearchSpace& s, const std::vector<double>& x) {
    return task->format_params(s, x);
  };
  const opt::RunSummary summary = opt::run_optimization(*optimizer, *evaluator, space, config, write_params, stop);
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
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("run folder: {}\n", config.folder.string());
    std::string params;
    for (std::size_t i = 0; i < space.size(); ++i) {
      params += fmt::format("{}{} = {:.6g}", i == 0 ? "" : ", ", space[i].name, summary.best[i]);
    }
    fmt::print("best fitness {:.6g} after {} evaluations in {:.1f} s ({}): {}\n", summary.best_fitness,
               summary.evaluations, summary.seconds, summary.stopped, params);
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
  cmd->add_option("TASK_FILE", a->task_file, "the task file (data/opt/tasks/*.toml)");
  cmd->add_option("--optimizer", a->optimizer, "cmaes | clop | evolution (default: the task file's)");
  cmd->add_option("--jobs,-j", a->jobs, "local worker processes (default: all cores; ignored under mpirun)");
  cmd->add_option("--seed", a->seed, "the run's seed: optimizer and trial seeds (default 1)");
  cmd->add_option("--max-evaluations", a->max_evaluations,
                  "stop after this many candidates (at the end of the batch that reaches it)");
  cmd->add_option("--budget", a->budget, "stop after this many wall seconds (between batches)");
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
