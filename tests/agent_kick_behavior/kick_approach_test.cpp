// KickBall and the kick-approach task on the embedded simulator (vision noise on): the robot walks up to a
// ball about 1 m ahead and kicks it toward the target without falling within 10 s, and the task runs a
// candidate to a finite fitness; the task file's errors name the file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "opt/optimizer.hpp"
#include "opt/task_file.hpp"
#include "shared_dir.hpp"
#include "tasks/kick_approach_task.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::tasks {
namespace {

opt::TaskFile shipped_file() {
  return opt::load_task_file(kicklab::testing::source_dir() / "data/opt/tasks/kick_approach.toml");
}

void print(const ApproachResult& a) {
  std::printf("  from %6.1f deg: kick %-14s kicked %d fell %d ran_into %d timed_out %d t_kick %.2f s "
              "toward %.2f m lateral %.2f m value %.2f\n",
              a.angle * 180.0 / std::numbers::pi, a.kick.c_str(), a.kicked, a.fell, a.ran_into, a.timed_out,
              a.time_to_kick, a.toward, a.lateral, a.value);
}

// Straight behind the ball, 1 m from it, the target 5 m beyond: the forward kick of either foot.
TEST(KickApproachSim, ApproachesABallAheadAndKicksItTowardTheTarget) {
  const opt::TaskFile file = shipped_file();
  KickApproachSettings s = KickApproachSettings::from_toml(file.settings, file.path.string());
  s.approaches = 1;
  const KickApproachTask task(s, file.space.names());
  const ApproachResult a = task.run_approach(file.space.initial(), 0, 7);
  print(a);
  EXPECT_TRUE(a.kicked);
  EXPECT_FALSE(a.fell);
  EXPECT_FALSE(a.ran_into);
  EXPECT_FALSE(a.timed_out);
  EXPECT_LT(a.time_to_kick, 10.0);
  EXPECT_GT(a.toward, 1.0);                                   // m toward the target
  EXPECT_LT(std::abs(std::atan2(a.lateral, a.toward)), 20.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(a.value, a.toward, 1e-12);
}

// Two approaches from the ends of the half circle (beside the ball) through the task's trial: a finite mean.
TEST(KickApproachSim, TaskRunsACandidateToAFiniteFitness) {
  const opt::TaskFile file = shipped_file();
  KickApproachSettings s = KickApproachSettings::from_toml(file.settings, file.path.string());
  s.approaches = 2;
  KickApproachTask task(s, file.space.names());
  const KickApproachResult r = task.run(file.space.initial(), 3);
  ASSERT_EQ(r.approaches.size(), 2u);
  for (const ApproachResult& a : r.approaches) print(a);
  std::printf("fitness %.3f success %d\n", r.fitness, r.success);
  EXPECT_TRUE(std::isfinite(r.fitness));
  EXPECT_GE(r.fitness, -1.0);
  EXPECT_NEAR(r.fitness, (r.approaches[0].value + r.approaches[1].value) / 2.0, 1e-12);
  // The starts are beside the ball, 180 degrees apart.
  EXPECT_NEAR(std::abs(r.approaches[0].angle - r.approaches[1].angle), std::numbers::pi, 1e-12);
  EXPECT_NEAR(r.approaches[0].start.norm(), s.radius_m, 0.1);
}

TEST(KickApproachTask, ApproachAnglesSpreadOverTheArcBehindTheBall) {
  KickApproachSettings s;
  s.ball = {0.0, 0.0};
  s.target = {5.0, 0.0};
  s.arc_deg = 180.0;
  s.approaches = 10;
  EXPECT_NEAR(approach_angle(s, 0), std::numbers::pi / 2.0, 1e-12);        // beside the ball (left)
  EXPECT_NEAR(approach_angle(s, 9), 3.0 * std::numbers::pi / 2.0, 1e-12);  // beside it (right)
  EXPECT_NEAR(approach_angle(s, 1) - approach_angle(s, 0), std::numbers::pi / 9.0, 1e-12);
  s.approaches = 1;
  EXPECT_NEAR(approach_angle(s, 0), std::numbers::pi, 1e-12);  // straight behind
}

std::string error_of(const std::string& text, const std::string& origin) {
  try {
    make_optimization_task(opt::parse_task_file(text, origin));
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

TEST(KickApproachTask, SettingsErrorsNameTheFile) {
  const std::string head = "task = \"kick-approach\"\ntrials = 1\noptimizer = \"cmaes\"\n";
  const std::string param =
      "[[parameter]]\nname = \"kick_ik.forward.wait\"\nmin = 0.1\nmax = 0.6\ninitial = 0.3\n";
  const std::string settings =
      "[settings]\nrobot_type = 0\nball_x = 0.0\nball_y = 0.0\ntarget_x = 5.0\ntarget_y = 0.0\nradius_m = 1.0\n"
      "approaches = 10\narc_deg = 180.0\nstart_spread_m = 0.05\nheading_spread_deg = 10.0\n"
      "settle_time_s = 1.0\nkick_timeout_s = 10.0\nroll_timeout_s = 6.0\nstop_distance_m = 0.01\n"
      "stop_window_s = 0.5\ntouch_distance_m = 0.05\nfall_tilt_deg = 50.0\n";
  // An unknown key, with its line.
  std::string e = error_of(head + settings + "speed = 3\n" + param, "bad_kick_task.toml");
  EXPECT_NE(e.find("bad_kick_task.toml:22"), std::string::npos) << e;
  EXPECT_NE(e.find("speed"), std::string::npos) << e;
  // A missing key.
  std::string no_radius = settings;
  no_radius.erase(no_radius.find("radius_m = 1.0\n"), 15);
  e = error_of(head + no_radius + param, "bad_kick_task.toml");
  EXPECT_NE(e.find("bad_kick_task.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("radius_m"), std::string::npos) << e;
  // A searched name that is no agent parameter; a kick that is not in the list.
  e = error_of(head + settings + "[[parameter]]\nname = \"kick_ik.forward.speed\"\nmin = 0\nmax = 1\ninitial = 0.5\n",
               "bad_kick_task.toml");
  EXPECT_NE(e.find("bad_kick_task.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("kick_ik.forward.speed"), std::string::npos) << e;
  e = error_of(head + settings + "kicks = [\"banana_kick\"]\n" + param, "bad_kick_task.toml");
  EXPECT_NE(e.find("bad_kick_task.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("banana_kick"), std::string::npos) << e;
  // The shipped file sets up.
  EXPECT_NO_THROW(make_optimization_task(shipped_file()));
}

}  // namespace
}  // namespace kicklab::tasks

namespace kicklab::tasks {
namespace {

// The shipped task's full trial (ten approaches) with its initial parameters: the figure the report quotes.
// Disabled in CI (about 20 s of wall time); run with --gtest_also_run_disabled_tests.
TEST(KickApproachSim, DISABLED_ShippedTaskInitialFitness) {
  const opt::TaskFile file = shipped_file();
  KickApproachTask task(KickApproachSettings::from_toml(file.settings, file.path.string()), file.space.names());
  const KickApproachResult r = task.run(file.space.initial(), 1);
  for (const ApproachResult& a : r.approaches) print(a);
  std::printf("fitness %.3f success %d\n", r.fitness, r.success);
  EXPECT_TRUE(std::isfinite(r.fitness));
}

}  // namespace
}  // namespace kicklab::tasks
