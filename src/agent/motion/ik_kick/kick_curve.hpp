#pragma once
// The kicking foot's trajectory of an IK kick (paper 001 sections 5.1.2-5.1.3): waypoints relative to the
// ball, a Hermite spline through the positions and the Euler angles linear, placed in the torso frame from
// where the ball is.
//
// Frames. The ground frame is the robot frame levelled: origin at the torso centre projected onto the
// ground, z up, y the torso's forward axis projected onto the ground, x = y cross z (right). The ball is
// given in it (MotionRequest::ball, its centre's ground point). Waypoints are foot body poses (the foot
// box's centre, robot/leg_ik.hpp) relative to the ball's ground point with the ground frame's axes: a foot
// flat on the ground beside the ball has z = half the foot's height. As in the release, waypoint 0 is
// relative to the ball and waypoints 1.. are relative to waypoint 0 (so moving waypoint 0 moves the whole
// curve); the angles are absolute (relative to the ground frame's axes), in rad: roll about the forward
// axis y, pitch about the right axis x, yaw about z, R = Rz(yaw) Ry(roll) Rx(pitch) (the setfoot macro's
// convention, skill.hpp).
//
// The ground frame as the torso sees it comes from the support leg's joint angles (ground_in_torso): its
// sole is taken flat on the ground, so the torso's height and lean are the leg's forward kinematics. The
// skill player uses the support leg's commanded angles (the weight-shift posture the skill asked for), which
// the joint controllers reach by the time the curve keyframe starts.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "agent/motion/ik_kick/hermite_spline.hpp"
#include "robot/leg_ik.hpp"
#include "robot/model.hpp"

namespace kicklab::agent::ik_kick {

struct FootWaypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       // rad: roll, pitch, yaw
};

// R = Rz(yaw) Ry(roll) Rx(pitch) for rpy = (roll, pitch, yaw).
Eigen::Matrix3d foot_rotation(const Eigen::Vector3d& rpy);

class KickCurve {
 public:
  // 2 or more waypoints (std::invalid_argument otherwise), in the release's convention (see above).
  explicit KickCurve(std::vector<FootWaypoint> waypoints);

  // The foot's pose at normalized time t (clamped to [0, 1]) relative to the ball's ground point, ground
  // frame axes.
  Eigen::Isometry3d relative_to_ball(double t) const;
  // The same in the torso frame, for the ball's ground point `ball` (ground frame, m).
  Eigen::Isometry3d in_torso(double t, const Eigen::Isometry3d& ground_in_torso,
                             const Eigen::Vector2d& ball) const;
  // The normalized times of the waypoints (uniform).
  double knot(std::size_t i) const { return spline_.knot(i); }
  const HermiteSpline3& spline() const { return spline_; }

 private:
  static std::vector<Eigen::Vector3d> positions(const std::vector<FootWaypoint>& w);
  std::vector<FootWaypoint> waypoints_;
  HermiteSpline3 spline_;  // of the positions relative to the ball
  std::vector<Eigen::Vector3d> angles_;
};

// The ground frame's pose in the torso frame, the support leg at `support_angles` (le1..le6, rad) with its
// sole flat on the ground.
Eigen::Isometry3d ground_in_torso(const robot::RobotModel& model, robot::LegSide support,
                                  const std::array<double, 6>& support_angles);

}  // namespace kicklab::agent::ik_kick
