#include "agent/behavior/team_play.hpp"

#include <cmath>
#include <numbers>
#include <utility>

#include "agent/behavior/play_ball.hpp"

namespace kicklab::agent {

namespace {

constexpr double kPostMargin = 0.2;  // m beyond the posts that still counts as "inside the goal" for a dive
constexpr double kStep = 0.02;       // s: the dive's prediction step (one cycle)

}  // namespace

TeamPlayParams TeamPlayParams::from(const Parameters& params) {
  const std::string s = "behavior.team.";
  TeamPlayParams p;
  p.ball_memory = params.get_positive(s + "ball_memory_s");
  p.retarget_distance = params.get_positive(s + "retarget_distance_m");
  p.set_play_distance = params.get_positive(s + "set_play_distance_m");
  p.taker_wait = params.get_positive(s + "taker_wait_s");
  p.taker_release = params.get_positive(s + "taker_release_m");
  p.vote_max_age = params.get_positive(s + "vote_max_age_s");
  p.lost_turn_after = params.get_positive(s + "lost_turn_after_s");
  p.lost_turn = params.get_positive(s + "lost_turn");
  p.kick_opponent_distance = params.get_positive(s + "kick_opponent_distance_m");
  p.shot_distance = params.get_positive(s + "shot_distance_m");
  p.dive_min_speed = params.get_positive(s + "dive_min_speed_mps");
  p.dive_horizon = params.get_positive(s + "dive_horizon_s");
  p.dive_min_reach = params.get_positive(s + "dive_min_reach_m");
  p.dive_reach = params.get_positive(s + "dive_reach_m");
  return p;
}

std::optional<TeamView> team_view(const BehaviorInput& in, const KickoffFormation& kickoff, double ball_memory) {
  TeamView v;
  const int me = in.game.unum;
  bool ball = false;
  if (in.ball.known && in.game.server_time - in.ball.last_seen_time <= ball_memory) {
    v.ball = in.ball.position;
    ball = true;
  } else {
    double freshest = -1e9;
    for (const PlayerEstimate& t : in.players.teammates) {
      if (!t.ball_known || in.game.game_time - t.ball_seen_time > ball_memory || t.ball_seen_time <= freshest) continue;
      freshest = t.ball_seen_time;
      v.ball = t.ball;
      ball = true;
    }
  }
  if (!ball) return std::nullopt;
  for (int u = 1; u <= kTeamSize; ++u) {
    const KickoffSpot& spot = kickoff.spot(u);
    v.players[static_cast<std::size_t>(u - 1)] = {spot.x, spot.y};
  }
  for (const PlayerEstimate& t : in.players.teammates) {
    if (t.unum >= 1 && t.unum <= kTeamSize && t.last_seen_time >= 0.0) {
      v.players[static_cast<std::size_t>(t.unum - 1)] = t.position;
    }
  }
  if (me >= 1 && me <= kTeamSize) v.players[static_cast<std::size_t>(me - 1)] = in.self.position;
  return v;
}

std::string_view dive_for(const BallEstimate& ball, const SelfPose& self, const TeamPlayParams& p,
                          const FormationField& field) {
  if (!ball.known || ball.velocity.x() > -p.dive_min_speed * 0.5 || ball.velocity.norm() < p.dive_min_speed) {
    return {};
  }
  const double line = self.position.x();
  if (ball.position.x() <= line) return {};  // already past the goalie
  for (double t = kStep; t <= p.dive_horizon + 1e-9; t += kStep) {
    const Eigen::Vector2d at = ball.predict(t);
    if (at.x() > line) continue;
    if (std::abs(at.y()) > field.goal_half_width + kPostMargin) return {};  // wide of the goal
    const Eigen::Vector2d ground = self.to_ground(at);  // x right, y forward
    const double beside = std::abs(ground.x());
    if (beside < p.dive_min_reach || beside > p.dive_reach) return {};
    return ground.x() < 0.0 ? "dive_left" : "dive_right";
  }
  return {};
}

bool own_set_play(std::string_view mode, protocol::Side side) {
  return mode != "PlayOn" && may_play_ball(mode, side);
}

TeamPlay::TeamPlay(Strategy strategy, FormationField field, KickoffFormation kickoff, const Parameters& params,
                   std::vector<std::string> walk_sets, std::vector<IkKickDefinition> kicks, ReachTest reach)
    : strategy_(std::move(strategy)),
      field_(field),
      kickoff_(std::move(kickoff)),
      params_(TeamPlayParams::from(params)),
      sets_(std::move(walk_sets)),
      kicks_(strategy_.kick ? std::move(kicks) : std::vector<IkKickDefinition>{}),
      reach_(std::move(reach)),
      go_(params, sets_),
      dribble_(params, sets_, Eigen::Vector2d(field_.half_length, 0.0)),
      kick_params_(KickBallParams::from(params)),
      go_params_(GoToTargetParams::from(params)) {}

bool TeamPlay::is_ready(const BehaviorInput& in) const {
  const std::string_view mode = in.game.play_mode;
  if (mode.empty() || mode == "BeforeKickOff" || mode == "GameOver" || mode.starts_with("Goal_")) return false;
  return in.game.side != protocol::Side::None && in.game.unum >= 1 && in.game.unum <= kTeamSize;
}

std::string_view TeamPlay::role_name() const {
  if (unum_ < 1) return "";
  return team_role_name(strategy_, roles_.of_unum[static_cast<std::size_t>(unum_ - 1)]);
}

void TeamPlay::track_taker(const BehaviorInput& in, const TeamView& view) {
  const std::string& mode = in.game.play_mode;
  if (mode != last_mode_) {
    // Our set play just became PlayOn: whoever was on the ball took it.
    if (mode == "PlayOn" && own_set_play(last_mode_, in.game.side) && last_on_ball_ >= 2) {
      taker_ = last_on_ball_;
      taker_until_ = in.game.server_time + params_.taker_wait;
    } else if (mode != "PlayOn") {
      taker_ = 0;
    }
    last_mode_ = mode;
  }
  if (taker_ == 0) return;
  bool released = in.game.server_time > taker_until_;
  for (int u = 2; u <= kTeamSize && !released; ++u) {
    if (u != taker_ && (view.players[static_cast<std::size_t>(u - 1)] - view.ball).norm() < params_.taker_release) {
      released = true;
    }
  }
  if (released) taker_ = 0;
}

bool TeamPlay::should_kick(const BehaviorInput& in, const TeamView& view) const {
  if (kicks_.empty()) return false;
  if (own_set_play(in.game.play_mode, in.game.side)) return true;
  if ((view.ball - Eigen::Vector2d(field_.half_length, 0.0)).norm() < params_.shot_distance) return true;
  for (const PlayerEstimate& o : in.players.opponents) {
    if (o.last_seen_time >= 0.0 && in.game.server_time - o.last_seen_time < 1.0 &&
        (o.position - view.ball).norm() < params_.kick_opponent_distance) {
      return true;
    }
  }
  return false;
}

void TeamPlay::go_to(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& target,
                     const Eigen::Vector2d& face) {
  const Eigen::Vector2d d = face - target;
  const double heading = d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : 0.0;
  if (!aimed_ || (*aimed_ - target).norm() > params_.retarget_distance) {
    go_.set_target(target, heading);
    aimed_ = target;
  }
  go_.execute(in, out);
}

void TeamPlay::play_ball(const BehaviorInput& in, BehaviorOutput& out, const TeamView& view) {
  const Eigen::Vector2d goal(field_.half_length, 0.0);  // the opponent goal's centre
  if (!may_play_ball(in.game.play_mode, in.game.side)) {
    // The opponents' set play: wait on the own goal's side of the ball, out of its way.
    kick_.reset();
    const Eigen::Vector2d own_goal(-field_.half_length, 0.0);
    const Eigen::Vector2d away = (own_goal - view.ball).normalized();
    action_ = Action::WaitSetPlay;
    go_to(in, out, view.ball + params_.set_play_distance * away, view.ball);
    return;
  }
  if (!kick_ && should_kick(in, view)) {
    kick_ = std::make_unique<KickBall>(kick_params_, go_params_, sets_, kicks_, reach_, goal);
    ++kicks_started_;
  }
  if (kick_) {
    action_ = Action::Kick;
    if (kick_->execute(in, out)) kick_.reset();  // played: dribble or kick again next cycle
    return;
  }
  action_ = Action::Dribble;
  dribble_.execute(in, out);
}

bool TeamPlay::execute(const BehaviorInput& raw, BehaviorOutput& out) {
  unum_ = raw.game.unum;
  // A dive plays to its end (the get-up follows from the basic player).
  if (!diving_.empty()) {
    if (raw.motion.busy) {
      out.motion.kind = MotionRequest::Kind::Skill;
      out.motion.skill = diving_;
      out.motion.urgent = true;
      action_ = Action::Dive;
      return false;
    }
    diving_.clear();
  }
  // Lost (no landmark has fitted for a while, e.g. after the referee put us off the field facing away):
  // turn in place while the head scans, until the landmarks come back into view.
  if (!raw.self.localized) {
    lost_for_ += raw.game.dt;
  } else {
    lost_for_ = 0.0;
  }
  if (lost_for_ > params_.lost_turn_after) {
    action_ = Action::Relocalize;
    kick_.reset();
    aimed_.reset();
    out.motion.kind = MotionRequest::Kind::Walk;
    out.motion.walk = WalkCommand{0.0, 0.0, params_.lost_turn, sets_.front()};
    out.motion.head_scan = true;
    return false;
  }
  const std::optional<TeamView> view = team_view(raw, kickoff_, params_.ball_memory);
  if (!view) {
    action_ = Action::Search;  // nobody knows where the ball is: stand and look
    kick_.reset();
    aimed_.reset();
    out.motion = stop_request();
    return false;
  }
  track_taker(raw, *view);
  roles_ = decide_team_roles(strategy_, field_, *view, taker_);
  const std::optional<RoleSuggestion> own = suggestion_of(strategy_, roles_);
  if (own) {
    std::vector<HeardSuggestion> heard{{unum_, *own}};
    for (const PlayerEstimate& t : raw.players.teammates) {
      if (t.roles && t.unum != unum_ && raw.game.server_time - t.roles_time <= params_.vote_max_age) {
        heard.push_back({t.unum, *t.roles});
      }
    }
    const std::optional<RoleSuggestion> winner = vote(heard);
    if (winner && !(*winner == *own)) {
      roles_ = roles_of(strategy_, field_, *view, *winner);
      ++overruled_;
    }
    out.roles = own;  // we say what we see, so the vote follows the game rather than its own past
  }
  last_on_ball_ = roles_.on_ball_unum;
  const TeamRole& mine = roles_.of_unum[static_cast<std::size_t>(unum_ - 1)];

  // The sub-behaviours read the ball from the input: give them the team ball.
  BallEstimate ball = raw.ball;
  if (!(raw.ball.known && (ball.position - view->ball).norm() < 1e-9)) {
    ball.known = true;
    ball.position = view->ball;
    ball.velocity.setZero();
  }
  const BehaviorInput in{raw.game, raw.body, raw.self, ball, raw.players, raw.motion};

  // The goalie dives for a ball about to pass it even when it would play the ball (in its area, nearest).
  if (unum_ == 1) {
    const std::string_view dive = dive_for(raw.ball, raw.self, params_, field_);
    if (!dive.empty() && raw.game.play_mode == "PlayOn") {
      diving_ = std::string(dive);
      ++dives_;
      action_ = Action::Dive;
      out.motion.kind = MotionRequest::Kind::Skill;
      out.motion.skill = diving_;
      out.motion.urgent = true;
      return false;
    }
  }
  if (mine.on_ball) {
    aimed_.reset();
    play_ball(in, out, *view);
    return false;
  }
  kick_.reset();
  action_ = Action::Position;
  go_to(in, out, mine.target, view->ball);
  return false;
}

}  // namespace kicklab::agent
