// Get-up (issue 5): a kicklab agent made to fall on its front or back gets up by itself, 20 times out of 20,
// for every robot type, on the embedded simulator with its default (exact) physics and vision noise on. One
// TEST per type and side so ctest runs them in parallel.
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "tasks/getup_trials.hpp"

namespace kicklab::tasks {
namespace {

void expect_twenty_of_twenty(int type, FallSide side) {
  GetupTrialsConfig config;
  config.robot_type = type;
  config.side = side;
  config.trials = 20;
  config.seed = 1;
  const GetupTrialsResult r = run_getup_trials(config);
  const std::string what = "type " + std::to_string(type) + (side == FallSide::Front ? " front" : " back");
  EXPECT_EQ(r.trials, 20) << what;
  EXPECT_EQ(r.successes, 20) << what << ": " << r.successes << " of " << r.trials << " got up";
  ASSERT_EQ(r.times.size(), static_cast<std::size_t>(r.successes));
  for (const double t : r.times) {
    EXPECT_GT(t, 0.0) << what;
    EXPECT_LE(t, config.time_limit) << what;
  }
  if (r.successes > 0) {
    EXPECT_GT(r.median_time, 0.0) << what;
    EXPECT_LE(r.median_time, config.time_limit) << what;
  }
  ::testing::Test::RecordProperty("successes", r.successes);
  ::testing::Test::RecordProperty("median_time_s", std::to_string(r.median_time));
  std::printf("%s: %d/%d, median %.2f s from lying to standing\n", what.c_str(), r.successes, r.trials,
              r.median_time);
}

TEST(GetupTrials, Type0Front) { expect_twenty_of_twenty(0, FallSide::Front); }
TEST(GetupTrials, Type0Back) { expect_twenty_of_twenty(0, FallSide::Back); }
TEST(GetupTrials, Type1Front) { expect_twenty_of_twenty(1, FallSide::Front); }
TEST(GetupTrials, Type1Back) { expect_twenty_of_twenty(1, FallSide::Back); }
TEST(GetupTrials, Type2Front) { expect_twenty_of_twenty(2, FallSide::Front); }
TEST(GetupTrials, Type2Back) { expect_twenty_of_twenty(2, FallSide::Back); }
TEST(GetupTrials, Type3Front) { expect_twenty_of_twenty(3, FallSide::Front); }
TEST(GetupTrials, Type3Back) { expect_twenty_of_twenty(3, FallSide::Back); }
TEST(GetupTrials, Type4Front) { expect_twenty_of_twenty(4, FallSide::Front); }
TEST(GetupTrials, Type4Back) { expect_twenty_of_twenty(4, FallSide::Back); }

// A trial count of 0 runs nothing and reports nothing; a negative one is an error.
TEST(GetupTrials, TrialCountIsChecked) {
  GetupTrialsConfig config;
  config.trials = 0;
  const GetupTrialsResult r = run_getup_trials(config);
  EXPECT_EQ(r.trials, 0);
  EXPECT_EQ(r.successes, 0);
  EXPECT_TRUE(r.times.empty());
  config.trials = -1;
  EXPECT_THROW(run_getup_trials(config), std::invalid_argument);
}

}  // namespace
}  // namespace kicklab::tasks
