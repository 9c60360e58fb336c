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
// are met, its yaw is what the fixed joint gives.
LegIkResult solve_leg_ik_with_yaw_pitch(const RobotModel& model, LegSide side, const Eigen::Isometry3d& foot,
                                        double yaw_pitch);

}  // namespace kicklab::robot
