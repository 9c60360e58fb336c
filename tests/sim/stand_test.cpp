// A Nao standing with zero joint velocities for 10 s, against rcssserver3d's stand.txt and types.txt:
// torso height, uprightness, foot forces, accelerometer.
#include <gtest/gtest.h>

#include <cstdio>

#include "nao_run.hpp"
#include "physics_fixture.hpp"
#include "shared_dir.hpp"

namespace kicklab::sim {
namespace {

using testing::NaoRun;

class Stand : public ::testing::TestWithParam<PhysicsMode> {};

TEST_P(Stand, Type0StandsTenSecondsAtRecordedHeight) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d-physics/stand.txt");
  const auto rec = testing::read_robot_recording(file);
  double rec_z = 0;
  for (const auto& l : rec)
    if (l.has("torso_z")) rec_z = l.at("torso_z");
  const auto& last = rec.back();

  NaoRun run(GetParam());
  double zmin = 1, zmax = 0, tilt_max = 0;
  for (int k = 0; k < 550; ++k) {
    run.step_zero();
    if (k >= 50) {
      zmin = std::min(zmin, run.torso_z());
      zmax = std::max(zmax, run.torso_z());
      tilt_max = std::max(tilt_max, run.tilt_deg());
    }
  }
  const RobotSensors& s = run.world.sensors(run.id);
  std::printf("torso z: rcssserver3d %.6f, kicklab %.6f (range after 1 s %.6f .. %.6f), tilt max %.4f deg\n",
              rec_z, run.torso_z(), zmin, zmax, tilt_max);
  std::printf("ACC z rcssserver3d %.2f kicklab %.4f; FRP rf f_z %.2f / %.4f, lf f_z %.2f / %.4f\n",
              last.at("acc_z"), s.accel.z(), last.at("rf_fz"), s.forces[0].force.z(), last.at("lf_fz"),
              s.forces[1].force.z());
  std::printf("FRP rf c = (%.4f %.4f %.4f), recorded (%.2f %.2f %.2f)\n", s.forces[0].center.x(),
              s.forces[0].center.y(), s.forces[0].center.z(), last.at("rf_cx"), last.at("rf_cy"),
              last.at("rf_cz"));
  EXPECT_NEAR(run.torso_z(), rec_z, 1e-4);
  EXPECT_NEAR(zmin, rec_z, 2e-4);
  EXPECT_NEAR(zmax, rec_z, 2e-4);
  EXPECT_LT(tilt_max, 0.5);
  EXPECT_NEAR(s.accel.z(), last.at("acc_z"), 0.05);
  EXPECT_NEAR(s.accel.head<2>().norm(), 0.0, 0.05);
  ASSERT_TRUE(s.forces[0].touching);
  ASSERT_TRUE(s.forces[1].touching);
  EXPECT_NEAR(s.forces[0].force.z(), last.at("rf_fz"), 0.05);
  EXPECT_NEAR(s.forces[1].force.z(), last.at("lf_fz"), 0.05);
  EXPECT_NEAR(s.forces[0].center.z(), last.at("rf_cz"), 0.006);
  EXPECT_NEAR(s.forces[0].center.y(), last.at("rf_cy"), 0.006);
  const Eigen::Vector3d p = run.world.torso_pose(run.id).translation();
  EXPECT_NEAR(p.x(), last.has("torso_x") ? last.at("torso_x") : -5.0, 0.002);
}

INSTANTIATE_TEST_SUITE_P(Modes, Stand, ::testing::Values(PhysicsMode::Exact, PhysicsMode::Fast),
                         [](const auto& info) {
                           return info.param == PhysicsMode::Exact ? "Exact" : "Fast";
                         });

}  // namespace
}  // namespace kicklab::sim
