// The MPI evaluator under a real mpirun (-np 3, oversubscribed): every trial once with the inline values,
// a SIGKILLed worker rank and a hung one (both need --enable-recovery: without it OpenMPI aborts the job),
// and -np 1 running inline. The test program is test_mpi_eval_prog (mpi_prog/main.cpp).
#include <cstdio>
#include <set>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include <gtest/gtest.h>

#include "opt/eval/mpi_evaluator.hpp"
#include "temp_file.hpp"

namespace kicklab::opt {
namespace {

struct Launch {
  int exit_code = -1;
  std::string output;
  nlohmann::json summary;
};

Launch launch(int ranks, const std::string& mode, const std::string& mpirun_options) {
  const auto dir = kicklab::testing::unique_temp_path("mpi-" + mode);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // `timeout` keeps a hung job from outliving the test; root needs the two OMPI_ALLOW variables.
  const std::string command = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout -s KILL 50 " +
                              std::string(KICKLAB_MPIEXEC) + " --oversubscribe " + mpirun_options + " -np " +
                              std::to_string(ranks) + " " + KICKLAB_MPI_EVAL_PROG + " " + mode + " " +
                              dir.string() + " 2>&1";
  Launch result;
  if (std::string(KICKLAB_MPIEXEC).empty()) {
    ADD_FAILURE() << "CMake found no mpirun (MPIEXEC_EXECUTABLE): install openmpi-bin";
    return result;
  }
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) result.output += buffer;
  result.exit_code = ::pclose(pipe);
  const auto at = result.output.find("SUMMARY ");
  if (at != std::string::npos) {
    const auto end = result.output.find('\n', at);
    result.summary = nlohmann::json::parse(result.output.substr(at + 8, end - at - 8));
  }
  std::filesystem::remove_all(dir);
  return result;
}

// Every (candidate, trial) once; attempts 2 for the victim when `victim_retried`.
void expect_all_once(const nlohmann::json& s, bool victim_retried) {
  ASSERT_TRUE(s.contains("trials"));
  EXPECT_TRUE(s["equal_inline"].get<bool>());
  std::set<std::pair<int, int>> seen;
  for (const auto& t : s["trials"]) {
    const int c = t["candidate"], trial = t["trial"];
    EXPECT_TRUE(seen.insert({c, trial}).second);
    const bool victim = c == s["victim"]["candidate"].get<int>() && trial == s["victim"]["trial"].get<int>();
    EXPECT_EQ(t["attempts"].get<int>(), victim && victim_retried ? 2 : 1) << c << "/" << trial;
    EXPECT_GE(t["worker"].get<int>(), 1);
    EXPECT_LT(t["worker"].get<int>(), s["size"].get<int>());
  }
  EXPECT_EQ(seen.size(), 20u);
}

TEST(MpiEvaluator, ThreeRanksRunEveryTrialOnceWithTheInlineValues) {
  const Launch run = launch(3, "plain", "");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_FALSE(run.summary.is_null()) << run.output;
  EXPECT_TRUE(run.summary["launched"].get<bool>());
  EXPECT_EQ(run.summary["size"], 3);
  EXPECT_EQ(run.summary["workers"], 2);
  EXPECT_EQ(run.summary["dead_ranks"], 0);
  expect_all_once(run.summary, false);
}

TEST(MpiEvaluator, OneRankRunsInline) {
  const Launch run = launch(1, "plain", "");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_FALSE(run.summary.is_null()) << run.output;
  EXPECT_EQ(run.summary["workers"], 1);
  EXPECT_TRUE(run.summary["equal_inline"].get<bool>());
  for (const auto& t : run.summary["trials"]) EXPECT_EQ(t["worker"], 0);
}

TEST(MpiEvaluator, AKilledRankHasItsTrialRunByAnother) {
  const Launch run = launch(3, "kill", "--enable-recovery");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_FALSE(run.summary.is_null()) << run.output;
  EXPECT_EQ(run.summary["dead_ranks"], 1);
  EXPECT_EQ(run.summary["warning"], "");
  expect_all_once(run.summary, true);
  EXPECT_LT(run.summary["seconds"].get<double>(), 10.0);  // found gone at once, not after the 20 s timeout
}

TEST(MpiEvaluator, AHungRankIsGivenUpAfterTheTimeout) {
  const Launch run = launch(3, "hang", "--enable-recovery");
  // OpenMPI's own teardown after the killed rank once never returned in a clean-clone CI run ("PMIX ERROR:
  // BAD-PARAM ... pmix_event_notification.c", the job killed by the 50 s timeout after rank 0 had printed a
  // correct summary). That is the MPI runtime's, not the evaluator's: the summary below still judges it.
  if (run.exit_code != 0 && run.output.find("PMIX ERROR") != std::string::npos) {
    std::printf("note: mpirun's teardown failed (PMIx); the summary is checked\n");
  } else {
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  ASSERT_FALSE(run.summary.is_null()) << run.output;
  EXPECT_EQ(run.summary["dead_ranks"], 1);
  EXPECT_EQ(run.summary["stuck_ranks"], 0);  // same host: killed, so MPI_Finalize does not wait for it
  expect_all_once(run.summary, true);
  EXPECT_LT(run.summary["seconds"].get<double>(), 10.0);  // the 20 s sleep cut at the 1 s timeout
}

TEST(MpiEvaluator, ALateReplyFromARankGivenUpIsDropped) {
  // Without --enable-recovery rank 0 does not kill the slow rank (that would abort the job): it is given up
  // after the 1 s timeout, its trial runs on the other rank, and its reply at 2 s is dropped.
  const Launch run = launch(3, "late", "");
  ASSERT_EQ(run.exit_code, 0) << run.output;  // it got the stop message when it woke: MPI_Finalize ended
  ASSERT_FALSE(run.summary.is_null()) << run.output;
  EXPECT_EQ(run.summary["dead_ranks"], 1);
  EXPECT_EQ(run.summary["stuck_ranks"], 1);
  EXPECT_EQ(run.summary["dropped_replies"], 1);
  expect_all_once(run.summary, true);
  // The later batches went only to the rank still alive.
  ASSERT_EQ(run.summary["later_workers"].size(), 1u);
  const int dead = run.summary["later_workers"][0].get<int>() == 1 ? 2 : 1;
  for (const auto& t : run.summary["trials"]) {
    if (t["attempts"] == 2) {
      EXPECT_NE(t["worker"].get<int>(), dead);
    }
  }
}

TEST(MpiEvaluator, WithoutRecoveryAKilledRankAbortsTheJob) {
  // OpenMPI 4.1's default, documented in mpi_evaluator.hpp: mpirun aborts the whole job (rank 0 may or
  // may not print its summary first: these trials take microseconds, the abort some milliseconds).
  const Launch run = launch(3, "kill", "");
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("exited on signal 9"), std::string::npos) << run.output;
}

TEST(MpiEvaluator, StopAbandonsABatchAndItsLateRepliesAreDropped) {
  const Launch run = launch(3, "stop", "");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_FALSE(run.summary.is_null()) << run.output;
  EXPECT_TRUE(run.summary["stopped"].get<bool>());
  EXPECT_LT(run.summary["stop_seconds"].get<double>(), 0.25);  // stopped at 0.1 s, before the 0.3 s trials
  EXPECT_EQ(run.summary["dropped_replies"], 2);                 // the two trials in flight at the stop
  EXPECT_EQ(run.summary["dead_ranks"], 0);
  expect_all_once(run.summary, false);  // the batch again, whole, on the same ranks
  // Dynamic hand-out: both worker ranks ran trials of 0.3 s (20 of them: 3 s on two ranks, 6 s on one).
  std::set<int> ranks;
  for (const auto& t : run.summary["trials"]) ranks.insert(t["worker"].get<int>());
  EXPECT_EQ(ranks, (std::set<int>{1, 2}));
  std::cout << "20 trials of 0.3 s on 2 ranks: " << run.summary["seconds"].get<double>() << " s\n";
}

TEST(MpiEvaluator, CostPerTrialRoundTrip) {
  const Launch run = launch(3, "bench", "");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_FALSE(run.summary.is_null()) << run.output;
  EXPECT_TRUE(run.summary["equal_inline"].get<bool>());
  const double us = run.summary["us_per_trial"].get<double>();
  std::cout << "MPI: " << us << " us per trivial trial over 2 worker ranks\n";
  ::testing::Test::RecordProperty("mpi_us_per_trial", std::to_string(us));
  EXPECT_LT(us, 5000.0);  // naps of idle_nap_s between probes bound it; far below a trial's seconds
}

TEST(MpiEvaluator, NotLaunchedWithoutMpirun) {
  // ctest does not start this test under mpirun, so the plain binary never needs MPI.
  EXPECT_FALSE(mpi_launched());
  EXPECT_EQ(mpi_recovery_warning(), "");
}

}  // namespace
}  // namespace kicklab::opt
