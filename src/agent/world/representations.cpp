#include "agent/world/representations.hpp"

#include <cmath>
#include <numbers>

namespace kicklab::agent {

std::string_view to_string(FallState f) {
  switch (f) {
    case FallState::Upright: return "upright";
    case FallState::Front: return "front";
    case FallState::Back: return "back";
    case FallState::Left: return "left";
    case FallState::Right: return "right";
  }
  return "?";
}

// The ground frame's y axis is the heading direction, its x axis points to the right of it, so the ground
// frame is the team frame turned by heading - 90 degrees.
Eigen::Vector2d SelfPose::to_team(const Eigen::Vector2d& ground) const {
  const double c = std::cos(heading), s = std::sin(heading);
  return position + Eigen::Vector2d(s * ground.x() + c * ground.y(), -c * ground.x() + s * ground.y());
}

Eigen::Vector2d SelfPose::to_ground(const Eigen::Vector2d& team) const {
  const Eigen::Vector2d d = team - position;
  const double c = std::cos(heading), s = std::sin(heading);
  return {s * d.x() - c * d.y(), c * d.x() + s * d.y()};
}

Eigen::Vector2d BallEstimate::predict(double dt) const {
  // Integral of v0 exp(-k t) over [0, dt]; dt itself when there is no friction.
  const double travel = decay_rate > 0.0 ? (1.0 - std::exp(-decay_rate * dt)) / decay_rate : dt;
  return position + velocity * travel;
}

}  // namespace kicklab::agent
