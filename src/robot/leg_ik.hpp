#pragma once
// Analytic inverse kinematics of a Nao leg (6 hinges: hip yaw-pitch on the 45-degree inclined axis, hip
// roll, hip pitch, knee, ankle pitch, ankle roll = [lr]le1..6) from the pose of the foot relative to the
// torso, for any robot type: the geometry (hip offsets, thigh and shank lengths, ankle-to-foot offset, joint
// axes) is read from the RobotModel, never hard-coded, so heterogeneous types get exact solutions.
//
// The target is the pose of the foot body (its centre, axes parallel to the robot frame when every joint is
// 0), in the robot (torso) frame of robot/kinematics.hpp, so forward_kinematics(model, angles)[foot] is
// exactly what solve_leg_ik inverts: FK(IK(p)) = p.
//
// The real Nao shares one motor between both hip yaw-pitch joints; rcssserver3d has two hinges, but walk
// and kick engines keep them equal. solve_leg_ik_with_yaw_pitch solves with the hip yaw-pitch fixed (e.g.
// to the other leg's), leaving the foot's yaw free (its orientation error is reported).
//
// Method: the three hip axes meet in one point (every Nao type), so the hip's position seen from the foot
// depends only on knee, ankle pitch and ankle roll: ankle roll turns that point into the pitch plane (which
// also absorbs the ankle roll anchor's offset below the ankle pitch anchor), the law of cosines gives the
// knee, the remaining angle the ankle pitch, and the residual rotation splits into the three hip angles
// about the model's own axes (the inclined yaw-pitch axis included). Each of ankle roll, knee and hip has
// two solutions; of the 8 the one within the joint limits is taken. Should a model's hip anchors not
// coincide, the hip pitch anchor's place is found by a fixed point (re-solving with where the yaw-pitch and
// roll angles put it), and damped Gauss-Newton steps on the leg's FK polish whatever error is left.
// Within the Nao's ranges the valid solution is unique in practice (the other branches bend the knee
// backwards or turn the hip roll by ~180 degrees); an unreachable target gets the branch that violates the
// limits least, and `why` also says what the other knee bend would need.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

#include "robot/model.hpp"

namespace kicklab::robot {

enum class LegSide { Left, Right };

// The 6 joints of a leg: indices into RobotModel::joints, in chain order (le1 .. le6).
std::array<std::size_t, 6> leg_joints(const RobotModel& model, LegSide side);

struct LegIkResult {
  bool reachable = false;
  std::array<double, 6> angles{};  // rad, le1..le6; when unreachable, the nearest solution found (clamped)
  // Why it is unreachable: "too far (0.263 m > 0.214 m)", "rle4 -135.2 deg outside [-130, 1]" ...
  std::string why;
  double position_error = 0.0;     // m, of the returned angles' FK from the target
  double orientation_error = 0.0;  // rad
};

// Solves for the foot body's pose `foot` (robot frame). Checks joint limits: a target that needs an angle
// outside its range, or beyond the leg's length, is reported unreachable (reachable = false, `why` says
// which), never silently returned.
LegIkResult solve_leg_ik(const RobotModel& model, LegSide side, const Eigen::Isometry3d& foot);

// The same with the hip yaw-pitch joint fixed at `yaw_pitch` rad: the foot's position and its roll/pitch
// are met, its yaw is what the fixed joint gives. "Roll/pitch met" = the sole's normal (the foot's z axis)
// points as the target's; the foot turns freely about that normal. angles[0] == yaw_pitch exactly (when
// reachable; else clamped like every angle); orientation_error is the yaw left over (the turn about the
// normal), and reachable does not depend on it.
LegIkResult solve_leg_ik_with_yaw_pitch(const RobotModel& model, LegSide side, const Eigen::Isometry3d& foot,
                                        double yaw_pitch);

// The foot body's pose (robot frame) for the leg's 6 angles, all other joints irrelevant: the same numbers
// as forward_kinematics(model, all_angles)[foot body], without computing the other bodies.
Eigen::Isometry3d leg_foot_pose(const RobotModel& model, LegSide side, const std::array<double, 6>& angles);

}  // namespace kicklab::robot
