#include "agent/behavior/dribble.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

namespace kicklab::agent {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

double heading_of(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

}  // namespace

DribbleParams DribbleParams::from(const Parameters& params) {
  const std::string s = "behavior.dribble.";
  DribbleParams p;
  p.behind_distance = params.get_positive(s + "behind_distance_m");
  p.detour_distance = params.get_positive(s + "detour_distance_m");
  p.behind_margin = params.get_positive(s + "behind_margin_m");
  p.start_distance = params.get_positive(s + "start_distance_m");
  p.start_heading = params.get_positive(s + "start_heading_deg") * kRadPerDeg;
  p.keep_lateral = params.get_positive(s + "keep_lateral_m");
  p.keep_heading = params.get_positive(s + "keep_heading_deg") * kRadPerDeg;
  p.lose_distance = params.get_positive(s + "lose_distance_m");
  p.push_through = params.get_positive(s + "push_through_m");
  p.push_speed = params.get_positive(s + "push_speed");
  p.retarget_distance = params.get_positive(s + "retarget_distance_m");
  p.done_distance = params.get_positive(s + "done_distance_m");
  p.head_pitch = params.get(s + "head_pitch_deg") * kRadPerDeg;
  // At the approach and detour points the robot must count as behind the ball, or it would detour forever.
  if (p.behind_margin >= p.behind_distance || p.behind_margin >= p.detour_distance) {
    throw ParameterError(s + "behind_margin_m must be less than behind_distance_m and detour_distance_m (" +
                         params.origin(s + "behind_margin_m") + ")");
  }
  if (p.push_speed > 1.0) {
    throw ParameterError(s + "push_speed is a fraction of full speed, at most 1 (" +
                         params.origin(s + "push_speed") + ")");
  }
  return p;
}

Eigen::Vector2d dribble_direction(const Eigen::Vector2d& ball, const Eigen::Vector2d& target) {
  const Eigen::Vector2d d = target - ball;
  const double n = d.norm();
  return n > 0.0 ? Eigen::Vector2d(d / n) : Eigen::Vector2d::UnitX();
}

Eigen::Vector2d approach_point(const Eigen::Vector2d& ball, const Eigen::Vector2d& target, double behind) {
  return ball - behind * dribble_direction(ball, target);
}

bool behind_ball(const Eigen::Vector2d& self, const Eigen::Vector2d& ball, const Eigen::Vector2d& target,
                 double margin) {
  return (self - ball).dot(dribble_direction(ball, target)) < -margin;
}

Eigen::Vector2d detour_point(const Eigen::Vector2d& self, const Eigen::Vector2d& ball,
                             const Eigen::Vector2d& target, double clearance) {
  const Eigen::Vector2d u = dribble_direction(ball, target);
  const Eigen::Vector2d left(-u.y(), u.x());
  const double side = (self - ball).dot(left) >= 0.0 ? 1.0 : -1.0;
  // From ahead of the ball (its target side), first level with it beside it: the straight line to the
  // point behind would pass the ball closer than the clearance and a fast walk would kick it back.
  if ((self - ball).dot(u) > 0.0) return ball + side * clearance * left;
  // Beside the ball and level with the approach point's line, so from there the approach is a side step
  // that never crosses the ball.
  return ball + side * clearance * left - clearance * u;
}

bool push_holds(const Eigen::Vector2d& ball_in_ground, double heading_error, const DribbleParams& p) {
  return std::abs(ball_in_ground.x()) < p.keep_lateral && ball_in_ground.y() > 0.0 &&
         ball_in_ground.norm() < p.lose_distance && std::abs(wrap_angle(heading_error)) < p.keep_heading;
}

Dribble::Dribble(const Parameters& params, std::vector<std::string> walk_sets, const Eigen::Vector2d& target)
    : params_(DribbleParams::from(params)), go_(params, std::move(walk_sets)), target_(target) {}

bool Dribble::execute(const BehaviorInput& in, BehaviorOutput& out) {
  const Eigen::Vector2d ball = in.ball.position;
  if ((ball - target_).norm() < params_.done_distance) {
    out.motion = stop_request();
    out.motion.head_pitch = params_.head_pitch;
    return true;
  }
  if (phase_ == Phase::Push) {
    push(in, out, ball);
  } else {
    approach(in, out, ball);
  }
  out.motion.head_pitch = params_.head_pitch;
  return false;
}

void Dribble::approach(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& ball) {
  const Eigen::Vector2d u = dribble_direction(ball, target_);
  const double facing = heading_of(u);
  const bool behind = behind_ball(in.self.position, ball, target_, params_.behind_margin);
  const Eigen::Vector2d goal = behind
                                   ? approach_point(ball, target_, params_.behind_distance)
                                   : detour_point(in.self.position, ball, target_, params_.detour_distance);
  const std::optional<double> heading = behind ? std::optional<double>(facing) : std::nullopt;
  // Re-aim only when the goal really moved: re-aiming clears goToTarget's "reached" hold, and the ball
  // estimate jitters by centimetres.
  if (!aimed_ || (goal - go_.target()).norm() > params_.retarget_distance ||
      heading.has_value() != go_.target_heading().has_value()) {
    go_.set_target(goal, heading);
    aimed_ = true;
  }
  go_.execute(in, out);
  if (behind && (in.self.position - goal).norm() < params_.start_distance &&
      std::abs(wrap_angle(facing - in.self.heading)) < params_.start_heading) {
    phase_ = Phase::Push;
    ++pushes_;
  }
}

void Dribble::push(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& ball) {
  const Eigen::Vector2d u = dribble_direction(ball, target_);
  const double error = wrap_angle(heading_of(u) - in.self.heading);
  const Eigen::Vector2d ball_ground = in.self.to_ground(ball);
  if (!push_holds(ball_ground, error, params_)) {
    phase_ = Phase::Approach;
    aimed_ = false;
    approach(in, out, ball);
    return;
  }
  const GoToTargetParams& gp = go_.params();
  const Eigen::Vector2d aim = in.self.to_ground(ball + params_.push_through * u);
  const double bearing = bearing_of(aim);
  out.motion = MotionRequest{};
  out.motion.kind = MotionRequest::Kind::Walk;
  out.motion.head_scan = true;
  out.motion.walk = direction_command(bearing, params_.push_speed, in.motion.side_to_forward);
  out.motion.walk.turn = turn_command(error, false, gp);
  out.motion.walk.set =
      choose_walk_set(bearing, aim.norm(), ball_ground.norm(), in.motion.walk_set, go_.walk_sets(), gp);
}

}  // namespace kicklab::agent
