// World behaviour beyond the recordings: trainer moves and sleep (quirk 13), beam orientation, contact
// events for the referee, robot removal, and several Worlds stepping in parallel threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <thread>
#include <vector>

#include "nao_run.hpp"
#include "robot/model.hpp"
#include "sim/world.hpp"

namespace kicklab::sim {
namespace {

using testing::NaoRun;

double yaw_of(const Eigen::Isometry3d& t) {
  const Eigen::Vector3d y = t.linear().col(1);  // the robot's forward axis
  return std::atan2(y.y(), y.x()) - std::numbers::pi / 2;
}

// Every behaviour test runs in both physics modes.
class WorldModes : public ::testing::TestWithParam<PhysicsMode> {};

TEST_P(WorldModes, IdleRobotFallsAsleepAndTrainerPosLeavesItHanging) {
  NaoRun run(GetParam());
  int k = 0;
  for (run.world.step(); k < 500 && run.world.robot_enabled(run.id); ++k) run.world.step();
  std::printf("idle robot asleep after %d cycles\n", k);
  ASSERT_FALSE(run.world.robot_enabled(run.id)) << "an idle standing robot should auto-disable";
  // Asleep on its feet, FRP goes on with the last awake readings, frozen (agent_msgs.txt 52..78, against the
  // spec's quirk 8): it stands on both feet with half its weight each, about 25 N for the type 0 Nao.
  const std::vector<ForceReading> last = run.world.sensors(run.id).forces;
  ASSERT_EQ(last.size(), 2u);
  for (int i = 0; i < 30; ++i) run.world.step();
  for (std::size_t s = 0; s < last.size(); ++s) {
    const ForceReading& f = run.world.sensors(run.id).forces[s];
    EXPECT_TRUE(f.touching) << "foot " << s;
    EXPECT_GT(f.force.z(), 15.0) << "foot " << s;
    EXPECT_EQ(f.force, last[s].force) << "foot " << s;
    EXPECT_EQ(f.center, last[s].center) << "foot " << s;
  }
  const Eigen::Isometry3d before = run.world.torso_pose(run.id);
  run.world.translate_robot(run.id, {3.0, 2.0, 0.9});
  for (int i = 0; i < 20; ++i) run.world.step();
  // Lifted off the ground, still asleep: no FRP.
  for (const ForceReading& f : run.world.sensors(run.id).forces) EXPECT_FALSE(f.touching);
  const Eigen::Isometry3d after = run.world.torso_pose(run.id);
  EXPECT_NEAR((after.translation() - Eigen::Vector3d(3.0, 2.0, 0.9)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((after.linear() - before.linear()).norm(), 0.0, 1e-9);
  EXPECT_FALSE(run.world.robot_enabled(run.id));
  // A hinge command wakes it and it falls to the ground.
  EXPECT_TRUE(run.world.set_joint_velocity(run.id, 0, 0.0));
  for (int i = 0; i < 50; ++i) run.step_zero();
  EXPECT_LT(run.world.torso_pose(run.id).translation().z(), 0.5);
}

TEST_P(WorldModes, BeamOrMoveOfASleepingRobotLeavesItHangingAsleep) {
  NaoRun run(GetParam());
  int k = 0;
  for (run.world.step(); k < 500 && run.world.robot_enabled(run.id); ++k) run.world.step();
  ASSERT_FALSE(run.world.robot_enabled(run.id));
  // As rcssserver3d does for agent O1 of rules_agent_O1.txt (beam, repos) and for the trainer (move ..) in
  // agent_msgs.txt: the robot is turned upright at the new place and hangs there.
  run.world.place_robot(run.id, {1.0, -2.0, 0.6}, 0.7);
  for (int i = 0; i < 20; ++i) run.world.step();
  EXPECT_FALSE(run.world.robot_enabled(run.id));
  const Eigen::Isometry3d t = run.world.torso_pose(run.id);
  EXPECT_NEAR((t.translation() - Eigen::Vector3d(1.0, -2.0, 0.6)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(yaw_of(t), 0.7, 1e-9);
  EXPECT_NEAR(run.world.sensors(run.id).accel.z(), 9.81, 1e-9);  // hanging: it reads -g, no free fall
  for (const ForceReading& f : run.world.sensors(run.id).forces) EXPECT_FALSE(f.touching);
}

TEST_P(WorldModes, PlaceRobotSetsUprightYawAndZeroesVelocities) {
  NaoRun run(GetParam());
  for (int i = 0; i < 10; ++i) run.step_zero();
  run.world.place_robot(run.id, {1.0, -2.0, 0.4}, 0.7);
  const Eigen::Isometry3d t = run.world.torso_pose(run.id);
  EXPECT_NEAR(yaw_of(t), 0.7, 1e-9);
  EXPECT_NEAR(t.linear().col(2).z(), 1.0, 1e-9);
  EXPECT_NEAR(run.world.torso_velocity(run.id).norm(), 0.0, 1e-12);
  // The feet keep their place relative to the torso (rigid move).
  const Eigen::Vector3d foot =
      t.inverse() * run.world.body_pose(run.id, run.model.body_by_name("rfoot")).translation();
  EXPECT_NEAR((foot - run.model.bodies[run.model.body_by_name("rfoot")].position).norm(), 0.0, 1e-4);
  for (int i = 0; i < 100; ++i) run.step_zero();
  EXPECT_NEAR(run.torso_z(), 0.3839, 0.001);
  EXPECT_NEAR(yaw_of(run.world.torso_pose(run.id)), 0.7, 0.01);
}

TEST_P(WorldModes, ContactEventsReportBallRobotAndGround) {
  NaoRun run(GetParam());
  const robot::RobotModel& m = run.model;
  const RobotId other =
      run.world.add_robot(m, {-5.0, 0.16, 0.4}, -std::numbers::pi / 2);  // shoulder to shoulder
  // The overlapping arms push the robots apart and one hops onto its neighbour for a few cycles (the
  // chaotic part: when it lands differs between the modes), so look at cycles 30-60 for both kinds.
  bool ground = false, robot = false;
  for (int i = 0; i < 60 && !(ground && robot); ++i) {
    for (std::size_t j = 0; j < m.joints.size(); ++j) run.world.set_joint_velocity(other, j, 0.0);
    run.step_zero();
    if (i < 30) continue;
    for (const ContactEvent& e : run.world.contacts()) {
      ground = ground || (e.other == ContactEvent::Other::Ground && e.robot == run.id &&
                          m.bodies[e.body].name.find("foot") != std::string::npos);
      robot = robot || (e.other == ContactEvent::Other::Robot && e.robot == run.id && e.other_robot == other);
    }
  }
  EXPECT_TRUE(ground);
  // Arms 0.196 apart at 0.16 spacing: the upper arms (0.07 wide) overlap.
  EXPECT_TRUE(robot);
  // A ball rolled into the robot's feet from the front.
  run.world.set_ball_position({-4.5, -0.055, 0.042});
  run.world.set_ball_velocity({-2.0, 0.0, 0.0});
  bool ball = false;
  for (int i = 0; i < 40 && !ball; ++i) {
    run.step_zero();
    for (const ContactEvent& e : run.world.contacts())
      ball = ball || (e.other == ContactEvent::Other::Ball && e.robot == run.id);
  }
  EXPECT_TRUE(ball);
  EXPECT_LT(run.world.ball_velocity().x(), 0.5);  // it was stopped or turned back
}

TEST_P(WorldModes, RemovedRobotIsGoneAndIdsAreNotReused) {
  NaoRun run(GetParam());
  const RobotId b = run.world.add_robot(run.model, {0, 0, 0.4});
  run.world.step();
  run.world.remove_robot(run.id);
  EXPECT_FALSE(run.world.has_robot(run.id));
  EXPECT_EQ(run.world.robots(), std::vector<RobotId>{b});
  const RobotId c = run.world.add_robot(run.model, {2, 0, 0.4});
  EXPECT_NE(c, run.id);
  EXPECT_NE(c, b);
  for (int i = 0; i < 10; ++i) run.world.step();
  EXPECT_THROW(run.world.sensors(run.id), std::out_of_range);
}

// Two robots that drive every joint, meet a ball and each other and fall: every joint angle, sensor and
// body pose of every cycle, in one vector.
std::vector<double> record_scuffle(const SimSpec& spec) {
  const robot::RobotModel model = robot::load_nao(0);
  std::vector<double> out;
  World w(spec, 11);
  const RobotId a = w.add_robot(model, {-0.3, 0, 0.4}, 0.0);
  const RobotId b = w.add_robot(model, {0.3, 0.05, 0.4}, std::numbers::pi);
  w.set_ball_position({0, 0.3, 0.5});
  for (int k = 0; k < 120; ++k) {
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      w.set_joint_velocity(a, j, k < 60 ? std::sin(0.1 * k + static_cast<double>(j)) : 0.0);
      w.set_joint_velocity(b, j, k < 60 ? std::cos(0.07 * k + static_cast<double>(j)) : 0.0);
    }
    w.step();
    for (RobotId id : {a, b}) {
      const RobotSensors& s = w.sensors(id);
      out.insert(out.end(), s.joint_angles.begin(), s.joint_angles.end());
      for (int i = 0; i < 3; ++i) out.insert(out.end(), {s.gyro[i], s.accel[i]});
      for (const ForceReading& f : s.forces) out.insert(out.end(), {f.force.x(), f.force.z(), f.center.y()});
      for (std::size_t body = 0; body < model.bodies.size(); ++body) {
        const Eigen::Isometry3d t = w.body_pose(id, body);
        out.insert(out.end(), t.matrix().data(), t.matrix().data() + 16);
      }
    }
    const Eigen::Vector3d ball = w.ball_position();
    out.insert(out.end(), {ball.x(), ball.y(), ball.z()});
  }
  return out;
}

// Same seed, same bytes, in both modes.
TEST_P(WorldModes, SameSeedGivesTheSameBytes) {
  SimSpec spec = default_sim_spec();
  spec.physics.mode = GetParam();
  const std::vector<double> first = record_scuffle(spec), second = record_scuffle(spec);
  ASSERT_EQ(first.size(), second.size());
  EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(double)), 0);
  bool moved = false;  // the run is not trivially still
  for (std::size_t i = 0; i < first.size() && !moved; ++i) moved = std::abs(first[i]) > 0.1;
  EXPECT_TRUE(moved);
}

// Fast mode's unbounded motor rows (PhysicsSpec::fast_unbounded_motors) give the bounded problem's
// solution: the scuffle (where motors do hit their bounds and steps are redone) matches the always-bounded
// run up to rounding.
TEST(WorldBehaviour, FastUnboundedMotorsGiveTheBoundedSolution) {
  SimSpec spec = default_sim_spec();
  spec.physics.mode = PhysicsMode::Fast;
  const std::vector<double> unbounded = record_scuffle(spec);
  spec.physics.fast_unbounded_motors = false;
  const std::vector<double> bounded = record_scuffle(spec);
  ASSERT_EQ(unbounded.size(), bounded.size());
  double worst = 0;
  for (std::size_t i = 0; i < bounded.size(); ++i)
    worst = std::max(worst, std::abs(unbounded[i] - bounded[i]));
  std::printf("unbounded vs bounded motor rows: worst difference %.3g\n", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST_P(WorldModes, WorldsInParallelThreadsGiveTheSameResultAsAlone) {
  const robot::RobotModel model = robot::load_nao(0);
  auto simulate = [&model](Eigen::Vector3d* torso, Eigen::Vector3d* ball) {
    SimSpec spec = default_sim_spec();
    spec.physics.mode = GetParam();
    World w(spec, 7);
    const RobotId id = w.add_robot(model, {-5, 0, 0.4}, 0.3);
    w.set_ball_position({0, 0, 1});
    for (int k = 0; k < 150; ++k) {
      for (std::size_t j = 0; j < model.joints.size(); ++j)
        w.set_joint_velocity(id, j, k < 50 && (j % 3 == 0) ? 0.5 : 0.0);
      w.step();
    }
    *torso = w.torso_pose(id).translation();
    *ball = w.ball_position();
  };
  Eigen::Vector3d torso0, ball0;
  simulate(&torso0, &ball0);
  constexpr int kThreads = 4;
  std::vector<Eigen::Vector3d> torso(kThreads), ball(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back(simulate, &torso[t], &ball[t]);
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(torso[t], torso0) << "thread " << t;
    EXPECT_EQ(ball[t], ball0) << "thread " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, WorldModes, ::testing::Values(PhysicsMode::Exact, PhysicsMode::Fast),
                         [](const auto& info) {
                           return info.param == PhysicsMode::Exact ? "Exact" : "Fast";
                         });

TEST(WorldBehaviour, OdeSecondsCountsTimeInsideTheStep) {
  NaoRun run;
  EXPECT_EQ(run.world.ode_seconds(), 0.0);
  for (int i = 0; i < 20; ++i) run.step_zero();
  EXPECT_GT(run.world.ode_seconds(), 0.0);
  EXPECT_LT(run.world.ode_seconds(), 5.0);
  EXPECT_NEAR(run.world.time(), 20 * 0.02, 1e-12);
}

}  // namespace
}  // namespace kicklab::sim

namespace kicklab::sim {
namespace {

// The goals are solid: a ball shot into the left post from the field bounces back; one shot into the goal
// mouth stops at the back wall behind the goal line.
TEST(WorldBehaviour, BallBouncesOffGoalPostAndBackWall) {
  World world(default_sim_spec(), 1);
  const FieldSpec& f = world.spec().field;
  ASSERT_FALSE(f.goal.colliders.empty());
  const double post_y = f.goal_width / 2 + 0.02;
  world.set_ball_position({-13.0, post_y, 0.3});
  world.set_ball_velocity({-6.0, 0.0, 0.0});
  double min_x = 0;
  for (int k = 0; k < 50; ++k) {
    world.step();
    min_x = std::min(min_x, world.ball_position().x());
  }
  std::printf("ball at the post: min x %.3f, then vx %.2f\n", min_x, world.ball_velocity().x());
  EXPECT_GT(min_x, -f.length / 2 - 0.05);             // stopped at the post's front face (x = -15)
  EXPECT_GT(world.ball_position().x(), min_x + 0.1);  // and came back

  world.set_ball_position({-13.0, 0.0, 0.042});
  world.set_ball_velocity({-6.0, 0.0, 0.0});
  min_x = 0;
  for (int k = 0; k < 100; ++k) {
    world.step();
    min_x = std::min(min_x, world.ball_position().x());
  }
  std::printf("ball into the goal: min x %.3f\n", min_x);
  EXPECT_LT(min_x, -f.length / 2 - 0.1);                         // crossed the line
  EXPECT_GT(min_x, -f.length / 2 - f.goal_depth + 0.02 - 0.01);  // but not through the back wall
}

}  // namespace
}  // namespace kicklab::sim
