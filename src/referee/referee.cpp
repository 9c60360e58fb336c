#include "referee/referee.hpp"

#include <algorithm>
#include <cmath>

namespace kicklab::referee {

using protocol::Side;

namespace {

bool is_set_piece(PlayMode m) {
  switch (m) {
    case PlayMode::KickInLeft:
    case PlayMode::KickInRight:
    case PlayMode::CornerKickLeft:
    case PlayMode::CornerKickRight:
    case PlayMode::GoalKickLeft:
    case PlayMode::GoalKickRight:
    case PlayMode::FreeKickLeft:
    case PlayMode::FreeKickRight:
    case PlayMode::DirectFreeKickLeft:
    case PlayMode::DirectFreeKickRight:
      return true;
    default:
      return false;
  }
}

// The side a set piece, kick-off, goal or pass mode belongs to.
Side mode_side(PlayMode m) {
  switch (m) {
    case PlayMode::KickOffLeft:
    case PlayMode::KickInLeft:
    case PlayMode::CornerKickLeft:
    case PlayMode::GoalKickLeft:
    case PlayMode::FreeKickLeft:
    case PlayMode::DirectFreeKickLeft:
    case PlayMode::GoalLeft:
    case PlayMode::PassLeft:
      return Side::Left;
    case PlayMode::KickOffRight:
    case PlayMode::KickInRight:
    case PlayMode::CornerKickRight:
    case PlayMode::GoalKickRight:
    case PlayMode::FreeKickRight:
    case PlayMode::DirectFreeKickRight:
    case PlayMode::GoalRight:
    case PlayMode::PassRight:
      return Side::Right;
    default:
      return Side::None;
  }
}

// Kick-ins and indirect free kicks may not score straight from the taker's kick (kick-offs neither, see
// kick_off_taker_); corner kicks, goal kicks and direct free kicks may, except into the taker's own goal.
bool is_indirect(PlayMode m) {
  return m == PlayMode::KickInLeft || m == PlayMode::KickInRight || m == PlayMode::FreeKickLeft ||
         m == PlayMode::FreeKickRight;
}

Side opponent(Side s) { return s == Side::Left ? Side::Right : Side::Left; }
double sign(double v) { return v < 0.0 ? -1.0 : 1.0; }
std::size_t index(Side s) { return s == Side::Right ? 1 : 0; }
bool paused(PlayMode m) { return m == PlayMode::BeforeKickOff || m == PlayMode::GoalLeft || m == PlayMode::GoalRight; }

// rcssserver3d's WasLastKickFromFreeKick: a kick is not instantaneous; contact within this long of the touch
// that took the kick is still that kick.
constexpr double kKickDuration = 0.1;

}  // namespace

Referee::Referee(const sim::SimSpec& spec, RefereeRules rules, std::uint64_t seed)
    : spec_(spec), rules_(rules), repositioner_(spec, rules, seed), fouls_(spec, rules), self_collisions_(rules) {}

bool Referee::joint_frozen(Side side, int unum, std::size_t joint) const {
  return self_collisions_.joint_frozen(side, unum, joint, now_);
}

std::vector<std::size_t> Referee::frozen_joints(Side side, int unum) const {
  return self_collisions_.frozen_joints(side, unum, now_);
}

void Referee::collect_fouls() {
  auto take = [&](const std::vector<Foul>& from, std::size_t& seen) {
    for (; seen < from.size(); ++seen) {
      Foul f = from[seen];
      f.index = static_cast<int>(all_fouls_.size()) + 1;
      all_fouls_.push_back(f);
    }
  };
  take(fouls_.fouls(), foul_fouls_seen_);
  take(self_collisions_.fouls(), self_fouls_seen_);
}

void Referee::change(GameState& game, PlayMode m) {
  game.set_play_mode(m);
  seen_changes_ = game.play_mode_changes();
  mode_time_ = 0.0;
  touched_in_mode_ = false;
  repel_pending_ = is_set_piece(m);
  spot_.reset();
}

void Referee::place_ball(sim::World& world, const Eigen::Vector3d& p) {
  world.set_ball_position(p);
  world.set_ball_velocity(Eigen::Vector3d::Zero());  // also stops its spin
}

bool Referee::in_penalty_area(const Eigen::Vector3d& p, Side owner) const {
  const double area_x = spec_.field.length / 2.0 - spec_.field.penalty_length;
  const double area_y = (spec_.field.penalty_width + spec_.field.goal_width) / 2.0;
  const bool x_in = owner == Side::Left ? p.x() < -area_x : p.x() > area_x;
  return x_in && std::abs(p.y()) < area_y;
}

Eigen::Vector3d Referee::out_of_penalty_areas(Eigen::Vector3d p) const {
  // To the corner of the area on the field side, the y sign following the ball (DropBall, UpdateFreeKick).
  const double area_x = spec_.field.length / 2.0 - spec_.field.penalty_length;
  const double area_y = (spec_.field.penalty_width + spec_.field.goal_width) / 2.0;
  if (in_penalty_area(p, Side::Left) || in_penalty_area(p, Side::Right)) {
    p.x() = sign(p.x()) * area_x;
    p.y() = sign(p.y()) * area_y;
  }
  return p;
}

std::optional<double> Referee::pass_score_wait(Side side) const {
  if (side == Side::None) return std::nullopt;
  const auto& w = pass_wait_[index(side)];
  if (!w) return std::nullopt;
  return std::max(0.0, w->until - now_);
}

void Referee::note_touches(const sim::World& world, const std::vector<BallTouch>& touches) {
  if (touches.empty()) return;
  last_touch_ = touches.front();
  last_touch_time_ = now_;
  touch_count_ += touches.size();
  const Eigen::Vector3d ball = world.ball_position();
  for (const auto& t : touches) {
    // The kick-off team may score again once the other team touched the ball, or it touched the ball
    // outside the centre circle.
    if (kick_off_taker_) {
      const bool outside = std::hypot(ball.x(), ball.y()) > rules_.centre_circle_radius;
      if (t.side != kick_off_taker_->side || outside) kick_off_taker_.reset();
    }
    // A pass mode's score wait ends once two different teammates touched the ball after it left the circle.
    auto& wait = pass_wait_[index(t.side)];
    if (wait && wait->left_circle && std::find(wait->touchers.begin(), wait->touchers.end(), t.unum) ==
                                          wait->touchers.end()) {
      wait->touchers.push_back(t.unum);
      if (wait->touchers.size() >= 2) wait.reset();
    }
  }
}

bool Referee::check_taker_double_touch(GameState& game) {
  // CheckFreeKickTakerFoul: once the kick is over (someone else touched, or the taker touched again later than
  // the kick's duration), a touch by the taker before anybody else is a foul: indirect free kick.
  if (!kick_taken_) return false;
  const bool same_kick = last_touch_.side == kick_taken_->side && last_touch_.unum == kick_taken_->unum &&
                         last_touch_time_ - kick_taken_->time < kKickDuration - 1e-9;
  if (same_kick) return false;
  const KickTaken taken = *kick_taken_;
  kick_taken_.reset();
  if (last_touch_.side != taken.side || last_touch_.unum != taken.unum) return false;
  change(game, opponent(taken.side) == Side::Left ? PlayMode::FreeKickLeft : PlayMode::FreeKickRight);
  return true;
}

void Referee::update(GameState& game, sim::World& world, const std::vector<Player>& players,
                     const std::vector<BallTouch>& touches) {
  const double dt = spec_.physics.cycle;
  now_ += dt;
  connected_players_ = players.size();
  // A mode set by someone else (trainer, monitor, the clock at half time) starts its own timers here.
  if (!seen_changes_valid_ || game.play_mode_changes() != seen_changes_) {
    seen_changes_valid_ = true;
    seen_changes_ = game.play_mode_changes();
    mode_time_ = 0.0;
    touched_in_mode_ = false;
    repel_pending_ = is_set_piece(game.play_mode());
    spot_.reset();
  } else {
    mode_time_ += dt;
  }
  note_touches(world, touches);
  const bool touched = !touches.empty();
  for (auto& w : pass_wait_) {
    if (w && now_ > w->until + 1e-9) w.reset();
  }
  Eigen::Vector3d ball = world.ball_position();
  for (auto& w : pass_wait_) {
    if (w && !w->left_circle &&
        std::hypot(ball.x() - w->centre.x(), ball.y() - w->centre.y()) > rules_.pass_mode_min_opp_ball_dist) {
      w->left_circle = true;
    }
  }

  const double half_length = spec_.field.length / 2.0;
  const double half_width = spec_.field.width / 2.0;
  const double r = spec_.ball.radius;

  const PlayMode mode = game.play_mode();
  switch (mode) {
    case PlayMode::BeforeKickOff:
      if (!players.empty()) repositioner_.keep_in_own_half(world, players);
      break;
    case PlayMode::PlayOn:
      if (check_taker_double_touch(game)) break;
      if (check_goal(game, world, ball) || check_out(game, world, ball)) break;
      break;
    case PlayMode::PassLeft:
    case PlayMode::PassRight: {
      const Side passer = mode_side(mode);
      repositioner_.keep_opponents_away(world, players, passer, ball);
      if (check_goal(game, world, ball) || check_out(game, world, ball)) break;
      if (touched || mode_time_ + 1e-9 >= rules_.pass_mode_duration) {
        // The score wait runs from the end of the pass mode.
        pass_mode_end_[index(passer)] = now_;
        if (auto& wait = pass_wait_[index(passer)]) wait->until = now_ + rules_.pass_mode_score_wait;
        change(game, PlayMode::PlayOn);
      }
      break;
    }
    case PlayMode::KickOffLeft:
    case PlayMode::KickOffRight: {
      const Side kicking = mode_side(mode);
      kick_taken_.reset();
      kick_off_taker_.reset();
      repositioner_.clear_for_kick_off(world, players, kicking);
      if (mode_time_ > rules_.drop_ball_time + 1e-9) {
        drop_ball_at(game, world, players, ball);
        break;
      }
      if (touched) {
        if (connected_players_ > 2) {
          kick_taken_ = KickTaken{last_touch_.side, last_touch_.unum, now_, true};
          kick_off_taker_ = kick_taken_;
        }
        change(game, PlayMode::PlayOn);
      }
      break;
    }
    case PlayMode::GoalLeft:
    case PlayMode::GoalRight:
      // The team that conceded is prepared for its kick-off. Strictly more than the pause: the rules_game
      // fixture has Goal_Left in T1's perception 81 and KickOff_Right first in perception 232, 151 cycles
      // later.
      repositioner_.clear_for_kick_off(world, players, opponent(mode_side(mode)));
      if (mode_time_ > rules_.goal_pause + 1e-9) {
        place_ball(world, Eigen::Vector3d(0.0, 0.0, r));
        change(game, mode == PlayMode::GoalLeft ? PlayMode::KickOffRight : PlayMode::KickOffLeft);
      }
      break;
    default:
      if (is_set_piece(mode)) update_set_piece(game, world, players, mode, ball);
      break;
  }
  // Any move of the referee exempts a player from charging for a while (rcssserver3d's MoveAgent).
  for (const sim::RobotId moved : repositioner_.take_moved()) {
    for (const auto& p : players) {
      if (p.robot == moved) fouls_.moved(p.side, p.unum);
    }
  }
  // Fouls are called whenever the game is not paused (AutomaticSimpleReferee); after GameOver they no longer
  // matter.
  if (!paused(game.play_mode()) && game.play_mode() != PlayMode::GameOver) {
    std::vector<std::pair<Side, int>> touchers;
    for (const auto& t : touches) touchers.emplace_back(t.side, t.unum);
    fouls_.update(game, world, players, touchers);
    self_collisions_.update(now_, game, world, players);
    collect_fouls();
  }
  ball = world.ball_position();
  const bool in_field = std::abs(ball.x()) < half_length + r && std::abs(ball.y()) < half_width + r;
  if (in_field) last_in_field_ = ball;
}

void Referee::update_set_piece(GameState& game, sim::World& world, const std::vector<Player>& players,
                               PlayMode mode, const Eigen::Vector3d& ball) {
  const Side taker = mode_side(mode);
  // A set piece the trainer started is taken where the ball is (free kicks out of the penalty areas).
  if (!spot_) spot_ = Eigen::Vector3d(ball.x(), ball.y(), spec_.ball.radius);
  // For the first second nothing happens.
  if (mode_time_ + 1e-9 < rules_.kick_in_pause) return;
  kick_taken_.reset();  // ResetKickChecks
  const bool free_kick = mode == PlayMode::FreeKickLeft || mode == PlayMode::FreeKickRight ||
                         mode == PlayMode::DirectFreeKickLeft || mode == PlayMode::DirectFreeKickRight;
  if (free_kick) spot_ = out_of_penalty_areas(*spot_);
  const bool goal_kick = mode == PlayMode::GoalKickLeft || mode == PlayMode::GoalKickRight;
  repositioner_.clear_opponents(world, players, taker, *spot_, goal_kick);
  if (mode_time_ > rules_.drop_ball_time + 1e-9) {
    drop_ball_at(game, world, players, *spot_);
    return;
  }
  // A touch later than the pause (and after the taker's teammates were repelled) takes the kick.
  if (!repel_pending_ && last_touch_time_ >= 0.0 &&
      last_touch_time_ > now_ - mode_time_ + rules_.kick_in_pause + rules_.touch_grace - 1e-9) {
    touched_in_mode_ = true;
  }
  if (!touched_in_mode_) {
    if (repel_pending_) {
      repositioner_.repel_for_kick(world, players, taker, *spot_);
      repel_pending_ = false;
    }
    place_ball(world, *spot_);
    return;
  }
  if (goal_kick) {
    // PlayOn only once the touched ball has left the penalty area.
    if (in_penalty_area(ball, taker)) return;
  }
  kick_taken_ = KickTaken{last_touch_.side, last_touch_.unum, last_touch_time_, is_indirect(mode)};
  change(game, PlayMode::PlayOn);
}

bool Referee::check_goal(GameState& game, sim::World& world, const Eigen::Vector3d& ball) {
  // The goal box detector lies behind the line: its contact with the ball sphere means the centre is past
  // the line, between the posts and under the crossbar plus a radius (rcssserver3d.md 6.5).
  const double half_length = spec_.field.length / 2.0;
  if (std::abs(ball.x()) <= half_length) return false;
  // Behind the goal (past the detector box at the back wall) is no goal.
  if (std::abs(ball.x()) >= half_length + spec_.field.goal_depth + spec_.ball.radius) return false;
  if (std::abs(ball.y()) >= spec_.field.goal_width / 2.0) return false;
  if (ball.z() >= spec_.field.goal_height + spec_.ball.radius) return false;
  const Side scored_on = ball.x() < 0.0 ? Side::Left : Side::Right;
  const Side scorer = opponent(scored_on);
  // Straight from the kick-off: the kicking team's goal becomes a goal kick for the defenders.
  if (kick_off_taker_ && kick_off_taker_->side == scorer) {
    kick_off_taker_.reset();
    kick_taken_.reset();
    award_goal_kick(game, world, scored_on);
    return true;
  }
  // Straight from the taker's kick: an indirect kick cannot score, and no kick scores into its own goal.
  if (kick_taken_ && connected_players_ > 2 && (kick_taken_->indirect || kick_taken_->side == scored_on)) {
    const Side taker = kick_taken_->side;
    kick_taken_.reset();
    if (taker == scored_on) {
      award_corner_kick(game, world, opponent(taker), ball.y());
    } else {
      award_goal_kick(game, world, scored_on);
    }
    return true;
  }
  // Within a pass mode's score wait the passing team cannot score: goal kick for the defenders.
  if (pass_wait_[index(scorer)]) {
    pass_wait_[index(scorer)].reset();
    award_goal_kick(game, world, scored_on);
    return true;
  }
  game.set_score(scorer, game.score(scorer) + 1);
  GoalRecord g;
  g.game_time = game.time();
  g.half = game.half();
  g.team = scorer;
  g.own_goal = last_touch_.side == scored_on;
  g.unum = last_touch_.side == scorer ? last_touch_.unum : 0;
  goals_.push_back(g);
  kick_taken_.reset();
  kick_off_taker_.reset();
  change(game, scorer == Side::Left ? PlayMode::GoalLeft : PlayMode::GoalRight);
  return true;
}

void Referee::award_goal_kick(GameState& game, sim::World& world, Side team) {
  const double x = (spec_.field.length / 2.0 - rules_.goal_kick_dist) * (team == Side::Left ? -1.0 : 1.0);
  change(game, team == Side::Left ? PlayMode::GoalKickLeft : PlayMode::GoalKickRight);
  spot_ = Eigen::Vector3d(x, 0.0, spec_.ball.radius);
  place_ball(world, *spot_);
}

void Referee::award_corner_kick(GameState& game, sim::World& world, Side team, double ball_y) {
  // "temp value for RoboCup 2012": not the corner but (width + goal width) / 4 from the axis, at the goal
  // line of the team that defends.
  const double r = spec_.ball.radius;
  const double x = (spec_.field.length / 2.0 - r) * (team == Side::Left ? 1.0 : -1.0);
  const double y = sign(ball_y) * ((spec_.field.width + spec_.field.goal_width) / 4.0 - r);
  change(game, team == Side::Left ? PlayMode::CornerKickLeft : PlayMode::CornerKickRight);
  spot_ = Eigen::Vector3d(x, y, r);
  place_ball(world, *spot_);
}

bool Referee::check_out(GameState& game, sim::World& world, const Eigen::Vector3d& ball) {
  const double half_length = spec_.field.length / 2.0;
  const double half_width = spec_.field.width / 2.0;
  const double r = spec_.ball.radius;
  const bool over_goal_line = std::abs(ball.x()) >= half_length + r + rules_.out_margin;
  const bool over_side_line = std::abs(ball.y()) >= half_width + r + rules_.out_margin;
  if (!over_goal_line && !over_side_line) return false;
  // Nobody ever touched it: rcssserver3d lets it roll away.
  if (last_touch_.side == Side::None) return false;
  kick_taken_.reset();
  kick_off_taker_.reset();
  const Side taker = opponent(last_touch_.side);
  if (over_goal_line) {
    const Side defender = ball.x() > 0.0 ? Side::Right : Side::Left;
    if (last_touch_.side == defender) {
      award_corner_kick(game, world, taker, ball.y());
    } else {
      award_goal_kick(game, world, defender);
    }
    return true;
  }
  // Kick-in where the ball was last inside the field, on the side line moved in by a radius.
  change(game, taker == Side::Left ? PlayMode::KickInLeft : PlayMode::KickInRight);
  spot_ = Eigen::Vector3d(last_in_field_.x(), sign(ball.y()) * (half_width - r), r);
  place_ball(world, *spot_);
  return true;
}

void Referee::drop_ball(GameState& game, sim::World& world, const std::vector<Player>& players) {
  drop_ball_at(game, world, players, world.ball_position());
}

void Referee::drop_ball_at(GameState& game, sim::World& world, const std::vector<Player>& players,
                           Eigen::Vector3d p) {
  // The ball stays where it is, but out of the penalty areas (to the area's corner) and inside the side
  // lines; players of both teams near it are moved back; then anyone may touch it.
  const double half_length = spec_.field.length / 2.0;
  const double half_width = spec_.field.width / 2.0;
  const double r = spec_.ball.radius;
  p = out_of_penalty_areas(p);
  if (std::abs(p.y()) > half_width - r) p.y() = sign(p.y()) * (half_width - r);
  if (std::abs(p.x()) > half_length - r) p.x() = sign(p.x()) * (half_length - r);
  p.z() = std::max(p.z(), r);
  place_ball(world, p);
  repositioner_.clear_for_drop_ball(world, players, p);
  kick_taken_.reset();
  kick_off_taker_.reset();
  change(game, PlayMode::PlayOn);
}

bool Referee::request_pass(GameState& game, const sim::World& world, const std::vector<Player>& players,
                           Side side, int unum) {
  if (game.play_mode() != PlayMode::PlayOn || side == Side::None) return false;
  if (now_ - pass_mode_end_[index(side)] < rules_.pass_mode_retry_wait - 1e-9) return false;
  const Eigen::Vector3d ball = world.ball_position();
  if (world.ball_velocity().norm() > rules_.pass_mode_max_ball_speed) return false;
  auto flat_distance = [&](const Player& p) {
    const Eigen::Vector3d t = world.torso_pose(p.robot).translation();
    return std::hypot(t.x() - ball.x(), t.y() - ball.y());
  };
  bool passer_near = false;
  for (const auto& p : players) {
    if (p.side == side && p.unum == unum) passer_near = flat_distance(p) <= rules_.pass_mode_max_ball_dist;
    if (p.side == opponent(side) && flat_distance(p) < rules_.pass_mode_min_opp_ball_dist) return false;
  }
  if (!passer_near) return false;
  change(game, side == Side::Left ? PlayMode::PassLeft : PlayMode::PassRight);
  PassWait wait;
  wait.until = now_ + rules_.pass_mode_duration + rules_.pass_mode_score_wait;  // set again when it ends
  wait.centre = ball;
  pass_wait_[index(side)] = wait;
  return true;
}

}  // namespace kicklab::referee
