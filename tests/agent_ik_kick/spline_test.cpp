// The IK kick engine's curve (motion/ik_kick): the Hermite spline through the waypoints, its C1 continuity
// and zero end tangents (UT's HermiteSpline3D), the linear Euler angles, the ground frame of the torso.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "agent/core/parameters.hpp"
#include "agent/motion/ik_kick/hermite_spline.hpp"
#include "agent/motion/ik_kick/kick_curve.hpp"
#include "agent/motion/skill.hpp"
#include "robot/kinematics.hpp"
#include "robot/leg_ik.hpp"
#include "robot/model.hpp"

namespace kicklab::agent::ik_kick {
namespace {

std::vector<Eigen::Vector3d> waypoints() {
  return {{0.0, -0.2, 0.03}, {0.01, -0.3, 0.07}, {-0.02, -0.05, 0.04}, {0.0, 0.05, 0.02}, {0.03, 0.1, 0.01}};
}

TEST(HermiteSpline, PassesThroughEveryWaypointAtItsKnot) {
  const auto p = waypoints();
  const HermiteSpline3 s(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.knot(i), static_cast<double>(i) / 4.0);
    EXPECT_LT((s.position(s.knot(i)) - p[i]).norm(), 1e-12) << "waypoint " << i;
  }
  // Between knots it is not the straight line (a cubic with non-zero tangents).
  EXPECT_GT((s.position(0.375) - 0.5 * (p[1] + p[2])).norm(), 1e-3);
}

TEST(HermiteSpline, IsC1AtEveryKnotWithTheReleaseTangentsAndZeroEnds) {
  const auto p = waypoints();
  const HermiteSpline3 s(p);
  const double h = 1e-7;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const double t = s.knot(i);
    // Position continuous: both sides converge to the waypoint.
    EXPECT_LT((s.position(t - h) - s.position(t + h)).norm(), 1e-6);
    // First derivative continuous: finite differences from the left and from the right agree.
    const Eigen::Vector3d left = (s.position(t) - s.position(t - h)) / h;
    const Eigen::Vector3d right = (s.position(t + h) - s.position(t)) / h;
    EXPECT_LT((left - right).norm(), 1e-4 * std::max(1.0, left.norm())) << "knot " << i;
    // The release's tangent, per segment parameter: 0.8 (P_{i+1} - P_{i-1}); per unit of t, 4 segments.
    const Eigen::Vector3d expected = 0.8 * (p[i + 1] - p[i - 1]) * 4.0;
    EXPECT_LT((right - expected).norm(), 1e-4) << "knot " << i;
    EXPECT_LT((s.velocity(t) - expected).norm(), 1e-9);
  }
  // Zero tangents at both ends: the foot starts and stops at rest.
  EXPECT_LT(s.velocity(0.0).norm(), 1e-12);
  EXPECT_LT(s.velocity(1.0).norm(), 1e-12);
  EXPECT_LT(((s.position(h) - s.position(0.0)) / h).norm(), 1e-5);
  // Clamped outside [0, 1].
  EXPECT_LT((s.position(-1.0) - p.front()).norm(), 1e-12);
  EXPECT_LT((s.position(2.0) - p.back()).norm(), 1e-12);
}

TEST(HermiteSpline, NeedsTwoPoints) {
  EXPECT_THROW(HermiteSpline3({Eigen::Vector3d::Zero()}), std::invalid_argument);
}

TEST(KickCurve, EulerAnglesAreLinearAndPositionsRelativeToTheFirstPoint) {
  std::vector<FootWaypoint> w = {{{0.0, -0.2, 0.03}, {0.0, 0.0, 0.0}},
                                 {{0.0, 0.1, 0.02}, {0.2, -0.4, 0.6}},
                                 {{0.0, 0.2, 0.0}, {0.4, 0.4, 0.0}}};
  const KickCurve c(w);
  // Waypoint 1 is relative to waypoint 0.
  EXPECT_LT((c.relative_to_ball(0.5).translation() - Eigen::Vector3d(0.0, -0.1, 0.05)).norm(), 1e-12);
  // A quarter of the way: halfway between the angles of waypoints 0 and 1.
  const Eigen::Matrix3d expected = foot_rotation(Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_LT((c.relative_to_ball(0.25).linear() - expected).norm(), 1e-12);
  const Eigen::Matrix3d three_quarters = foot_rotation(Eigen::Vector3d(0.3, 0.0, 0.3));
  EXPECT_LT((c.relative_to_ball(0.75).linear() - three_quarters).norm(), 1e-12);
  // The convention of setfoot: R = Rz(yaw) Ry(roll) Rx(pitch).
  const Eigen::Matrix3d r = foot_rotation(Eigen::Vector3d(0.0, 0.0, std::numbers::pi / 2));
  EXPECT_LT((r * Eigen::Vector3d::UnitY() - Eigen::Vector3d(-1.0, 0.0, 0.0)).norm(), 1e-12);
}

TEST(GroundFrame, TheStandPutsTheTorsoAtItsHeightAboveTheSoles) {
  const robot::RobotModel model = robot::load_nao(0);
  const Parameters params = load_agent_parameters(0);
  SkillLibrary lib(model, params);
  lib.load_dir(skills_dir());
  std::vector<double> angles(model.joints.size(), 0.0);
  for (const auto& op : lib.get("stand").keyframes[0].ops) {
    if (op.kind == SkillOp::Kind::IncTarget) angles[op.joint] += op.value;
  }
  std::array<double, 6> left{}, right{};
  const auto lj = robot::leg_joints(model, robot::LegSide::Left);
  const auto rj = robot::leg_joints(model, robot::LegSide::Right);
  for (int i = 0; i < 6; ++i) {
    left[i] = angles[lj[i]];
    right[i] = angles[rj[i]];
  }
  const Eigen::Isometry3d gl = ground_in_torso(model, robot::LegSide::Left, left);
  const Eigen::Isometry3d gr = ground_in_torso(model, robot::LegSide::Right, right);
  // The symmetric stand: the same ground from either leg, below the torso, axes levelled with the torso's
  // 1 degree toe-down stand (19 - 40 + 20 deg) as the only tilt.
  EXPECT_LT((gl.matrix() - gr.matrix()).norm(), 1e-9);
  const double height = -gl.translation().z();
  EXPECT_GT(height, 0.30);
  EXPECT_LT(height, 0.385);  // shorter than the straight legs' torso-to-sole 0.385 m
  EXPECT_NEAR(std::acos(gl.linear()(2, 2)), std::numbers::pi / 180.0, 1e-6);
  // The foot's centre on the ground: half the 0.02 m foot box above it.
  const Eigen::Isometry3d foot = robot::leg_foot_pose(model, robot::LegSide::Right, right);
  const Eigen::Vector3d in_ground = gr.inverse() * foot.translation();
  EXPECT_NEAR(in_ground.z(), 0.01, 1e-9);
  std::printf("stand: torso %.4f m above the ground; right foot at (%.4f, %.4f) in the ground frame\n",
              height, in_ground.x(), in_ground.y());
}

}  // namespace
}  // namespace kicklab::agent::ik_kick
