// Body state: joint angles from the perceptors, the "up" direction and fall detection from the
// accelerometer.
#include <gtest/gtest.h>

#include <numbers>

#include "agent/world/body_estimator.hpp"
#include "agent/world/game_state_reader.hpp"
#include "synthetic.hpp"

namespace kicklab::agent_test {
namespace {

agent::BodyState settle(const Eigen::Vector3d& accel, int cycles = 60) {
  const robot::RobotModel model = robot::load_nao(0);
  agent::BodyEstimator est(model, agent::BodyEstimatorParams::from(world_parameters()));
  agent::GameInfo game;
  agent::BodyState body;
  protocol::Perception p;
  p.accel = protocol::VectorPercept{"torso", accel};
  p.gyro = protocol::VectorPercept{"torso", Eigen::Vector3d::Zero()};
  for (int i = 0; i < cycles; ++i) est.update(p, game, body);
  return body;
}

TEST(BodyEstimator, UprightAtRest) {
  const agent::BodyState b = settle({0.0, 0.0, 9.81});
  EXPECT_EQ(b.fall, agent::FallState::Upright);
  EXPECT_NEAR(b.up.z(), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(b.fallen_for, 0.0);
}

// Lying on the front, the torso's forward axis (y) points down, so gravity's reaction reads along -y.
TEST(BodyEstimator, FallDetectedForEachSide) {
  EXPECT_EQ(settle({0.0, -9.81, 0.0}).fall, agent::FallState::Front);
  EXPECT_EQ(settle({0.0, 9.81, 0.0}).fall, agent::FallState::Back);
  EXPECT_EQ(settle({9.81, 0.0, 0.0}).fall, agent::FallState::Left);
  EXPECT_EQ(settle({-9.81, 0.0, 0.0}).fall, agent::FallState::Right);
  // Tilted 30 degrees forward: not fallen.
  EXPECT_EQ(settle({0.0, -9.81 * 0.5, 9.81 * 0.866}).fall, agent::FallState::Upright);
  const agent::BodyState lying = settle({0.0, -9.81, 0.0}, 100);
  EXPECT_GT(lying.fallen_for, 1.0);
}

// Single spikes (a teleport: 29.42 on z right after init; minus gravity right after a beam) do not tip the
// estimate.
TEST(BodyEstimator, AccelerometerSpikeIgnored) {
  const robot::RobotModel model = robot::load_nao(0);
  agent::BodyEstimator est(model, agent::BodyEstimatorParams::from(world_parameters()));
  agent::GameInfo game;
  agent::BodyState body;
  protocol::Perception p;
  p.accel = protocol::VectorPercept{"torso", Eigen::Vector3d(0.0, 0.0, 9.81)};
  for (int i = 0; i < 10; ++i) est.update(p, game, body);
  p.accel->value = {25.0, 0.0, 29.42};
  est.update(p, game, body);
  EXPECT_GT(body.up.z(), 0.999);
  p.accel->value = {0.02, 0.01, -10.59};
  est.update(p, game, body);
  EXPECT_GT(body.up.z(), 0.999);
  EXPECT_EQ(body.fall, agent::FallState::Upright);
}

TEST(BodyEstimator, GyroTurnsUpBetweenAccelerometerCorrections) {
  const robot::RobotModel model = robot::load_nao(0);
  agent::BodyEstimatorParams params = agent::BodyEstimatorParams::from(world_parameters());
  params.accel_gain = 0.0;  // gyro only
  agent::BodyEstimator est(model, params);
  agent::GameInfo game;
  agent::BodyState body;
  protocol::Perception p;
  p.accel = protocol::VectorPercept{"torso", Eigen::Vector3d(0.0, 0.0, 9.81)};
  est.update(p, game, body);
  // Pitching forward (about +x) at 45 deg/s for 1 s: up tilts towards +y in the torso frame... by 45 deg.
  p.gyro = protocol::VectorPercept{"torso", Eigen::Vector3d(45.0, 0.0, 0.0)};
  for (int i = 0; i < 50; ++i) est.update(p, game, body);
  const double angle = std::atan2(std::abs(body.up.y()), body.up.z()) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(angle, 45.0, 1.0);
}

TEST(BodyEstimator, JointAnglesInModelOrderAndFeet) {
  const robot::RobotModel model = robot::load_nao(0);
  agent::BodyEstimator est(model, agent::BodyEstimatorParams::from(world_parameters()));
  agent::GameInfo game;
  agent::BodyState body;
  protocol::Perception p;
  p.joints = {{"rlj3", 30.0}, {"hj1", -90.0}, {"nosuch", 5.0}};
  p.forces = {{"lf", Eigen::Vector3d(0.0, 0.01, -0.01), Eigen::Vector3d(0.0, 0.0, 23.0)}};
  est.update(p, game, body);
  ASSERT_EQ(body.joint_angles.size(), model.joints.size());
  EXPECT_NEAR(body.joint_angles[model.joint_by_perceptor("rlj3")], std::numbers::pi / 6.0, 1e-12);
  EXPECT_NEAR(body.joint_angles[model.joint_by_perceptor("hj1")], -std::numbers::pi / 2.0, 1e-12);
  EXPECT_TRUE(body.left_foot.touching);
  EXPECT_DOUBLE_EQ(body.left_foot.force.z(), 23.0);
  EXPECT_FALSE(body.right_foot.touching);
}

TEST(GameStateReader, KeepsUnumAndSideAndScoresFromOurSide) {
  agent::GameStateReader reader(0.02);
  agent::GameInfo g;
  protocol::Perception p = protocol::parse_perception(
      "(time (now 10.00))(GS (unum 7) (team right) (sl 2) (sr 1) (t 3.00) (pm PlayOn))");
  reader.update(p, g);
  EXPECT_EQ(g.unum, 7);
  EXPECT_EQ(g.side, protocol::Side::Right);
  EXPECT_EQ(g.score_own, 1);
  EXPECT_EQ(g.score_opp, 2);
  p = protocol::parse_perception("(time (now 10.06))(GS (sl 2) (sr 1) (t 3.06) (pm PlayOn))");
  reader.update(p, g);
  EXPECT_EQ(g.unum, 7);
  EXPECT_NEAR(g.dt, 0.06, 1e-9);  // two lost cycles
  EXPECT_EQ(g.play_mode, "PlayOn");
}

}  // namespace
}  // namespace kicklab::agent_test
