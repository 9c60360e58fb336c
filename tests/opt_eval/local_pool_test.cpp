// The local worker pool: same values as inline, trials in parallel, a killed or hung worker replaced with
// its trial run once more, a throwing trial named, stop, no zombies, and the socket's cost per trial.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include <gtest/gtest.h>

#include "opt/eval/inline_evaluator.hpp"
#include "opt/eval/local_pool.hpp"
#include "opt/space.hpp"
#include "synthetic_trials.hpp"
#include "temp_file.hpp"

namespace kicklab::opt {
namespace {

using testing::Faults;
using testing::synthetic_candidates;
using testing::synthetic_trial;

constexpr std::uint64_t run_seed = 77;

PoolSettings settings(double timeout_s, int max_attempts = 3) {
  PoolSettings s;
  s.timeout_s = timeout_s;
  s.max_attempts = max_attempts;
  return s;
}

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = kicklab::testing::unique_temp_path(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Every (candidate, trial) once, with the values the inline evaluator gives, bit for bit.
void expect_same_as_inline(const BatchResult& got, const std::vector<Candidate>& candidates) {
  InlineEvaluator reference(synthetic_trial());
  const BatchResult want = *reference.evaluate(candidates, run_seed);
  ASSERT_EQ(got.evaluations.size(), candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    EXPECT_EQ(got.evaluations[c].candidate.id, candidates[c].id);
    ASSERT_EQ(got.evaluations[c].outcomes.size(), static_cast<std::size_t>(candidates[c].trials));
    ASSERT_EQ(got.records[c].size(), static_cast<std::size_t>(candidates[c].trials));
    for (std::size_t t = 0; t < got.evaluations[c].outcomes.size(); ++t) {
      EXPECT_EQ(got.evaluations[c].outcomes[t].value, want.evaluations[c].outcomes[t].value) << c << "/" << t;
      EXPECT_EQ(got.evaluations[c].outcomes[t].success, want.evaluations[c].outcomes[t].success);
    }
  }
}

bool no_children_left() {
  int status = 0;
  return ::waitpid(-1, &status, WNOHANG) == -1 && errno == ECHILD;
}

TEST(LocalPool, GivesTheInlineValuesBitForBit) {
  const auto candidates = synthetic_candidates(6, 3);
  LocalPoolEvaluator pool(synthetic_trial(), 2, settings(30));
  EXPECT_EQ(pool.workers(), 2);
  const auto got = pool.evaluate(candidates, run_seed);
  ASSERT_TRUE(got);
  expect_same_as_inline(*got, candidates);
  std::map<int, int> per_worker;
  for (const auto& records : got->records)
    for (const TrialRecord& r : records) {
      EXPECT_EQ(r.attempts, 1);
      ++per_worker[r.worker];
    }
  // Only workers 1 and 2; both had work (18 trials, dynamic hand-out).
  EXPECT_EQ(per_worker.size(), 2u);
  EXPECT_GT(per_worker[1], 0);
  EXPECT_GT(per_worker[2], 0);
  // A second batch on the same workers.
  expect_same_as_inline(*pool.evaluate(candidates, run_seed), candidates);
}

TEST(LocalPool, TwoWorkersRunTwoTrialsAtOnce) {
  const auto dir = fresh_dir("overlap");
  Faults faults;
  faults.dir = dir;
  faults.sleep_s = 0.2;
  faults.timeline = true;
  const auto candidates = synthetic_candidates(2, 2);  // 4 trials of 0.2 s
  LocalPoolEvaluator pool(synthetic_trial(faults), 2, settings(30));
  ASSERT_TRUE(pool.evaluate(candidates, run_seed));
  struct Span { std::int64_t start, end, pid; };
  std::vector<Span> spans;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    Span s{};
    std::ifstream(entry.path()) >> s.start >> s.end >> s.pid;
    spans.push_back(s);
  }
  ASSERT_EQ(spans.size(), 4u);
  // Overlap between trials of different processes, against the total trial time.
  double overlap_s = 0.0, busy_s = 0.0;
  for (std::size_t i = 0; i < spans.size(); ++i) {
    busy_s += (spans[i].end - spans[i].start) * 1e-9;
    for (std::size_t j = i + 1; j < spans.size(); ++j) {
      if (spans[i].pid == spans[j].pid) continue;
      overlap_s += std::max<std::int64_t>(0, std::min(spans[i].end, spans[j].end) -
                                                 std::max(spans[i].start, spans[j].start)) * 1e-9;
    }
  }
  const double overlap_fraction = 2.0 * overlap_s / busy_s;  // 1: the two workers always together
  std::cout << "overlap_s " << overlap_s << " busy_s " << busy_s << " fraction " << overlap_fraction << "\n";
  ::testing::Test::RecordProperty("overlap_fraction", std::to_string(overlap_fraction));
  EXPECT_GT(overlap_fraction, 0.5);
  std::filesystem::remove_all(dir);
}

TEST(LocalPool, AKilledWorkerIsReplacedAndItsTrialRunOnceMore) {
  const auto dir = fresh_dir("kill");
  const auto candidates = synthetic_candidates(4, 3);
  Faults faults;
  faults.dir = dir;
  faults.kill_seed = trial_seed(run_seed, candidates[2].id, 1);
  LocalPoolEvaluator pool(synthetic_trial(faults), 2, settings(30));
  const auto pids_before = pool.worker_pids();
  const auto got = pool.evaluate(candidates, run_seed);
  ASSERT_TRUE(got);
  EXPECT_TRUE(std::filesystem::exists(dir / "killed"));
  expect_same_as_inline(*got, candidates);
  for (std::size_t c = 0; c < candidates.size(); ++c)
    for (std::size_t t = 0; t < 3; ++t) EXPECT_EQ(got->records[c][t].attempts, c == 2 && t == 1 ? 2 : 1);
  EXPECT_EQ(pool.replacements(), 1);
  const auto pids_after = pool.worker_pids();
  ASSERT_EQ(pids_after.size(), 2u);
  EXPECT_NE(pids_before, pids_after);  // one fresh fork
  std::filesystem::remove_all(dir);
}

TEST(LocalPool, AHungWorkerIsKilledAfterTheTimeout) {
  const auto dir = fresh_dir("hang");
  const auto candidates = synthetic_candidates(3, 2);
  Faults faults;
  faults.dir = dir;
  faults.hang_seed = trial_seed(run_seed, candidates[1].id, 0);
  faults.hang_s = 30.0;
  LocalPoolEvaluator pool(synthetic_trial(faults), 2, settings(0.5));
  const auto start = std::chrono::steady_clock::now();
  const auto got = pool.evaluate(candidates, run_seed);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(got);
  expect_same_as_inline(*got, candidates);
  for (std::size_t c = 0; c < candidates.size(); ++c)
    for (std::size_t t = 0; t < 2; ++t) EXPECT_EQ(got->records[c][t].attempts, c == 1 && t == 0 ? 2 : 1);
  EXPECT_EQ(pool.replacements(), 1);
  EXPECT_LT(seconds, 5.0);  // the 30 s sleep was cut at 0.5 s
}

TEST(LocalPool, ATrialThatKeepsThrowingFailsTheBatchByName) {
  const auto candidates = synthetic_candidates(3, 3);
  Faults faults;
  faults.throw_seed = trial_seed(run_seed, candidates[1].id, 2);
  LocalPoolEvaluator pool(synthetic_trial(faults), 2, settings(30, 3));
  try {
    pool.evaluate(candidates, run_seed);
    FAIL() << "no OptError";
  } catch (const OptError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("trial 2 of candidate 2"), std::string::npos) << what;
    EXPECT_NE(what.find("3 times"), std::string::npos) << what;
    EXPECT_NE(what.find("synthetic failure"), std::string::npos) << what;
  }
  // The pool is still usable.
  const auto fine = synthetic_candidates(2, 2);
  ASSERT_TRUE(pool.evaluate(fine, run_seed));
}

TEST(LocalPool, ATrialThatAlwaysKillsItsWorkerFailsTheBatchByName) {
  const auto candidates = synthetic_candidates(2, 2);
  const std::uint64_t deadly = trial_seed(run_seed, candidates[0].id, 1);
  const TrialFunction crash = [deadly](const std::vector<double>& x, std::uint64_t seed) {
    if (seed == deadly) {
      const rlimit no_core{0, 0};
      ::setrlimit(RLIMIT_CORE, &no_core);  // a crash, without a core file in the build folder
      std::raise(SIGSEGV);
    }
    return testing::synthetic_value(x, seed);
  };
  LocalPoolEvaluator pool(crash, 2, settings(30, 3));
  try {
    pool.evaluate(candidates, run_seed);
    FAIL() << "no OptError";
  } catch (const OptError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("trial 1 of candidate 1 failed 3 times"), std::string::npos) << what;
    EXPECT_NE(what.find("killed by signal 11"), std::string::npos) << what;
  }
  EXPECT_EQ(pool.replacements(), 3);
  EXPECT_EQ(pool.workers(), 2);
}

TEST(LocalPool, StopAbandonsTheBatchAndThePoolGoesOn) {
  const auto candidates = synthetic_candidates(4, 2);
  Faults slow;
  slow.sleep_s = 20.0;
  LocalPoolEvaluator pool(synthetic_trial(slow), 2, settings(60));
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  const auto start = std::chrono::steady_clock::now();
  const auto got = pool.evaluate(candidates, run_seed, &stop);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stopper.join();
  EXPECT_FALSE(got);
  EXPECT_LT(seconds, 2.0);
  EXPECT_EQ(pool.replacements(), 0);  // killed now, forked again at the next batch
  EXPECT_TRUE(pool.worker_pids().empty());
  // A stopped flag at the start: nothing runs.
  EXPECT_FALSE(pool.evaluate(candidates, run_seed, &stop));
}

TEST(LocalPool, LeavesNoProcessBehind) {
  ASSERT_TRUE(no_children_left());
  std::vector<pid_t> pids;
  {
    LocalPoolEvaluator pool(synthetic_trial(), 3, settings(30));
    ASSERT_TRUE(pool.evaluate(synthetic_candidates(3, 2), run_seed));
    pids = pool.worker_pids();
    ASSERT_EQ(pids.size(), 3u);
    for (pid_t pid : pids) EXPECT_TRUE(std::filesystem::exists("/proc/" + std::to_string(pid)));
  }
  for (pid_t pid : pids) EXPECT_FALSE(std::filesystem::exists("/proc/" + std::to_string(pid))) << pid;
  EXPECT_TRUE(no_children_left());
  // Also after a kill, a stop and an error.
  {
    const auto dir = fresh_dir("zombies");
    const auto candidates = synthetic_candidates(2, 2);
    Faults faults;
    faults.dir = dir;
    faults.kill_seed = trial_seed(run_seed, candidates[0].id, 0);
    faults.throw_seed = trial_seed(run_seed, candidates[1].id, 1);
    LocalPoolEvaluator pool(synthetic_trial(faults), 2, settings(30, 2));
    EXPECT_THROW(pool.evaluate(candidates, run_seed), OptError);
    std::filesystem::remove_all(dir);
  }
  EXPECT_TRUE(no_children_left());
}

TEST(LocalPool, TwoPoolsAtOnceShutDownOnEof) {
  // The second pool's workers must not hold the first pool's sockets open: the first pool's workers then
  // exit on EOF at once instead of waiting out the grace period for SIGKILL.
  PoolSettings patient = settings(30);
  patient.exit_grace_s = 10.0;
  auto first = std::make_unique<LocalPoolEvaluator>(synthetic_trial(), 2, patient);
  LocalPoolEvaluator second(synthetic_trial(), 2, patient);
  ASSERT_TRUE(first->evaluate(synthetic_candidates(2, 2), run_seed));
  ASSERT_TRUE(second.evaluate(synthetic_candidates(2, 2), run_seed));
  const auto start = std::chrono::steady_clock::now();
  first.reset();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 5.0);
  ASSERT_TRUE(second.evaluate(synthetic_candidates(2, 2), run_seed));
}

TEST(LocalPool, CostPerTrialThroughTheSocket) {
  constexpr int trials = 3000;
  const std::vector<Candidate> candidates{{1, {0.5, -0.25}, trials}};
  auto time_of = [&](Evaluator& evaluator) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_TRUE(evaluator.evaluate(candidates, run_seed));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  InlineEvaluator in_process(synthetic_trial());
  LocalPoolEvaluator one_worker(synthetic_trial(), 1, settings(30));
  const double inline_us = time_of(in_process) / trials * 1e6;
  const double pool_us = time_of(one_worker) / trials * 1e6;
  std::cout << "per trial: inline " << inline_us << " us, one worker " << pool_us << " us, overhead "
            << pool_us - inline_us << " us\n";
  ::testing::Test::RecordProperty("pool_overhead_us_per_trial", std::to_string(pool_us - inline_us));
  EXPECT_LT(pool_us - inline_us, 500.0);  // a round trip of two small messages, far below a trial's seconds
}

}  // namespace
}  // namespace kicklab::opt
