#include "agent/behavior/go_to_target.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

namespace kicklab::agent {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

bool has_set(const std::vector<std::string>& sets, std::string_view name) {
  return std::find(sets.begin(), sets.end(), name) != sets.end();
}

}  // namespace

GoToTargetParams GoToTargetParams::from(const Parameters& params) {
  const std::string s = "behavior.go_to_target.";
  GoToTargetParams p;
  p.turn_gain = params.get_positive(s + "turn_gain");
  p.min_turn = params.get_fraction(s + "min_turn");
  p.max_turn = params.get_positive(s + "max_turn");
  p.turn_slow_down = params.get_fraction(s + "turn_slow_down");
  p.near_distance = params.get_positive(s + "near_distance_m");
  p.far_distance = params.get_positive(s + "far_distance_m");
  p.slow_down_distance = params.get_positive(s + "slow_down_distance_m");
  p.min_speed = params.get_fraction(s + "min_speed");
  p.position_tolerance = params.get_positive(s + "position_tolerance_m");
  p.heading_tolerance = params.get_positive(s + "heading_tolerance_deg") * kRadPerDeg;
  p.resume_distance = params.get_positive(s + "resume_distance_m");
  p.resume_heading = params.get_positive(s + "resume_heading_deg") * kRadPerDeg;
  p.sprint_bearing = params.get_positive(s + "sprint_bearing_deg") * kRadPerDeg;
  p.sprint_exit_bearing = params.get_positive(s + "sprint_exit_bearing_deg") * kRadPerDeg;
  p.positioning_ball_distance = params.get_positive(s + "positioning_ball_distance_m");
  p.positioning_exit_distance = params.get_positive(s + "positioning_exit_distance_m");
  if (p.max_turn > 1.0 || p.max_turn < p.min_turn) {
    throw ParameterError(s + "max_turn must be in [min_turn, 1] (" + params.origin(s + "max_turn") + ")");
  }
  // A blend whose ends are swapped, or a hold zone smaller than the arrival zone, would flip every cycle.
  if (p.far_distance < p.near_distance) {
    throw ParameterError(s + "far_distance_m must not be less than near_distance_m (" +
                         params.origin(s + "far_distance_m") + ")");
  }
  if (p.resume_distance < p.position_tolerance) {
    throw ParameterError(s + "resume_distance_m must not be less than position_tolerance_m (" +
                         params.origin(s + "resume_distance_m") + ")");
  }
  if (p.sprint_exit_bearing < p.sprint_bearing) {
    throw ParameterError(s + "sprint_exit_bearing_deg must not be less than sprint_bearing_deg (" +
                         params.origin(s + "sprint_exit_bearing_deg") + ")");
  }
  if (p.positioning_exit_distance < p.positioning_ball_distance) {
    throw ParameterError(s +
                         "positioning_exit_distance_m must not be less than positioning_ball_distance_m (" +
                         params.origin(s + "positioning_exit_distance_m") + ")");
  }
  if (p.resume_heading < p.heading_tolerance) {
    throw ParameterError(s + "resume_heading_deg must not be less than heading_tolerance_deg (" +
                         params.origin(s + "resume_heading_deg") + ")");
  }
  return p;
}

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

double bearing_of(const Eigen::Vector2d& ground) {
  if (ground.isZero()) return 0.0;
  return std::atan2(-ground.x(), ground.y());  // ground: x right, y forward; + = left of forward
}

WalkCommand direction_command(double bearing, double speed, double side_to_forward_ratio) {
  WalkCommand c;
  c.set = std::string(kInitialSet);
  const double fwd = std::cos(bearing);
  const double side = std::sin(bearing) / side_to_forward_ratio;
  const double larger = std::max(std::abs(fwd), std::abs(side));
  if (larger <= 0.0 || speed <= 0.0) return c;
  const double s = std::min(speed, 1.0);
  c.forward = s * fwd / larger;
  c.side = s * side / larger;
  return c;
}

double approach_speed(double distance, const GoToTargetParams& p) {
  if (distance < p.position_tolerance) return 0.0;
  if (distance >= p.slow_down_distance) return 1.0;
  return std::max(p.min_speed, distance / p.slow_down_distance);
}

double heading_error_toward(double distance, double bearing, std::optional<double> final_heading_error,
                            const GoToTargetParams& p) {
  const double final_error = final_heading_error ? wrap_angle(*final_heading_error) : 0.0;
  if (distance >= p.far_distance) return bearing;
  if (distance <= p.near_distance || p.far_distance <= p.near_distance) return final_error;
  const double w = (distance - p.near_distance) / (p.far_distance - p.near_distance);
  return w * bearing + (1.0 - w) * final_error;
}

double turn_command(double heading_error, bool in_place, const GoToTargetParams& p) {
  double t = std::clamp(p.turn_gain * heading_error, -p.max_turn, p.max_turn);
  if (in_place && heading_error != 0.0 && std::abs(t) < p.min_turn)
    t = std::copysign(p.min_turn, heading_error);
  return t;
}

WalkCommand command_toward(const Eigen::Vector2d& target_in_ground, std::optional<double> final_heading_error,
                           double side_to_forward_ratio, const GoToTargetParams& p, bool hold_position) {
  const double distance = target_in_ground.norm();
  const double bearing = bearing_of(target_in_ground);
  const double speed = hold_position ? 0.0 : approach_speed(distance, p);
  const double turn =
      turn_command(heading_error_toward(distance, bearing, final_heading_error, p), speed == 0.0, p);
  // Walking hard sideways or backward while turning hard is where the walk is least stable: turn first.
  const double turning = std::abs(turn) / p.max_turn;
  WalkCommand c =
      direction_command(bearing, speed * (1.0 - p.turn_slow_down * turning), side_to_forward_ratio);
  c.turn = turn;
  return c;
}

bool arrived(double distance, std::optional<double> final_heading_error, const GoToTargetParams& p) {
  if (distance >= p.position_tolerance) return false;
  return !final_heading_error || std::abs(wrap_angle(*final_heading_error)) < p.heading_tolerance;
}

std::string choose_walk_set(double bearing, double distance, std::optional<double> ball_distance,
                            std::string_view current, const std::vector<std::string>& sets,
                            const GoToTargetParams& p) {
  const double ball_limit =
      current == kPositioningSet ? p.positioning_exit_distance : p.positioning_ball_distance;
  if (ball_distance && *ball_distance < ball_limit && has_set(sets, kPositioningSet)) {
    return std::string(kPositioningSet);
  }
  const double bearing_limit = current == kSprintSet ? p.sprint_exit_bearing : p.sprint_bearing;
  if (distance > p.near_distance && std::abs(wrap_angle(bearing)) < bearing_limit &&
      has_set(sets, kSprintSet)) {
    return std::string(kSprintSet);
  }
  return std::string(kInitialSet);
}

GoToTarget::GoToTarget(const Parameters& params, std::vector<std::string> walk_sets)
    : GoToTarget(GoToTargetParams::from(params), std::move(walk_sets)) {}

GoToTarget::GoToTarget(GoToTargetParams params, std::vector<std::string> walk_sets)
    : params_(params), sets_(std::move(walk_sets)) {}

void GoToTarget::set_target(const Eigen::Vector2d& position, std::optional<double> heading) {
  target_ = position;
  heading_ = heading;
  holding_position_ = false;
  holding_heading_ = false;
}

bool GoToTarget::execute(const BehaviorInput& in, BehaviorOutput& out) {
  const Eigen::Vector2d ground = in.self.to_ground(target_);
  const double distance = ground.norm();
  std::optional<double> heading_error;
  if (heading_) heading_error = wrap_angle(*heading_ - in.self.heading);

  // Hysteresis: the localization estimate jitters by centimetres while standing, so a reached position
  // (heading) is held until the estimate leaves a larger zone, instead of stepping back and forth.
  if (distance < params_.position_tolerance) holding_position_ = true;
  if (distance > params_.resume_distance) holding_position_ = false;
  if (!heading_error) {
    holding_heading_ = true;
  } else {
    if (std::abs(*heading_error) < params_.heading_tolerance) holding_heading_ = true;
    if (std::abs(*heading_error) > params_.resume_heading || !holding_position_) holding_heading_ = false;
  }

  if (holding_position_ && holding_heading_) {
    out.motion = stop_request();
    return true;
  }
  out.motion.kind = MotionRequest::Kind::Walk;
  out.motion.head_scan = true;
  out.motion.walk =
      command_toward(ground, heading_error, in.motion.side_to_forward, params_, holding_position_);
  if (holding_position_ && !heading_error) out.motion.walk.turn = 0.0;
  std::optional<double> ball_distance;
  if (in.ball.known) ball_distance = (in.ball.position - in.self.position).norm();
  out.motion.walk.set =
      choose_walk_set(bearing_of(ground), distance, ball_distance, in.motion.walk_set, sets_, params_);
  // All zeros (in position with no heading error left) is the motion layer's stop: say so.
  if (out.motion.walk.stopped()) {
    out.motion = stop_request();
    return true;
  }
  return false;
}

MotionRequest stop_request() {
  MotionRequest m;
  m.kind = MotionRequest::Kind::Stand;
  m.head_scan = true;
  return m;
}

bool Stop::execute(const BehaviorInput& in, BehaviorOutput& out) {
  out.motion = stop_request();
  return in.motion.standing;
}

}  // namespace kicklab::agent
