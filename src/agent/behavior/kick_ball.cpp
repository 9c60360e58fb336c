#include "agent/behavior/kick_ball.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace kicklab::agent {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// GoToTarget's parameters for the final walk to the kick's pose: its own, with the kick's tolerances.
GoToTargetParams final_walk(GoToTargetParams go, const KickBallParams& p) {
  go.position_tolerance = p.final_position_tolerance;
  go.resume_distance = p.final_resume_distance;
  return go;
}

}  // namespace

KickBallParams KickBallParams::from(const Parameters& params) {
  const std::string s = "behavior.kick.";
  KickBallParams p;
  p.cost.ball_penalty = params.get_positive(s + "ball_penalty");
  p.cost.path_radius = params.get_positive(s + "path_radius_m");
  p.switch_margin = params.get_positive(s + "switch_margin");
  p.start_reach = params.get_fraction(s + "start_reach");
  p.abort_reach = params.get_fraction(s + "abort_reach");
  const double samples = params.get_positive(s + "reach_samples");
  p.retarget_distance = params.get_positive(s + "retarget_distance_m");
  p.retarget_heading = params.get_positive(s + "retarget_heading_deg") * kRadPerDeg;
  p.detour_clearance = params.get_positive(s + "detour_clearance_m");
  p.staging_distance = params.get_positive(s + "staging_distance_m");
  p.lane_width = params.get_positive(s + "lane_width_m");
  p.lane_heading = params.get_positive(s + "lane_heading_deg") * kRadPerDeg;
  p.lane_exit_width = params.get_positive(s + "lane_exit_width_m");
  p.lane_exit_heading = params.get_positive(s + "lane_exit_heading_deg") * kRadPerDeg;
  p.final_position_tolerance = params.get_positive(s + "final_position_tolerance_m");
  p.final_resume_distance = params.get_positive(s + "final_resume_distance_m");
  if (p.final_resume_distance < p.final_position_tolerance) {
    throw ParameterError(s + "final_resume_distance_m must not be less than final_position_tolerance_m (" +
                         params.origin(s + "final_resume_distance_m") + ")");
  }
  p.near_ball_distance = params.get_positive(s + "near_ball_distance_m");
  p.near_ball_speed = params.get_fraction(s + "near_ball_speed");
  p.head_pitch = params.get(s + "head_pitch_deg") * kRadPerDeg;
  if (samples != std::floor(samples) || samples < 2.0) {
    throw ParameterError(s + "reach_samples must be a whole number >= 2 (" + params.origin(s + "reach_samples") +
                         ")");
  }
  p.reach_samples = static_cast<int>(samples);
  // A kick given up at a reach above the one that starts it would start and give up in the same cycle.
  if (p.abort_reach >= p.start_reach) {
    throw ParameterError(s + "abort_reach must be less than start_reach (" + params.origin(s + "abort_reach") +
                         ")");
  }
  // The waypoint must lie outside the corridor, or the path from it would pass the ball again.
  if (p.detour_clearance <= p.cost.path_radius) {
    throw ParameterError(s + "detour_clearance_m must exceed path_radius_m (" +
                         params.origin(s + "detour_clearance_m") + ")");
  }
  // Hysteresis: a lane left at a smaller offset than it is entered at would flip every cycle.
  if (p.lane_exit_width < p.lane_width || p.lane_exit_heading < p.lane_heading) {
    throw ParameterError(s + "lane_exit_width_m / lane_exit_heading_deg must not be less than lane_width_m / "
                         "lane_heading_deg (" + params.origin(s + "lane_exit_width_m") + ")");
  }
  if (p.near_ball_speed <= 0.0) {
    throw ParameterError(s + "near_ball_speed must be > 0 (" + params.origin(s + "near_ball_speed") + ")");
  }
  return p;
}

Eigen::Vector2d detour_waypoint(const Eigen::Vector2d& self, const Eigen::Vector2d& pose,
                                const Eigen::Vector2d& ball, double clearance) {
  const Eigen::Vector2d d = pose - self;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((ball - self).dot(d) / length2, 0.0, 1.0) : 0.0;
  Eigen::Vector2d side = self + t * d - ball;
  if (side.norm() < 1e-9) {
    // Exactly on the segment: to the left of the walking direction.
    side = length2 > 0.0 ? Eigen::Vector2d(-d.y(), d.x()) : Eigen::Vector2d::UnitY();
  }
  return ball + clearance * side.normalized();
}

Eigen::Vector2d staging_point(const KickPose& pose, const Eigen::Vector2d& ball, double distance) {
  Eigen::Vector2d away = pose.position - ball;
  if (away.norm() < 1e-9) away = -Eigen::Vector2d(std::cos(pose.heading), std::sin(pose.heading));
  return pose.position + distance * away.normalized();
}

bool in_lane(const Eigen::Vector2d& self, double self_heading, const KickPose& pose, const Eigen::Vector2d& ball,
             double width, double heading) {
  const Eigen::Vector2d staging = staging_point(pose, ball, 1.0);
  const Eigen::Vector2d v = staging - pose.position;  // unit: away from the ball
  const Eigen::Vector2d rel = self - pose.position;
  const double lateral = std::abs(rel.x() * v.y() - rel.y() * v.x());
  const bool before_ball = rel.dot(v) > -(pose.position - ball).norm();
  return lateral < width && before_ball && std::abs(wrap_angle(self_heading - pose.heading)) < heading;
}

WalkCommand cap_speed(WalkCommand c, double speed) {
  const double larger = std::max(std::abs(c.forward), std::abs(c.side));
  if (larger > speed && larger > 0.0) {
    c.forward *= speed / larger;
    c.side *= speed / larger;
  }
  return c;
}

KickBall::KickBall(const Parameters& params, std::vector<std::string> walk_sets,
                   std::vector<IkKickDefinition> kicks, ReachTest reach, const Eigen::Vector2d& target)
    : KickBall(KickBallParams::from(params), GoToTargetParams::from(params), std::move(walk_sets),
               std::move(kicks), std::move(reach), target) {}

KickBall::KickBall(KickBallParams params, GoToTargetParams go, std::vector<std::string> walk_sets,
                   std::vector<IkKickDefinition> kicks, ReachTest reach, const Eigen::Vector2d& target)
    : params_(params),
      go_(go, walk_sets),
      final_(final_walk(go, params), std::move(walk_sets)),
      kicks_(std::move(kicks)),
      reach_(std::move(reach)),
      target_(target) {}

bool KickBall::execute(const BehaviorInput& in, BehaviorOutput& out) {
  if (kicks_.empty()) {  // nothing to kick with (is_ready says so): stand
    out.motion = stop_request();
    return false;
  }
  const Eigen::Vector2d ball_ground = in.self.to_ground(in.ball.position);
  if (phase_ == Phase::Approach) {
    approach(in, out);
    // The reach test only where it can pass (near the ball): it runs the leg IK on every sampled point.
    if (chosen_ && ball_ground.norm() < params_.near_ball_distance) {
      last_reach_ = reach_(kicks_[*chosen_], ball_ground);
      if (last_reach_ > params_.start_reach) phase_ = Phase::Stop;
    }
  }
  if (phase_ == Phase::Stop) stop(in, out, ball_ground);
  if (phase_ == Phase::Kick) kick(in, out, ball_ground);
  if (phase_ == Phase::Done) out.motion = stop_request();
  out.motion.head_pitch = params_.head_pitch;
  return phase_ == Phase::Done;
}

void KickBall::approach(const BehaviorInput& in, BehaviorOutput& out) {
  const Eigen::Vector2d ball = in.ball.position;
  const std::optional<KickChoice> c = choose_kick(kicks_, in.self.position, in.self.heading, ball, target_,
                                                  params_.cost, chosen_, params_.switch_margin);
  if (chosen_ && c->index != *chosen_) ++choice_changes_;
  chosen_ = c->index;
  const bool was_in_lane = in_lane_;
  in_lane_ = in_lane_ ? ::kicklab::agent::in_lane(in.self.position, in.self.heading, c->pose, ball,
                                                   params_.lane_exit_width, params_.lane_exit_heading)
                     : ::kicklab::agent::in_lane(in.self.position, in.self.heading, c->pose, ball,
                                                   params_.lane_width, params_.lane_heading);
  const Eigen::Vector2d next =
      in_lane_ ? c->pose.position : staging_point(c->pose, ball, params_.staging_distance);
  const bool detour = !in_lane_ && ball_in_path(in.self.position, next, ball, params_.cost.path_radius);
  const Eigen::Vector2d goal =
      detour ? detour_waypoint(in.self.position, next, ball, params_.detour_clearance) : next;
  const std::optional<double> heading = detour ? std::nullopt : std::optional<double>(c->pose.heading);
  // The final walk to the pose with the kick's tighter tolerances: the reach region is a few centimetres.
  GoToTarget& go = in_lane_ ? final_ : go_;
  // Re-aim only when the goal really moved: re-aiming clears GoToTarget's "reached" hold, and the ball
  // estimate (hence the pose) jitters by centimetres.
  const bool turned = heading && go.target_heading() &&
                      std::abs(wrap_angle(*heading - *go.target_heading())) > params_.retarget_heading;
  const bool moved = (goal - go.target()).norm() > params_.retarget_distance;
  if (!aimed_ || in_lane_ != was_in_lane || detour != detouring_ || moved || turned) {
    go.set_target(goal, heading);
    aimed_ = true;
  }
  detouring_ = detour;
  go.execute(in, out);
  if (out.motion.kind == MotionRequest::Kind::Walk &&
      (ball - in.self.position).norm() < params_.near_ball_distance) {
    out.motion.walk = cap_speed(out.motion.walk, params_.near_ball_speed);
  }
}

void KickBall::stop(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& ball_ground) {
  // The walk's stopping steps carry the robot on: the reach is judged again once they have ended (the
  // walk's standstill; the motion layer starts the skill from there after its cool-down).
  if (in.motion.stepping) {
    out.motion = stop_request();
    return;
  }
  // Standing, the kick goes on unless the reach has fallen below abort_reach: the start_reach test was
  // passed, and the estimate's jitter alone moves the reach by a sample or two.
  last_reach_ = reach_(kicks_[*chosen_], ball_ground);
  if (last_reach_ >= params_.abort_reach) {
    phase_ = Phase::Kick;
    requested_time_ = in.game.server_time;
    return;
  }
  phase_ = Phase::Approach;
  aimed_ = false;
  approach(in, out);
}

void KickBall::kick(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& ball_ground) {
  if (in.motion.busy) {
    if (!started_) {
      started_ = true;
      started_time_ = in.game.server_time;
    }
  } else if (started_) {
    phase_ = Phase::Done;  // played to its end
    return;
  } else {
    // Not started yet (the walk is still stopping): the ball must still be within reach.
    last_reach_ = reach_(kicks_[*chosen_], ball_ground);
    if (last_reach_ < params_.abort_reach) {
      phase_ = Phase::Approach;
      requested_time_ = -1.0;
      aimed_ = false;
      approach(in, out);
      return;
    }
  }
  out.motion = MotionRequest{};
  out.motion.kind = MotionRequest::Kind::Skill;
  out.motion.skill = kicks_[*chosen_].skill;
  out.motion.ball = ball_ground;
  out.motion.head_scan = true;
}

}  // namespace kicklab::agent
