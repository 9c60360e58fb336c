// The issue's accuracy figures on the embedded simulator with rcssserver3d's vision noise on (the full
// count is `kicklab bench agent`): a robot carried along a figure eight at 0.4 m/s while it scans with its
// head, the ball put near it every few seconds. The player is kicklab's full agent unless a test says
// otherwise.
#include <gtest/gtest.h>

#include <iostream>

#include "tasks/localization_run.hpp"

namespace kicklab::agent_test {
namespace {

tasks::LocalizationRunResult run(const tasks::LocalizationRunConfig& c) {
  const tasks::LocalizationRunResult r = tasks::run_localization(c);
  std::cout << "position median " << r.position_median << " m, p95 " << r.position_p95 << " m, heading median "
            << r.heading_median << " rad, ball median " << r.ball_median << " m (p95 " << r.ball_p95 << ", "
            << r.ball_errors.size() << " samples), localized " << r.localized_fraction << "\n";
  ::testing::Test::RecordProperty("localization_median_m", std::to_string(r.position_median));
  ::testing::Test::RecordProperty("localization_p95_m", std::to_string(r.position_p95));
  ::testing::Test::RecordProperty("ball_median_m", std::to_string(r.ball_median));
  return r;
}

TEST(LocalizationRun, MeetsTheIssuesAccuracyWhileMoving) {
  tasks::LocalizationRunConfig c;
  c.seconds = 40.0;
  c.speed = 0.4;
  c.seed = 1;
  const tasks::LocalizationRunResult r = run(c);
  ASSERT_GT(r.position_errors.size(), 500u);  // 40 s, a See every 3rd cycle
  ASSERT_GT(r.ball_errors.size(), 100u);
  EXPECT_LT(r.position_median, 0.1);
  EXPECT_LT(r.position_p95, 0.3);
  EXPECT_LT(r.ball_median, 0.1);
  EXPECT_GT(r.localized_fraction, 0.95);
}

// A walk's odometry is biased: 15 % too long steps and 15 % too short turns still meet the figures.
TEST(LocalizationRun, BiasedOdometryStillMeetsTheFigures) {
  tasks::LocalizationRunConfig c;
  c.seconds = 30.0;
  c.speed = 0.4;
  c.seed = 2;
  c.full_agent = false;  // the odometry is the small agent's
  c.odometry_translation_scale = 1.15;
  c.odometry_rotation_scale = 0.85;
  const tasks::LocalizationRunResult r = run(c);
  ASSERT_GT(r.position_errors.size(), 400u);
  EXPECT_LT(r.position_median, 0.1);
  EXPECT_LT(r.position_p95, 0.3);
  EXPECT_LT(r.ball_median, 0.1);
}

// The small in-process agent hands the commanded motion to the world model as odometry (what the walk
// engine will do), with the same result.
TEST(LocalizationRun, CommandedOdometryMeetsTheFigures) {
  tasks::LocalizationRunConfig c;
  c.seconds = 30.0;
  c.speed = 0.4;
  c.seed = 3;
  c.full_agent = false;
  const tasks::LocalizationRunResult r = run(c);
  ASSERT_GT(r.position_errors.size(), 400u);
  EXPECT_LT(r.position_median, 0.1);
  EXPECT_LT(r.position_p95, 0.3);
  EXPECT_LT(r.ball_median, 0.1);
}

// The head's kinematics differ per type (longer legs: a higher camera); each type localizes as well.
TEST(LocalizationRun, EveryRobotType) {
  for (int type = 1; type <= 4; ++type) {
    tasks::LocalizationRunConfig c;
    c.robot_type = type;
    c.full_agent = false;  // fixed parameters for every type (no type overlays of other concerns)
    c.seconds = 12.0;
    c.speed = 0.6;
    c.seed = 10 + static_cast<std::uint64_t>(type);
    const tasks::LocalizationRunResult r = run(c);
    EXPECT_LT(r.position_median, 0.1) << "type " << type;
    EXPECT_LT(r.position_p95, 0.3) << "type " << type;
    EXPECT_LT(r.ball_median, 0.1) << "type " << type;
  }
}

}  // namespace
}  // namespace kicklab::agent_test
