// Hinge effectors against rcssserver3d's joints.txt: the whole open-loop programme (squat, arm swings,
// head yaw, head pitch into its stop) replayed command by command with the recording's one-cycle pipeline.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>

#include "nao_run.hpp"
#include "physics_fixture.hpp"
#include "shared_dir.hpp"

namespace kicklab::sim {
namespace {

using testing::NaoRun;

constexpr double kDeg = 180.0 / std::numbers::pi;

class Joints : public ::testing::TestWithParam<PhysicsMode> {};

TEST_P(Joints, ReplayOfJointsTxtFollowsTheRecording) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d-physics/joints.txt");
  const auto rec = testing::read_robot_recording(file);
  ASSERT_GT(rec.size(), 400u);
  NaoRun run(GetParam());
  const robot::RobotModel& m = run.model;
  const std::size_t hj2 = m.joint_by_perceptor("hj2");
  ASSERT_NE(hj2, robot::RobotModel::npos);

  double worst = 0, rec_zmin = 1, sim_zmin = 1, worst_z = 0, rec_last_z = 0;
  double worst_gyr = 0, worst_acc = 0, max_gyr = 0;
  std::string worst_at;
  double rec_hj2_max = -1e9, sim_hj2_max = -1e9;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    // The reply to percept k-2 acts during the step that produces percept k.
    std::map<std::string, double> cmd;
    if (k >= 2) cmd = testing::parse_cmd(rec[k - 2].cmd);
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      auto it = cmd.find(m.joints[j].effector);
      run.world.set_joint_velocity(run.id, j, it == cmd.end() ? 0.0 : it->second);
    }
    run.world.step();
    const RobotSensors& s = run.world.sensors(run.id);
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      const double r = rec[k].at(m.joints[j].perceptor);
      const double d = std::abs(s.joint_angles[j] * kDeg - r);
      // The head pitch bounces at its stop with restitution 1: compare its envelope below, not each cycle.
      if (j == hj2 && r > 40.0) continue;
      if (d > worst) {
        worst = d;
        worst_at = m.joints[j].perceptor + " line " + std::to_string(k);
      }
    }
    // Gyro (deg/s) and accelerometer (m/s^2) in the torso frame, as printed with 2 decimals; from line 20 on
    // (the recording's robot fell from a beam, this one is built in place: their landings differ).
    for (int a = 0; a < 3 && k >= 20; ++a) {
      const char* axis[] = {"x", "y", "z"};
      worst_gyr = std::max(worst_gyr, std::abs(s.gyro[a] * kDeg - rec[k].at(std::string("gyr_") + axis[a])));
      worst_acc = std::max(worst_acc, std::abs(s.accel[a] - rec[k].at(std::string("acc_") + axis[a])));
      max_gyr = std::max(max_gyr, std::abs(rec[k].at(std::string("gyr_") + axis[a])));
    }
    if (rec[k].has("torso_z")) {
      rec_last_z = rec[k].at("torso_z");
      rec_zmin = std::min(rec_zmin, rec[k].at("torso_z"));
      worst_z = std::max(worst_z, std::abs(run.torso_z() - rec[k].at("torso_z")));
    }
    sim_zmin = std::min(sim_zmin, run.torso_z());
    rec_hj2_max = std::max(rec_hj2_max, rec[k].at("hj2"));
    sim_hj2_max = std::max(sim_hj2_max, s.joint_angles[hj2] * kDeg);
  }
  const double rec_hj2_end = rec.back().at("hj2");
  const double sim_hj2_end = run.world.sensors(run.id).joint_angles[hj2] * kDeg;
  std::printf("worst joint angle difference %.3f deg (%s)\n", worst, worst_at.c_str());
  std::printf(
      "torso z: worst difference %.5f m; min rcssserver3d %.5f kicklab %.5f; final %.6f, tilt %.3f deg\n",
      worst_z, rec_zmin, sim_zmin, run.torso_z(), run.tilt_deg());
  std::printf("hj2: max rcssserver3d %.2f kicklab %.2f; final %.2f / %.2f deg\n", rec_hj2_max, sim_hj2_max,
              rec_hj2_end, sim_hj2_end);
  std::printf("GYR worst difference %.3f deg/s (largest recorded %.2f), ACC worst difference %.3f m/s^2\n",
              worst_gyr, max_gyr, worst_acc);
  // Fast mode's merged shoulder misses a 0.11 deg transient that the hinge chain's mass-only shoulder sphere
  // shows when rae2 stops (joints.txt line 228); everything else stays within 0.03 deg.
  EXPECT_LT(worst, GetParam() == PhysicsMode::Exact ? 0.05 : 0.15);
  EXPECT_LT(worst_gyr, 0.1);
  EXPECT_LT(worst_acc, 0.1);
  EXPECT_LT(worst_z, 2e-4);
  EXPECT_NEAR(sim_zmin, rec_zmin, 2e-4);
  EXPECT_NEAR(run.torso_z(), rec_last_z, 1e-4);
  EXPECT_LT(run.tilt_deg(), 0.5);
  EXPECT_NEAR(sim_hj2_max, rec_hj2_max, 0.1);
  EXPECT_NEAR(sim_hj2_end, rec_hj2_end, 0.1);
}

TEST_P(Joints, VelocityCommandMovesAtThatRateAndIsIgnoredOutsideTheStops) {
  NaoRun run(GetParam());
  const std::size_t he1 = run.model.joint_by_effector("he1");
  const std::size_t he2 = run.model.joint_by_effector("he2");
  for (int k = 0; k < 20; ++k) run.step_zero();
  // 0.5 rad/s for 10 cycles: 0.573 deg per cycle.
  const double a0 = run.world.sensors(run.id).joint_angles[he1];
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(run.world.set_joint_velocity(run.id, he1, 0.5));
    run.world.step();
  }
  const double per_cycle = (run.world.sensors(run.id).joint_angles[he1] - a0) * kDeg / 10;
  std::printf("he1 at 0.5 rad/s: %.4f deg/cycle\n", per_cycle);
  EXPECT_NEAR(per_cycle, 0.5 * 0.02 * kDeg, 0.005);
  // Clamped to max_speed.
  const double b0 = run.world.sensors(run.id).joint_angles[he1];
  ASSERT_TRUE(run.world.set_joint_velocity(run.id, he1, 100.0));
  run.world.step();
  const double clamped = (run.world.sensors(run.id).joint_angles[he1] - b0) * kDeg;
  std::printf("he1 at 100 rad/s: %.3f deg/cycle (max_speed %.4f rad/s)\n", clamped,
              run.model.joints[he1].max_speed);
  EXPECT_NEAR(clamped, run.model.joints[he1].max_speed * 0.02 * kDeg, 0.05);
  run.world.set_joint_velocity(run.id, he1, 0.0);
  // Head pitch driven into its +45 deg stop: bounces past it; a 0 sent while beyond it is dropped.
  for (int k = 0; k < 40; ++k) {
    run.world.set_joint_velocity(run.id, he2, 2.0);
    run.world.step();
  }
  bool rejected = false;
  for (int k = 0; k < 20 && !rejected; ++k) {
    if (run.world.joint_angle(run.id, he2) >= run.model.joints[he2].max_angle) {
      EXPECT_FALSE(run.world.set_joint_velocity(run.id, he2, 0.0));
      rejected = true;
    }
    run.world.step();
  }
  EXPECT_TRUE(rejected) << "head pitch never went beyond its stop";
}

// Fast mode against Exact on the whole joints.txt programme, cycle by cycle: every joint angle, the torso
// position and its tilt.
TEST(JointsFastVsExact, JointsProgrammeStaysCloseToExact) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d-physics/joints.txt");
  const auto rec = testing::read_robot_recording(file);
  NaoRun exact(PhysicsMode::Exact), fast(PhysicsMode::Fast);
  const robot::RobotModel& m = exact.model;
  double worst = 0, worst_pos = 0, worst_tilt = 0, worst_body = 0, worst_body_rot = 0;
  std::string worst_at;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    std::map<std::string, double> cmd;
    if (k >= 2) cmd = testing::parse_cmd(rec[k - 2].cmd);
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      auto it = cmd.find(m.joints[j].effector);
      const double v = it == cmd.end() ? 0.0 : it->second;
      EXPECT_EQ(exact.world.set_joint_velocity(exact.id, j, v), fast.world.set_joint_velocity(fast.id, j, v))
          << m.joints[j].effector << " line " << k;
    }
    exact.world.step();
    fast.world.step();
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      const double d = std::abs(exact.world.sensors(exact.id).joint_angles[j] -
                                fast.world.sensors(fast.id).joint_angles[j]);
      if (d * kDeg > worst) {
        worst = d * kDeg;
        worst_at = m.joints[j].perceptor + " line " + std::to_string(k);
      }
    }
    worst_pos = std::max(worst_pos, (exact.world.torso_pose(exact.id).translation() -
                                     fast.world.torso_pose(fast.id).translation())
                                        .norm());
    worst_tilt = std::max(worst_tilt, std::abs(exact.tilt_deg() - fast.tilt_deg()));
    for (std::size_t b = 0; b < m.bodies.size(); ++b) {  // lumped and offset bodies keep their model frames
      const Eigen::Isometry3d e = exact.world.body_pose(exact.id, b), f = fast.world.body_pose(fast.id, b);
      worst_body = std::max(worst_body, (e.translation() - f.translation()).norm());
      worst_body_rot = std::max(worst_body_rot, (e.linear() - f.linear()).norm());
    }
  }
  std::printf(
      "fast vs exact: worst joint angle difference %.4f deg (%s), torso position %.6f m, tilt %.4f deg\n",
      worst, worst_at.c_str(), worst_pos, worst_tilt);
  std::printf("fast vs exact: worst body position difference %.6f m, rotation (Frobenius) %.5f\n", worst_body,
              worst_body_rot);
  EXPECT_LT(worst, 0.15);
  EXPECT_LT(worst_body, 0.003);
  EXPECT_LT(worst_body_rot, 0.01);
  EXPECT_LT(worst_pos, 0.002);
  EXPECT_LT(worst_tilt, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Modes, Joints, ::testing::Values(PhysicsMode::Exact, PhysicsMode::Fast),
                         [](const auto& info) {
                           return info.param == PhysicsMode::Exact ? "Exact" : "Fast";
                         });

}  // namespace
}  // namespace kicklab::sim
