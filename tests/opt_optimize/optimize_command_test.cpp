// Issue 7's acceptance tests on the kicklab binary: the leg-swing example task optimized by CMA-ES and by
// the evolution (CLOP + pickOut) on 2 local workers and on `mpirun -np 3` (oversubscribed), with one worker
// killed mid-run (KICKLAB_TEST_KILL_TRIAL, cmd_optimize.cpp's test hook): the run completes with every
// evaluation recorded exactly once. A SIGINT + --resume pair ends in the same state as an uninterrupted run
// with the same seed. Small budgets: a few dozen evaluations.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "binary_command.hpp"
#include "run_command.hpp"
#include "shared_dir.hpp"
#include "temp_file.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using kicklab::testing::kicklab_binary;
using kicklab::testing::mpiexec;
using kicklab::testing::quoted;
using kicklab::testing::read_json;

std::string task_file() { return (kicklab::testing::source_dir() / "data/opt/tasks/leg_swing.toml").string(); }

std::vector<nlohmann::json> history(const fs::path& run) {
  std::ifstream in(run / "history.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

std::size_t history_lines(const fs::path& run) {
  std::ifstream in(run / "history.jsonl");
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// The history without wall-clock facts (times, which worker ran a trial and how often), which differ
// between runs with the same seed; what remains is what the optimizer saw and decided.
std::vector<nlohmann::json> decisions(std::vector<nlohmann::json> lines) {
  for (auto& l : lines) {
    l.erase("time_s");
    for (auto& t : l["trials"]) {
      t.erase("seconds");
      t.erase("worker");
      t.erase("attempts");
    }
  }
  return lines;
}

struct RunFolder {
  fs::path path;
  explicit RunFolder(const std::string& name) : path(kicklab::testing::unique_temp_path(name)) { fs::remove_all(path); }
  ~RunFolder() { fs::remove_all(path); }
};

// Every evaluation once: lines numbered 0..n-1, ids distinct, each with the task's 3 trials, and the killed
// trial (candidate, trial) tried twice when a kill was asked for.
void expect_complete(const fs::path& run, long evaluations, std::optional<std::pair<std::uint64_t, int>> killed) {
  const auto lines = history(run);
  ASSERT_EQ(static_cast<long>(lines.size()), evaluations);
  std::set<std::uint64_t> ids;
  int attempts = 0, trials = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["eval"].get<long>(), static_cast<long>(i));
    ids.insert(lines[i]["id"].get<std::uint64_t>());
    ASSERT_EQ(lines[i]["trials"].size(), 3u) << lines[i].dump();
    for (std::size_t t = 0; t < 3; ++t) {
      const auto& trial = lines[i]["trials"][t];
      attempts += trial["attempts"].get<int>();
      ++trials;
      if (killed && lines[i]["id"].get<std::uint64_t>() == killed->first && static_cast<int>(t) == killed->second) {
        EXPECT_GE(trial["attempts"].get<int>(), 2) << "the killed trial was not tried again: " << lines[i].dump();
      }
    }
  }
  EXPECT_EQ(ids.size(), lines.size()) << "a candidate recorded twice";
  if (killed) {
    EXPECT_GT(attempts, trials);
  }
  const nlohmann::json summary = read_json(run / "summary.json");
  EXPECT_EQ(summary["evaluations"].get<long>(), evaluations);
  EXPECT_EQ(read_json(run / "checkpoint.json")["evaluations"].get<long>(), evaluations);
  EXPECT_TRUE(fs::exists(run / "best.params"));
  EXPECT_TRUE(fs::exists(run / "task.toml"));
  EXPECT_TRUE(fs::exists(run / "command.txt"));
}

// `kicklab optimize` with the kill hook on (candidate, trial); returns the --json output.
nlohmann::json optimize(const std::string& prefix, const std::string& args, const fs::path& run,
                        std::optional<std::pair<std::uint64_t, int>> kill = std::nullopt) {
  std::string env;
  if (kill) {
    env = "KICKLAB_TEST_KILL_TRIAL=" + std::to_string(kill->first) + ":" + std::to_string(kill->second) + ":" +
          quoted((run.string() + ".killed")) + " ";
  }
  const auto r = kicklab::testing::run_command(env + prefix + kicklab_binary() + " optimize " + quoted(task_file()) + " " +
                                               args + " --json --out " + quoted(run.string()));
  fs::remove(run.string() + ".killed");
  EXPECT_EQ(r.status, 0) << r.out;
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << r.out;
    return {};
  }
}

TEST(OptimizeCommand, CmaesOnTwoLocalWorkersWithOneKilled) {
  RunFolder run("cmaes-local");
  // CMA-ES in 2-D: 6 candidates per generation; candidate 7 is in the second one.
  const nlohmann::json j = optimize("", "--optimizer cmaes --jobs 2 --max-evaluations 12", run.path, {{7, 1}});
  EXPECT_EQ(j["evaluations"].get<long>(), 12);
  EXPECT_EQ(j["run"].get<std::string>(), run.path.string());
  expect_complete(run.path, 12, {{7, 1}});
  // The trials ran on both workers.
  std::set<int> workers;
  for (const auto& l : history(run.path)) {
    for (const auto& t : l["trials"]) workers.insert(t["worker"].get<int>());
  }
  EXPECT_GE(workers.size(), 2u);
  // A real kick: the best candidate moved the ball.
  EXPECT_GT(j["best_fitness"].get<double>(), 0.1);
}

TEST(OptimizeCommand, EvolutionOnTwoLocalWorkersWithOneKilled) {
  RunFolder run("evolution-local");
  const nlohmann::json j = optimize("", "--optimizer evolution --jobs 2 --max-evaluations 10 --budget 10m", run.path, {{4, 0}});
  EXPECT_EQ(j["evaluations"].get<long>(), 10);
  expect_complete(run.path, 10, {{4, 0}});
  const auto lines = history(run.path);
  // Alg. 1: the expert's parameters first, labelled BEST; every step labelled.
  EXPECT_EQ(lines.front()["info"]["label"], "BEST");
  EXPECT_EQ(lines.front()["x"]["swing_scale"].get<double>(), 1.0);
  EXPECT_EQ(lines.front()["x"]["forward_deg"].get<double>(), 45.0);
  for (const auto& l : lines) {
    const std::string label = l["info"]["label"].get<std::string>();
    EXPECT_TRUE(label == "BEST" || label == "EQUAL" || label == "WORST") << label;
  }
  // task.toml says which optimizer ran (the task file's default is cmaes).
  std::ifstream task(run.path / "task.toml");
  const std::string text((std::istreambuf_iterator<char>(task)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("optimizer = \"evolution\""), std::string::npos) << text;
}

class OptimizeUnderMpi : public ::testing::TestWithParam<std::string> {};

TEST_P(OptimizeUnderMpi, ThreeRanksWithOneWorkerKilled) {
  if (mpiexec().empty() || !fs::exists(mpiexec())) GTEST_SKIP() << "no mpiexec";
  const std::string optimizer = GetParam();
  RunFolder run("mpi-" + optimizer);
  const long n = optimizer == "cmaes" ? 12 : 8;
  const std::pair<std::uint64_t, int> kill{optimizer == "cmaes" ? 8 : 3, 2};
  const nlohmann::json j =
      // --enable-recovery: without it OpenMPI ends the whole job when a rank dies (mpi_evaluator.hpp).
      optimize(quoted(mpiexec()) + " --allow-run-as-root --oversubscribe --enable-recovery -x KICKLAB_TEST_KILL_TRIAL -np 3 ",
               "--optimizer " + optimizer + " --max-evaluations " + std::to_string(n), run.path, kill);
  EXPECT_EQ(j["evaluations"].get<long>(), n);
  expect_complete(run.path, n, kill);
  // Rank 0 optimizes; the trials ran on ranks 1 and 2 (the killed one stops taking trials).
  std::set<int> workers;
  for (const auto& l : history(run.path)) {
    for (const auto& t : l["trials"]) workers.insert(t["worker"].get<int>());
  }
  EXPECT_FALSE(workers.empty());
  for (const int w : workers) EXPECT_TRUE(w == 1 || w == 2) << w;
}

INSTANTIATE_TEST_SUITE_P(Optimizers, OptimizeUnderMpi, ::testing::Values("cmaes", "evolution"));

// Starts `kicklab optimize` in the background (stdout and stderr to `log`); returns its pid.
pid_t spawn_optimize(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv{(kicklab::testing::binary_dir() / "kicklab").string(), "optimize"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (auto& s : argv) raw.push_back(s.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, raw[0], &actions, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int wait_exit(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string text_of(const fs::path& f) {
  std::ifstream in(f);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class SigintResume : public ::testing::TestWithParam<std::string> {};

TEST_P(SigintResume, GivesTheUninterruptedRunsState) {
  const std::string optimizer = GetParam();
  const std::string max = optimizer == "cmaes" ? "18" : "9";
  const std::size_t stop_at = optimizer == "cmaes" ? 6 : 3;  // history lines before the SIGINT
  RunFolder whole("sigint-whole-" + optimizer), cut("sigint-cut-" + optimizer);
  const std::vector<std::string> common{task_file(), "--optimizer", optimizer, "--jobs", "2", "--seed", "5",
                                        "--max-evaluations", max};

  const nlohmann::json ref = optimize("", "--optimizer " + optimizer + " --jobs 2 --seed 5 --max-evaluations " + max,
                                      whole.path);
  // The interrupted run: SIGINT once `stop_at` history lines are written (within the next batch).
  const fs::path log = cut.path.string() + ".log";
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--out", cut.path.string()});
  const pid_t pid = spawn_optimize(args, log);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (history_lines(cut.path) < stop_at && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GE(history_lines(cut.path), stop_at) << text_of(log);
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 0) << text_of(log);
  const nlohmann::json stopped = read_json(cut.path / "summary.json");
  EXPECT_EQ(stopped["stopped"], "interrupted");
  const long evaluations_at_stop = stopped["evaluations"].get<long>();
  EXPECT_LT(evaluations_at_stop, std::stol(max));
  EXPECT_EQ(static_cast<long>(history_lines(cut.path)), evaluations_at_stop);
  fs::remove(log);

  const auto r = kicklab::testing::run_command(kicklab_binary() + " optimize --resume " + quoted(cut.path.string()) +
                                               " --jobs 2 --max-evaluations " + max + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json resumed = nlohmann::json::parse(r.out);
  EXPECT_EQ(resumed["evaluations"], ref["evaluations"]);
  EXPECT_EQ(resumed["best"], ref["best"]);
  EXPECT_EQ(resumed["best_fitness"], ref["best_fitness"]);
  EXPECT_EQ(resumed["stopped"], ref["stopped"]);
  EXPECT_EQ(read_json(cut.path / "checkpoint.json")["optimizer"], read_json(whole.path / "checkpoint.json")["optimizer"]);
  EXPECT_EQ(decisions(history(cut.path)), decisions(history(whole.path)));
  EXPECT_EQ(text_of(cut.path / "best.params"), text_of(whole.path / "best.params"));
  // command.txt: the first command and the resume.
  const std::string commands = text_of(cut.path / "command.txt");
  EXPECT_NE(commands.find("--resume"), std::string::npos) << commands;
}

INSTANTIATE_TEST_SUITE_P(Optimizers, SigintResume, ::testing::Values("cmaes", "evolution"));

TEST(OptimizeCommand, BadFlagsAndFilesExitWithTwo) {
  RunFolder run("bad");
  const std::string out = " --out " + quoted(run.path.string()) + " 2>&1";
  for (const std::string& args :
       {std::string(" optimize /no/such/task.toml"), " optimize " + quoted(task_file()) + " --optimizer nope",
        " optimize " + quoted(task_file()) + " --jobs zero", " optimize " + quoted(task_file()) + " --frobnicate",
        " optimize " + quoted(task_file()) + " --budget 3x", " optimize " + quoted(task_file()) + " --budget 0m",
        std::string(" optimize --resume /no/such/run"), std::string(" optimize")}) {
    const auto r = kicklab::testing::run_command(kicklab_binary() + args + out);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find("kicklab optimize: "), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
  }
  // A bad key in a task file names the file and the key.
  const kicklab::testing::TempFile bad("bad-task.toml", "task = \"leg-swing\"\ntrials = 1\noptimizer = \"cmaes\"\n"
                                                        "colour = 3\n");
  const auto r = kicklab::testing::run_command(kicklab_binary() + " optimize " + quoted(bad.path().string()) + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("colour"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad.path().string()), std::string::npos) << r.out;
}

}  // namespace

namespace {

// `kicklab bench opt --quick --json` prints the figures as numbers (a benchmark: values not judged).
TEST(BenchOpt, QuickJsonHasTheReportedFigures) {
  const auto r = kicklab::testing::run_command(kicklab_binary() + " bench opt --quick --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"overhead_us_per_eval", "speedup_2_workers", "run_loop_us_per_eval", "wall_s_1_worker",
                          "wall_s_2_workers"}) {
    ASSERT_TRUE(j.contains(key) && j[key].is_number()) << key << ": " << r.out;
    EXPECT_GT(j[key].get<double>(), 0.0) << key;
  }
  for (const char* name : {"cmaes", "clop", "evolution"}) {
    EXPECT_GT(j["overhead_us_per_eval_by_optimizer"][name].get<double>(), 0.0) << name;
  }
  // Negligible next to a trial of the example task (the requirement): under 10% of one.
  EXPECT_LT(j["overhead_us_per_eval"].get<double>() * 1e-6, 0.1 * j["trial_s_1_worker"].get<double>());
}

}  // namespace
