#include "agent/motion/ik_kick/kick_curve.hpp"

#include <stdexcept>
#include <string>

namespace kicklab::agent::ik_kick {

Eigen::Matrix3d foot_rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::vector<Eigen::Vector3d> KickCurve::positions(const std::vector<FootWaypoint>& w) {
  if (w.size() < 2) throw std::invalid_argument("a kick curve needs at least 2 waypoints");
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    out.push_back(i == 0 ? w[0].position : Eigen::Vector3d(w[0].position + w[i].position));
  }
  return out;
}

KickCurve::KickCurve(std::vector<FootWaypoint> waypoints)
    : waypoints_(std::move(waypoints)), spline_(positions(waypoints_)) {
  for (const auto& w : waypoints_) angles_.push_back(w.rpy);
}

Eigen::Isometry3d KickCurve::relative_to_ball(double t) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = spline_.position(t);
  pose.linear() = foot_rotation(linear_interpolation(angles_, t));
  return pose;
}

Eigen::Isometry3d KickCurve::in_torso(double t, const Eigen::Isometry3d& ground_in_torso,
                                      const Eigen::Vector2d& ball) const {
  Eigen::Isometry3d ball_point = Eigen::Isometry3d::Identity();
  ball_point.translation() = Eigen::Vector3d(ball.x(), ball.y(), 0.0);
  return ground_in_torso * ball_point * relative_to_ball(t);
}

Eigen::Isometry3d ground_in_torso(const robot::RobotModel& model, robot::LegSide support,
                                  const std::array<double, 6>& support_angles) {
  const std::string foot_name = support == robot::LegSide::Left ? "lfoot" : "rfoot";
  const std::size_t foot_body = model.body_by_name(foot_name);
  if (foot_body == robot::RobotModel::npos) {
    throw std::invalid_argument(model.name + ": no body '" + foot_name + "' for the kick's ground frame");
  }
  const double half_height = 0.5 * model.bodies[foot_body].shape.box_size.z();
  const Eigen::Isometry3d foot = robot::leg_foot_pose(model, support, support_angles);
  const Eigen::Vector3d up = foot.linear() * Eigen::Vector3d::UnitZ();  // the sole's normal
  const Eigen::Vector3d sole = foot.translation() - half_height * up;
  const double height = -up.dot(sole);  // of the torso centre above the ground plane
  const Eigen::Vector3d forward = (Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(up) * up).normalized();
  Eigen::Isometry3d ground = Eigen::Isometry3d::Identity();
  ground.linear().col(0) = forward.cross(up);
  ground.linear().col(1) = forward;
  ground.linear().col(2) = up;
  ground.translation() = -height * up;
  return ground;
}

}  // namespace kicklab::agent::ik_kick
