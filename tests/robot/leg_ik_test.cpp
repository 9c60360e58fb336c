// Analytic leg IK against the model's forward kinematics: FK(IK(p)) = p over grids of reachable foot poses
// for every robot type and both legs, unreachable targets reported with their cause, the fixed-yaw-pitch
// variant, and left/right symmetry.
#include "robot/leg_ik.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "robot/kinematics.hpp"
#include "robot/model.hpp"

namespace kicklab::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Acceptance (issue 5): FK of the solution within 1 mm and 0.5 degrees of the target.
constexpr double kPositionTolerance = 1e-3;
constexpr double kOrientationTolerance = 0.5 * kDeg;

using Angles = std::array<double, 6>;
constexpr std::array<LegSide, 2> kSides = {LegSide::Right, LegSide::Left};

const char* side_name(LegSide side) { return side == LegSide::Left ? "left" : "right"; }

// The foot body of a leg: the child of its last joint.
std::size_t foot_body(const RobotModel& m, LegSide side) { return m.joints[leg_joints(m, side)[5]].child; }

// The foot's pose by the model's full forward kinematics (every other joint at 0).
Eigen::Isometry3d fk_foot(const RobotModel& m, LegSide side, const Angles& q) {
  std::vector<double> all(m.joints.size(), 0.0);
  const auto joints = leg_joints(m, side);
  for (std::size_t i = 0; i < 6; ++i) all[joints[i]] = q[i];
  return forward_kinematics(m, all)[foot_body(m, side)];
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// Largest errors over a set of solves: printed so the margin to the acceptance bounds is visible.
struct Worst {
  double position = 0.0;
  double orientation = 0.0;
  void add(const Eigen::Isometry3d& target, const Eigen::Isometry3d& reached) {
    position = std::max(position, (target.translation() - reached.translation()).norm());
    orientation = std::max(orientation, angle_between(target.linear(), reached.linear()));
  }
};

// Solves `target`, expects a reachable answer within the limits whose full FK meets the target.
void expect_round_trip(const RobotModel& m, LegSide side, const Eigen::Isometry3d& target, Worst& worst,
                       const std::string& what) {
  const LegIkResult r = solve_leg_ik(m, side, target);
  ASSERT_TRUE(r.reachable) << what << ": " << r.why;
  const auto joints = leg_joints(m, side);
  for (std::size_t i = 0; i < 6; ++i) {
    const JointSpec& j = m.joints[joints[i]];
    EXPECT_GE(r.angles[i], j.min_angle - 1e-9) << what << " " << j.effector;
    EXPECT_LE(r.angles[i], j.max_angle + 1e-9) << what << " " << j.effector;
  }
  const Eigen::Isometry3d reached = fk_foot(m, side, r.angles);
  EXPECT_LT((reached.translation() - target.translation()).norm(), kPositionTolerance) << what;
  EXPECT_LT(angle_between(reached.linear(), target.linear()), kOrientationTolerance) << what;
  EXPECT_NEAR(r.position_error, (reached.translation() - target.translation()).norm(), 1e-9) << what;
  worst.add(target, reached);
}

// Foot rotation from roll (about the forward axis y), pitch (about the right axis x) and yaw (about z).
Eigen::Matrix3d foot_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// The foot pose with the foot `lift` m above its zero-posture place, moved `outward` m away from the
// body's centre line and `forward` m, rolled outward, pitched (toes up > 0) and yawed toe-out by the given
// angles: the poses a walk and a kick ask for.
Eigen::Isometry3d foot_target(const RobotModel& m, LegSide side, double outward, double forward, double lift,
                              double roll_out, double pitch, double toe_out) {
  const double s = side == LegSide::Right ? 1.0 : -1.0;  // +x is the right leg's outward
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = foot_rotation(s * roll_out, pitch, -s * toe_out);
  t.translation() = m.bodies[foot_body(m, side)].position + Eigen::Vector3d(s * outward, forward, lift);
  return t;
}

class LegIkType : public ::testing::TestWithParam<int> {};

TEST_P(LegIkType, LegJointsAreTheSixLegHingesInChainOrder) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    const auto joints = leg_joints(m, side);
    const std::string prefix = side == LegSide::Left ? "lle" : "rle";
    for (std::size_t i = 0; i < 6; ++i)
      EXPECT_EQ(m.joints[joints[i]].effector, prefix + std::to_string(i + 1));
    EXPECT_EQ(m.bodies[foot_body(m, side)].name, side == LegSide::Left ? "lfoot" : "rfoot");
  }
}

TEST_P(LegIkType, LegFootPoseEqualsFullForwardKinematics) {
  const RobotModel m = load_nao(GetParam());
  std::mt19937_64 rng(5);
  for (const LegSide side : kSides) {
    const auto joints = leg_joints(m, side);
    for (int trial = 0; trial < 50; ++trial) {
      Angles q{};
      for (std::size_t i = 0; i < 6; ++i) {
        const JointSpec& j = m.joints[joints[i]];
        q[i] = std::uniform_real_distribution<double>(j.min_angle, j.max_angle)(rng);
      }
      const Eigen::Isometry3d a = leg_foot_pose(m, side, q);
      const Eigen::Isometry3d b = fk_foot(m, side, q);
      EXPECT_LT((a.matrix() - b.matrix()).norm(), 1e-12);
    }
  }
}

// Poses made by FK from a grid of joint angles inside the limits (3 values per joint: 729 postures per
// leg) are solved back.
TEST_P(LegIkType, RoundTripOverAGridOfJointAngles) {
  const RobotModel m = load_nao(GetParam());
  constexpr std::array<double, 3> kFractions = {0.1, 0.5, 0.9};
  for (const LegSide side : kSides) {
    const auto joints = leg_joints(m, side);
    Worst worst;
    int count = 0;
    for (int code = 0; code < 729; ++code) {
      Angles q{};
      int rest = code;
      for (std::size_t i = 0; i < 6; ++i, rest /= 3) {
        const JointSpec& j = m.joints[joints[i]];
        q[i] = j.min_angle + kFractions[static_cast<std::size_t>(rest % 3)] * (j.max_angle - j.min_angle);
      }
      expect_round_trip(m, side, fk_foot(m, side, q), worst,
                        std::string(side_name(side)) + " posture " + std::to_string(code));
      ++count;
    }
    std::cout << "type " << m.type << " " << side_name(side) << ": " << count << " postures, worst "
              << worst.position * 1e3 << " mm, " << worst.orientation / kDeg << " deg\n";
  }
}

// A grid of foot positions under the hip (lifted 2-5 cm, 1.5 cm inward and outward, 2 cm forward and
// back) with roll up to 10 degrees inward and 20 outward, pitch +-20 degrees and toe-out yaw 5-20 degrees:
// 729 poses per leg. rcssserver3d's ranges shape the grid: the hip yaw-pitch's [-90, 1] degrees only turn
// the toes outward (toe-in is tested as unreachable below), and it also takes part in tilting the foot, so a
// yawless foot that is both rolled and pitched would need a little toe-in; the ankle roll's 25 degrees
// inward bound the inward roll. Level yaw is covered by the single-axis tilts of the next test.
TEST_P(LegIkType, RoundTripOverAGridOfFootPoses) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    Worst worst;
    int count = 0;
    for (const double lift : {0.02, 0.035, 0.05}) {
      for (const double outward : {-0.015, 0.0, 0.015}) {
        for (const double forward : {-0.02, 0.0, 0.02}) {
          for (const double roll : {-10.0, 0.0, 20.0}) {
            for (const double pitch : {-20.0, 0.0, 20.0}) {
              for (const double yaw : {5.0, 12.5, 20.0}) {
                const Eigen::Isometry3d t =
                    foot_target(m, side, outward, forward, lift, roll * kDeg, pitch * kDeg, yaw * kDeg);
                expect_round_trip(m, side, t, worst,
                                  std::string(side_name(side)) + " lift " + std::to_string(lift) + " out " +
                                      std::to_string(outward) + " fwd " + std::to_string(forward) + " roll " +
                                      std::to_string(roll) + " pitch " + std::to_string(pitch) + " yaw " +
                                      std::to_string(yaw));
                ++count;
              }
            }
          }
        }
      }
    }
    EXPECT_EQ(count, 729);
    std::cout << "type " << m.type << " " << side_name(side) << ": " << count << " foot poses, worst "
              << worst.position * 1e3 << " mm, " << worst.orientation / kDeg << " deg\n";
  }
}

// Level yaw: the foot straight under its hip socket, rolled or pitched (one axis at a time, +-20 degrees).
// (Moved sideways, a pitched foot needs hip roll, and pitching about the rolled hip axis yaws the foot
// inward: level yaw then needs the hip yaw-pitch slightly positive, outside [-90, 1].)
TEST_P(LegIkType, RoundTripOfSingleAxisTiltsWithoutYaw) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    Worst worst;
    for (const double lift : {0.02, 0.035, 0.05}) {
      for (const double outward : {0.0}) {
        for (const double forward : {-0.02, 0.0, 0.02}) {
          for (const double tilt : {-20.0, -10.0, 10.0, 20.0}) {
            for (const bool is_roll : {true, false}) {
              const double roll = is_roll ? tilt : 0.0;
              const double pitch = is_roll ? 0.0 : tilt;
              const Eigen::Isometry3d t =
                  foot_target(m, side, outward, forward, lift, roll * kDeg, pitch * kDeg, 0.0);
              expect_round_trip(m, side, t, worst,
                                std::string(side_name(side)) + " lift " + std::to_string(lift) + " out " +
                                    std::to_string(outward) + " fwd " + std::to_string(forward) + " roll " +
                                    std::to_string(roll) + " pitch " + std::to_string(pitch));
            }
          }
        }
      }
    }
    std::cout << "type " << m.type << " " << side_name(side) << ": single-axis tilts, worst "
              << worst.position * 1e3 << " mm, " << worst.orientation / kDeg << " deg\n";
  }
}

// The result of an unreachable target: reachable = false, a cause, and angles inside the limits whose
// reported errors are those of their FK (never garbage).
void expect_unreachable(const RobotModel& m, LegSide side, const Eigen::Isometry3d& target,
                        const std::vector<std::string>& why_contains) {
  const LegIkResult r = solve_leg_ik(m, side, target);
  EXPECT_FALSE(r.reachable);
  for (const std::string& part : why_contains) {
    EXPECT_NE(r.why.find(part), std::string::npos) << "why = \"" << r.why << "\" lacks \"" << part << "\"";
  }
  const auto joints = leg_joints(m, side);
  for (std::size_t i = 0; i < 6; ++i) {
    const JointSpec& j = m.joints[joints[i]];
    EXPECT_TRUE(std::isfinite(r.angles[i]));
    EXPECT_GE(r.angles[i], j.min_angle) << j.effector;
    EXPECT_LE(r.angles[i], j.max_angle) << j.effector;
  }
  const Eigen::Isometry3d reached = fk_foot(m, side, r.angles);
  EXPECT_NEAR(r.position_error, (reached.translation() - target.translation()).norm(), 1e-9);
  EXPECT_NEAR(r.orientation_error, angle_between(reached.linear(), target.linear()), 1e-9);
  std::cout << "type " << m.type << " " << side_name(side) << ": " << r.why << "\n";
}

TEST_P(LegIkType, ATargetOneMetreAwayIsTooFar) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = m.joints[leg_joints(m, side)[0]].anchor - Eigen::Vector3d(0, 0, 1.0);
    expect_unreachable(m, side, t, {"too far"});
    const LegIkResult r = solve_leg_ik(m, side, t);
    // The nearest answer is the stretched leg pointing at the target: about 1 m minus the leg's length.
    EXPECT_GT(r.position_error, 0.5);
    EXPECT_LT(r.position_error, 0.9);
  }
}

// The knee hyperextended by 40 degrees with the hip pitched fully forward: the other knee bend would need
// the hip pitched beyond its 100 degrees, so the target is unreachable and both knee limits are named.
TEST_P(LegIkType, ATargetNeedingTheKneeBentBackwardsIsReported) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    const auto joints = leg_joints(m, side);
    const Angles q = {0.0, 0.0, m.joints[joints[2]].max_angle, 40 * kDeg, -30 * kDeg, 0.0};
    const std::string prefix = side == LegSide::Left ? "lle" : "rle";
    expect_unreachable(m, side, fk_foot(m, side, q),
                       {prefix + "4 40.0 deg outside [-130, 1]", prefix + "3 "});
  }
}

TEST_P(LegIkType, ATargetBeyondTheHipRollLimitIsReported) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    const auto joints = leg_joints(m, side);
    const JointSpec& roll = m.joints[joints[1]];
    // 15 degrees past the outward limit (the right leg rolls outward with negative angles).
    Angles q{};
    q[1] = side == LegSide::Right ? roll.min_angle - 15 * kDeg : roll.max_angle + 15 * kDeg;
    q[3] = -30 * kDeg;
    const std::string prefix = side == LegSide::Left ? "lle" : "rle";
    const std::string limits = side == LegSide::Right ? "[-45, 25]" : "[-25, 45]";
    expect_unreachable(m, side, fk_foot(m, side, q), {prefix + "2 ", "outside " + limits});
  }
}

TEST_P(LegIkType, ToeInNeedsTheHipYawPitchOutsideItsRange) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    const std::string prefix = side == LegSide::Left ? "lle" : "rle";
    expect_unreachable(m, side, foot_target(m, side, 0, 0, 0.04, 0, 0, -20 * kDeg),
                       {prefix + "1 ", "outside [-90, 1]"});
  }
}

// With the hip yaw-pitch fixed off the full solution's, the foot's position and sole normal are still met,
// and the reported orientation error is the yaw that is left.
TEST_P(LegIkType, FixedYawPitchMeetsPositionAndSoleTilt) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    int count = 0;
    double worst_position = 0.0;
    double worst_normal = 0.0;
    for (const double roll : {-10.0, 0.0, 10.0}) {
      for (const double pitch : {-10.0, 0.0, 10.0}) {
        for (const double forward : {-0.03, 0.0, 0.03}) {
          for (const double offset : {-8.0, 8.0}) {
            const Eigen::Isometry3d t =
                foot_target(m, side, 0.01, forward, 0.04, roll * kDeg, pitch * kDeg, 10 * kDeg);
            const LegIkResult full = solve_leg_ik(m, side, t);
            ASSERT_TRUE(full.reachable) << full.why;
            const double yaw_pitch = full.angles[0] + offset * kDeg;
            const LegIkResult r = solve_leg_ik_with_yaw_pitch(m, side, t, yaw_pitch);
            ASSERT_TRUE(r.reachable) << r.why;
            EXPECT_EQ(r.angles[0], yaw_pitch);
            const Eigen::Isometry3d reached = fk_foot(m, side, r.angles);
            const double position = (reached.translation() - t.translation()).norm();
            const Eigen::Vector3d want = t.linear().col(2);
            const Eigen::Vector3d got = reached.linear().col(2);
            const double normal = std::atan2(want.cross(got).norm(), want.dot(got));
            EXPECT_LT(position, kPositionTolerance);
            EXPECT_LT(normal, kOrientationTolerance);
            worst_position = std::max(worst_position, position);
            worst_normal = std::max(worst_normal, normal);
            // The foot is turned about its normal: by about offset / sqrt(2) (the yaw-pitch axis is
            // inclined 45 degrees), and that is what orientation_error says.
            EXPECT_NEAR(r.orientation_error, angle_between(reached.linear(), t.linear()), 1e-9);
            EXPECT_GT(r.orientation_error, 0.5 * std::abs(offset) * kDeg / std::sqrt(2.0));
            EXPECT_LT(r.orientation_error, 1.5 * std::abs(offset) * kDeg / std::sqrt(2.0));
            ++count;
          }
        }
      }
    }
    std::cout << "type " << m.type << " " << side_name(side) << ": " << count
              << " fixed yaw-pitch solves, worst " << worst_position * 1e3 << " mm, sole normal "
              << worst_normal / kDeg << " deg\n";
  }
}

TEST_P(LegIkType, FixedYawPitchOfTheFullSolutionGivesTheFullSolution) {
  const RobotModel m = load_nao(GetParam());
  for (const LegSide side : kSides) {
    const Eigen::Isometry3d t = foot_target(m, side, 0.02, 0.03, 0.05, 5 * kDeg, -10 * kDeg, 15 * kDeg);
    const LegIkResult full = solve_leg_ik(m, side, t);
    ASSERT_TRUE(full.reachable) << full.why;
    const LegIkResult r = solve_leg_ik_with_yaw_pitch(m, side, t, full.angles[0]);
    ASSERT_TRUE(r.reachable) << r.why;
    for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(r.angles[i], full.angles[i], 1e-9) << i;
    EXPECT_LT(r.orientation_error, 1e-9);
  }
}

// Both legs sharing one yaw-pitch, as the real Nao's single motor and the walk engines demand: the mean of
// the two legs' own yaw-pitches.
TEST_P(LegIkType, BothLegsWithTheMeanYawPitch) {
  const RobotModel m = load_nao(GetParam());
  const Eigen::Isometry3d right = foot_target(m, LegSide::Right, 0.0, 0.03, 0.02, 0, 0, 15 * kDeg);
  const Eigen::Isometry3d left = foot_target(m, LegSide::Left, 0.0, -0.03, 0.05, 0, 5 * kDeg, 5 * kDeg);
  const LegIkResult r0 = solve_leg_ik(m, LegSide::Right, right);
  const LegIkResult l0 = solve_leg_ik(m, LegSide::Left, left);
  ASSERT_TRUE(r0.reachable && l0.reachable) << r0.why << l0.why;
  const double shared = (r0.angles[0] + l0.angles[0]) / 2;
  const LegIkResult r = solve_leg_ik_with_yaw_pitch(m, LegSide::Right, right, shared);
  const LegIkResult l = solve_leg_ik_with_yaw_pitch(m, LegSide::Left, left, shared);
  ASSERT_TRUE(r.reachable && l.reachable) << r.why << l.why;
  EXPECT_EQ(r.angles[0], l.angles[0]);
  EXPECT_LT(r.position_error, kPositionTolerance);
  EXPECT_LT(l.position_error, kPositionTolerance);
  // Each foot's yaw misses by about half the difference turned about the inclined axis.
  EXPECT_GT(r.orientation_error, 1 * kDeg);
  EXPECT_GT(l.orientation_error, 1 * kDeg);
}

TEST_P(LegIkType, AnUnreachableFixedYawPitchIsReported) {
  const RobotModel m = load_nao(GetParam());
  const Eigen::Isometry3d t = foot_target(m, LegSide::Right, 0, 0, 0.04, 0, 0, 10 * kDeg);
  const LegIkResult r = solve_leg_ik_with_yaw_pitch(m, LegSide::Right, t, 20 * kDeg);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.why.find("rle1 20.0 deg outside [-90, 1]"), std::string::npos) << r.why;
}

// Mirroring a target through the body's sagittal plane (x -> -x) mirrors the solution: a joint whose left
// axis is the mirror image of the right one's as a rotation axis keeps its angle, the others flip sign.
TEST_P(LegIkType, MirroredTargetsGiveMirroredAngles) {
  const RobotModel m = load_nao(GetParam());
  const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  const auto right = leg_joints(m, LegSide::Right);
  const auto left = leg_joints(m, LegSide::Left);
  std::array<double, 6> sign{};
  for (std::size_t i = 0; i < 6; ++i) {
    // A rotation axis mirrors as -mirror * axis.
    const Eigen::Vector3d mirrored_axis = -mirror * m.joints[right[i]].axis;
    sign[i] = mirrored_axis.dot(m.joints[left[i]].axis) > 0 ? 1.0 : -1.0;
  }
  EXPECT_EQ(sign, (std::array<double, 6>{1, -1, 1, 1, 1, -1}));
  int count = 0;
  int reachable_fixed = 0;
  for (const double lift : {0.02, 0.05}) {
    for (const double outward : {-0.015, 0.015}) {
      for (const double roll : {-10.0, 20.0}) {
        for (const double pitch : {-20.0, 20.0}) {
          for (const double yaw : {5.0, 20.0}) {
            const Eigen::Isometry3d t =
                foot_target(m, LegSide::Right, outward, 0.02, lift, roll * kDeg, pitch * kDeg, yaw * kDeg);
            Eigen::Isometry3d mirrored = Eigen::Isometry3d::Identity();
            mirrored.linear() = mirror * t.linear() * mirror;
            mirrored.translation() = mirror * t.translation();
            const LegIkResult r = solve_leg_ik(m, LegSide::Right, t);
            const LegIkResult l = solve_leg_ik(m, LegSide::Left, mirrored);
            ASSERT_TRUE(r.reachable && l.reachable) << r.why << " / " << l.why;
            for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(l.angles[i], sign[i] * r.angles[i], 1e-9) << i;
            // The fixed-yaw-pitch variant too (reachable or not: the same answer on both sides).
            const LegIkResult rf = solve_leg_ik_with_yaw_pitch(m, LegSide::Right, t, r.angles[0] - 5 * kDeg);
            const LegIkResult lf =
                solve_leg_ik_with_yaw_pitch(m, LegSide::Left, mirrored, r.angles[0] - 5 * kDeg);
            EXPECT_EQ(rf.reachable, lf.reachable) << rf.why << " / " << lf.why;
            reachable_fixed += rf.reachable ? 1 : 0;
            for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(lf.angles[i], sign[i] * rf.angles[i], 1e-9) << i;
            ++count;
          }
        }
      }
    }
  }
  EXPECT_EQ(count, 32);
  EXPECT_GE(reachable_fixed, 16);  // the comparison is not only between clamped answers
}

INSTANTIATE_TEST_SUITE_P(AllTypes, LegIkType, ::testing::Values(0, 1, 2, 3, 4));

// A model whose hip anchors do not meet in one point (and whose ankle roll anchor is moved off the shank's
// line): the analytic seed is then approximate and the Gauss-Newton polish must make it exact.
TEST(LegIk, OffsetHipAnchorsAreSolvedExactlyByThePolish) {
  RobotModel m = load_nao(0);
  for (const LegSide side : kSides) {
    const auto joints = leg_joints(m, side);
    m.joints[joints[1]].anchor += Eigen::Vector3d(0.004, -0.003, -0.006);
    m.joints[joints[2]].anchor += Eigen::Vector3d(0.0, 0.005, -0.012);
    m.joints[joints[5]].anchor += Eigen::Vector3d(0.0, 0.004, 0.0);
  }
  constexpr std::array<double, 3> kFractions = {0.2, 0.5, 0.8};
  for (const LegSide side : kSides) {
    const auto joints = leg_joints(m, side);
    Worst worst;
    for (int code = 0; code < 729; ++code) {
      Angles q{};
      int rest = code;
      for (std::size_t i = 0; i < 6; ++i, rest /= 3) {
        const JointSpec& j = m.joints[joints[i]];
        q[i] = j.min_angle + kFractions[static_cast<std::size_t>(rest % 3)] * (j.max_angle - j.min_angle);
      }
      expect_round_trip(m, side, fk_foot(m, side, q), worst, "posture " + std::to_string(code));
    }
    std::cout << side_name(side) << " with offset anchors: worst " << worst.position * 1e3 << " mm, "
              << worst.orientation / kDeg << " deg\n";
  }
}

}  // namespace
}  // namespace kicklab::robot
