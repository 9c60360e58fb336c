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

Side opponent(Side s) { return s == Side::Left ? Side::Right : Side::Left; }
double sign(double v) { return v < 0.0 ? -1.0 : 1.0; }

}  // namespace

Referee::Referee(const sim::SimSpec& spec, RefereeRules rules) : spec_(spec), rules_(rules) {}

void Referee::change(GameState& game, PlayMode m) {
  game.set_play_mode(m);
  seen_changes_ = game.play_mode_changes();
  mode_time_ = 0.0;
  touched_in_mode_ = false;
  spot_.reset();
}

void Referee::place_ball(sim::World& world, const Eigen::Vector3d& p) {
  world.set_ball_position(p);
  world.set_ball_velocity(Eigen::Vector3d::Zero());  // also stops its spin
}

void Referee::update(GameState& game, sim::World& world, const std::vector<BallTouch>& touches) {
  const double dt = spec_.physics.cycle;
  const Eigen::Vector3d ball = world.ball_position();
  // A mode set by someone else (trainer, monitor, the clock at half time) starts its own timers here.
  if (!seen_changes_valid_ || game.play_mode_changes() != seen_changes_) {
    seen_changes_valid_ = true;
    seen_changes_ = game.play_mode_changes();
    mode_time_ = 0.0;
    touched_in_mode_ = false;
    spot_.reset();
    if (is_set_piece(game.play_mode())) spot_ = ball;  // a trainer's set piece is taken where the ball is
  } else {
    mode_time_ += dt;
  }
  if (!touches.empty()) last_touch_ = touches.front();
  touch_count_ += touches.size();
  const bool touched = !touches.empty();

  const double half_length = spec_.field.length / 2.0;
  const double half_width = spec_.field.width / 2.0;
  const double r = spec_.ball.radius;
  const bool in_field = std::abs(ball.x()) < half_length + r && std::abs(ball.y()) < half_width + r;

  const PlayMode mode = game.play_mode();
  switch (mode) {
    case PlayMode::PlayOn:
      if (check_goal(game, world, ball) || check_out(game, world, ball)) return;
      break;
    case PlayMode::KickOffLeft:
    case PlayMode::KickOffRight:
      if (touched) {
        change(game, PlayMode::PlayOn);
        return;
      }
      if (mode_time_ + 1e-9 >= rules_.drop_ball_time) {
        drop_ball(game, world, ball);
        return;
      }
      break;
    case PlayMode::GoalLeft:
    case PlayMode::GoalRight:
      // Strictly more than the pause: the rules_game fixture has Goal_Left in T1's perception 81 and
      // KickOff_Right first in perception 232, 151 cycles later.
      if (mode_time_ > rules_.goal_pause + 1e-9) {
        place_ball(world, Eigen::Vector3d(0.0, 0.0, r));
        change(game, mode == PlayMode::GoalLeft ? PlayMode::KickOffRight : PlayMode::KickOffLeft);
        return;
      }
      break;
    default:
      if (!is_set_piece(mode)) break;
      // For the first second nothing happens; after it a touch (later than pause + grace) ends the hold.
      if (mode_time_ + 1e-9 < rules_.kick_in_pause) break;
      if (touched && mode_time_ > rules_.kick_in_pause + rules_.touch_grace) touched_in_mode_ = true;
      if (!touched_in_mode_) {
        if (mode_time_ + 1e-9 >= rules_.drop_ball_time) {
          drop_ball(game, world, ball);
          return;
        }
        if (spot_) place_ball(world, *spot_);
        break;
      }
      if (mode == PlayMode::GoalKickLeft || mode == PlayMode::GoalKickRight) {
        // PlayOn only once the touched ball has left the penalty area.
        const double area_x = half_length - spec_.field.penalty_length;
        const double area_y = (spec_.field.penalty_width + spec_.field.goal_width) / 2.0;
        const bool in_area = std::abs(ball.x()) > area_x && std::abs(ball.y()) < area_y;
        if (in_area) break;
      }
      change(game, PlayMode::PlayOn);
      return;
  }
  if (in_field) last_in_field_ = ball;
}

bool Referee::check_goal(GameState& game, sim::World&, const Eigen::Vector3d& ball) {
  // The goal box detector lies behind the line: its contact with the ball sphere means the centre is past
  // the line, between the posts and under the crossbar plus a radius (rcssserver3d.md 6.5).
  const double half_length = spec_.field.length / 2.0;
  if (std::abs(ball.x()) <= half_length) return false;
  // Behind the goal (past the detector box at the back wall) is no goal.
  if (std::abs(ball.x()) >= half_length + spec_.field.goal_depth + spec_.ball.radius) return false;
  if (std::abs(ball.y()) >= spec_.field.goal_width / 2.0) return false;
  if (ball.z() >= spec_.field.goal_height + spec_.ball.radius) return false;
  const Side scorer = ball.x() > 0.0 ? Side::Left : Side::Right;
  game.set_score(scorer, game.score(scorer) + 1);
  change(game, scorer == Side::Left ? PlayMode::GoalLeft : PlayMode::GoalRight);
  return true;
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
  const Side taker = opponent(last_touch_.side);
  Eigen::Vector3d spot;
  PlayMode next;
  if (over_goal_line) {
    const Side defender = ball.x() > 0.0 ? Side::Right : Side::Left;
    if (last_touch_.side == defender) {
      // "temp value for RoboCup 2012": not the corner but (width + goal width) / 4 from the axis.
      spot = Eigen::Vector3d(sign(ball.x()) * (half_length - r),
                             sign(ball.y()) * ((spec_.field.width + spec_.field.goal_width) / 4.0 - r), r);
      next = taker == Side::Left ? PlayMode::CornerKickLeft : PlayMode::CornerKickRight;
    } else {
      spot = Eigen::Vector3d(sign(ball.x()) * (half_length - rules_.goal_kick_dist), 0.0, r);
      next = defender == Side::Left ? PlayMode::GoalKickLeft : PlayMode::GoalKickRight;
    }
  } else {
    // Kick-in where the ball was last inside the field, on the side line moved in by a radius.
    spot = Eigen::Vector3d(last_in_field_.x(), sign(ball.y()) * (half_width - r), r);
    next = taker == Side::Left ? PlayMode::KickInLeft : PlayMode::KickInRight;
  }
  change(game, next);
  spot_ = spot;
  place_ball(world, spot);
  return true;
}

void Referee::drop_ball(GameState& game, sim::World& world, const Eigen::Vector3d& ball) {
  // The ball stays where it is, but inside the side lines and out of the penalty areas (to the area's
  // corner). Moving nearby players back is left for the repositioning rules.
  const double half_length = spec_.field.length / 2.0;
  const double half_width = spec_.field.width / 2.0;
  const double r = spec_.ball.radius;
  Eigen::Vector3d p = ball;
  if (std::abs(p.y()) > half_width - r) p.y() = sign(p.y()) * (half_width - r);
  if (std::abs(p.x()) > half_length - r) p.x() = sign(p.x()) * (half_length - r);
  const double area_x = half_length - spec_.field.penalty_length;
  const double area_y = (spec_.field.penalty_width + spec_.field.goal_width) / 2.0;
  if (std::abs(p.x()) > area_x && std::abs(p.y()) < area_y) {
    p.x() = sign(p.x()) * area_x;
    p.y() = sign(p.y()) * area_y;
  }
  p.z() = std::max(p.z(), r);
  place_ball(world, p);
  change(game, PlayMode::PlayOn);
}

}  // namespace kicklab::referee
