#include "agent/behavior/kick_choice.hpp"

#include <cmath>
#include <numbers>

#include "agent/behavior/go_to_target.hpp"

namespace kicklab::agent {

KickPose kick_pose(const IkKickDefinition& kick, const Eigen::Vector2d& ball, const Eigen::Vector2d& target) {
  const Eigen::Vector2d to_target = target - ball;
  const double aim = to_target.isZero() ? 0.0 : std::atan2(to_target.y(), to_target.x());
  KickPose pose;
  pose.heading = wrap_angle(aim - kick.direction);
  // Ground frame -> team frame (SelfPose::to_team): x right, y forward.
  const Eigen::Vector2d forward(std::cos(pose.heading), std::sin(pose.heading));
  const Eigen::Vector2d right(forward.y(), -forward.x());
  pose.position = ball - kick.ball_offset.x() * right - kick.ball_offset.y() * forward;
  return pose;
}

bool ball_in_path(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Eigen::Vector2d& ball,
                  double path_radius) {
  const Eigen::Vector2d d = to - from;
  const double length2 = d.squaredNorm();
  if (length2 <= 0.0) return false;  // no walk, no path
  const double t = (ball - from).dot(d) / length2;
  if (t <= 0.0 || t >= 1.0) return false;  // beside an end: not in the corridor (see the header)
  return (from + t * d - ball).norm() < path_radius;
}

KickCost kick_cost(const Eigen::Vector2d& position, double heading, const KickPose& pose,
                   const Eigen::Vector2d& ball, const KickCostParams& p) {
  KickCost c;
  c.dist = (position - pose.position).norm();  // per metre
  c.turn = std::abs(wrap_angle(heading - pose.heading)) / (2.0 * std::numbers::pi);
  c.ball = ball_in_path(position, pose.position, ball, p.path_radius) ? p.ball_penalty : 0.0;
  return c;
}

std::optional<KickChoice> choose_kick(std::span<const IkKickDefinition> kicks, const Eigen::Vector2d& position,
                                      double heading, const Eigen::Vector2d& ball, const Eigen::Vector2d& target,
                                      const KickCostParams& p, std::optional<std::size_t> current,
                                      double switch_margin) {
  std::optional<KickChoice> best;
  std::optional<KickChoice> kept;
  for (std::size_t i = 0; i < kicks.size(); ++i) {
    KickChoice c;
    c.index = i;
    c.pose = kick_pose(kicks[i], ball, target);
    c.cost = kick_cost(position, heading, c.pose, ball, p);
    if (!best || c.cost.total() < best->cost.total()) best = c;
    if (current && *current == i) kept = c;
  }
  if (kept && best && best->cost.total() >= kept->cost.total() - switch_margin) return kept;
  return best;
}

}  // namespace kicklab::agent
