#include "referee/reposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace kicklab::referee {
namespace {

using protocol::Side;

// A player moved by a rule that is checked every cycle must end this far (m) inside what the rule allows:
// a standing robot sways by millimetres, and without the margin it would be moved again and again.
constexpr double kSettleMargin = 0.05;
// A radial push (repel, pass mode) puts the player exactly on its circle; this forgives the rounding.
constexpr double kOnCircle = -1e-9;
// Safe reposition: attempt k samples uniformly in a disc of radius 2 * agent_radius * (1 + k * this) around
// the rule's target, so the search starts next to it and widens (to about 9 m after 100 attempts).
constexpr double kReachGrowthPerAttempt = 0.1;

// The sign of x towards a team's own goal: left team -, right team +.
double own_sign(Side s) { return s == Side::Right ? 1.0 : -1.0; }
Side opponent(Side s) { return s == Side::Left ? Side::Right : Side::Left; }

// Does the rectangle [lo, hi], widened by slack, reach into the half of the field that is not `side`'s own?
bool reaches_other_half(Side side, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double slack) {
  return side == Side::Left ? hi.x() + slack > 0.0 : lo.x() - slack < 0.0;
}

// Distance from p to the rectangle [lo, hi] widened by slack (0 inside).
double distance_to_rect(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                        double slack) {
  const Eigen::Vector2d below = (lo.array() - slack - p.array()).max(0.0);
  const Eigen::Vector2d above = (p.array() - hi.array() - slack).max(0.0);
  return (below + above).norm();
}

// Distance from p to the farthest corner of the rectangle [lo, hi] widened by slack.
double farthest_corner(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                       double slack) {
  const Eigen::Vector2d d = (p - lo).cwiseAbs().cwiseMax((hi - p).cwiseAbs()).array() + slack;
  return d.norm();
}

}  // namespace

Repositioner::Repositioner(const sim::SimSpec& spec, const RefereeRules& rules, std::uint64_t seed)
    : spec_(spec), rules_(rules), rng_(seed) {}

double Repositioner::uniform01() {
  return static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0);  // 53 random bits / 2^53
}

Repositioner::Footprint Repositioner::footprint(const sim::World& world, sim::RobotId robot) {
  Footprint f;
  f.centre = world.torso_pose(robot).translation().head<2>();
  f.min = f.centre;
  f.max = f.centre;
  const auto& bodies = world.model(robot).bodies;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (!bodies[b].has_collider) continue;
    const Eigen::Isometry3d pose = world.body_pose(robot, b);
    const Eigen::Matrix3d abs_rot = pose.linear().cwiseAbs();
    const auto& shape = bodies[b].shape;
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  // half extent of the collider's world-axis box
    switch (shape.kind) {
      case robot::ShapeKind::Box:
        half = abs_rot * (shape.box_size / 2.0);
        break;
      case robot::ShapeKind::Sphere:
        half = Eigen::Vector3d::Constant(shape.radius);
        break;
      case robot::ShapeKind::Capsule:
        half = abs_rot.col(2) * (shape.length / 2.0) + Eigen::Vector3d::Constant(shape.radius);
        break;
    }
    const Eigen::Vector2d c = pose.translation().head<2>();
    f.min = f.min.cwiseMin(c - half.head<2>());
    f.max = f.max.cwiseMax(c + half.head<2>());
  }
  return f;
}

std::vector<Repositioner::Spot> Repositioner::spots(const sim::World& world,
                                                    const std::vector<Player>& players) const {
  std::vector<Spot> out;
  out.reserve(players.size());
  for (const auto& p : players) {
    if (!world.has_robot(p.robot)) continue;
    const Footprint f = footprint(world, p.robot);
    out.push_back({p.robot, p.side, f.centre, f.min - f.centre, f.max - f.centre});
  }
  return out;
}

bool Repositioner::inside_field(const Eigen::Vector2d& xy) const {
  return std::abs(xy.x()) <= spec_.field.length / 2.0 && std::abs(xy.y()) <= spec_.field.width / 2.0;
}

double Repositioner::clearance(const std::vector<Spot>& all, std::size_t self, const Eigen::Vector2d& xy,
                               const Eigen::Vector2d& ball) const {
  double c = (xy - ball).norm() - rules_.agent_radius - spec_.ball.radius;
  for (std::size_t j = 0; j < all.size(); ++j) {
    if (j == self) continue;
    c = std::min(c, (xy - all[j].xy).norm() - 2.0 * rules_.agent_radius);
  }
  return c;
}

Eigen::Vector2d Repositioner::moved_back(Side side, const Eigen::Vector2d& centre, double move,
                                         const Eigen::Vector2d& xy) const {
  const double x = centre.x() + own_sign(side) * move;
  if (std::abs(x) > spec_.field.length / 2.0) {
    // Behind the goal line: rcssserver3d moves the player along y instead, towards the field's long axis.
    return {xy.x(), centre.y() < 0.0 ? centre.y() + move : centre.y() - move};
  }
  return {x, xy.y()};
}

Eigen::Vector2d Repositioner::pushed_out(Side side, const Eigen::Vector2d& centre, double radius,
                                         const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d d = xy - centre;
  const double n = d.norm();
  const Eigen::Vector2d dir = n > 1e-9 ? Eigen::Vector2d(d / n) : Eigen::Vector2d(own_sign(side), 0.0);
  return centre + radius * dir;
}

Eigen::Vector2d Repositioner::safe_spot(const std::vector<Spot>& all, std::size_t self,
                                        const Eigen::Vector2d& target,
                                        const std::function<bool(const Eigen::Vector2d&)>& obeys,
                                        const Eigen::Vector2d& ball) {
  // Candidates must obey the rule and stand inside the field; among those, a clear one (no other player's
  // circle, not on the ball) is taken at once, else the least crowded one seen.
  std::optional<Eigen::Vector2d> best;
  double best_clearance = -std::numeric_limits<double>::infinity();
  auto consider = [&](const Eigen::Vector2d& q) {
    if (!inside_field(q) || !obeys(q)) return false;
    const double c = clearance(all, self, q, ball);
    if (c >= 0.0) return true;
    if (c > best_clearance) {
      best_clearance = c;
      best = q;
    }
    return false;
  };
  if (consider(target)) return target;
  const double step = 2.0 * rules_.agent_radius;
  for (int k = 1; k < rules_.max_safe_reposition_attempts; ++k) {
    const double reach = step * (1.0 + kReachGrowthPerAttempt * k);
    const double angle = 2.0 * std::numbers::pi * uniform01();
    const double dist = reach * std::sqrt(uniform01());  // uniform over the disc's area
    const Eigen::Vector2d q = target + dist * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    if (consider(q)) return q;
  }
  if (best) return *best;
  // Nothing obeys the rule inside the field (a degenerate rules file): at least stay on the field.
  return {std::clamp(target.x(), -spec_.field.length / 2.0, spec_.field.length / 2.0),
          std::clamp(target.y(), -spec_.field.width / 2.0, spec_.field.width / 2.0)};
}

int Repositioner::enforce(sim::World& world, std::vector<Spot>& all, Side side, const Rule& rule,
                          const Target& target, double settle, const Eigen::Vector2d& ball) {
  int moved = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (side != Side::None && all[i].side != side) continue;
    if (!rule(all[i].at(all[i].xy), 0.0)) continue;
    const auto obeys = [&](const Eigen::Vector2d& q) { return !rule(all[i].at(q), settle); };
    const Eigen::Vector2d q = safe_spot(all, i, target(all[i].xy), obeys, ball);
    const double z = world.torso_pose(all[i].robot).translation().z();
    world.translate_robot(all[i].robot, Eigen::Vector3d(q.x(), q.y(), z));
    all[i].xy = q;
    moved_.push_back(all[i].robot);
    ++moved;
  }
  return moved;
}

int Repositioner::keep_in_own_half(sim::World& world, const std::vector<Player>& players) {
  if (rules_.start_any_field_position) return 0;
  auto all = spots(world, players);
  const Eigen::Vector2d ball = world.ball_position().head<2>();
  int moved = 0;
  for (const Side side : {Side::Left, Side::Right}) {
    const Rule rule = [=](const Footprint& f, double slack) {
      return reaches_other_half(side, f.min, f.max, slack);
    };
    const double x = own_sign(side) * rules_.kick_off_clear_x;
    const Target target = [=](const Eigen::Vector2d& xy) { return Eigen::Vector2d(x, xy.y()); };
    moved += enforce(world, all, side, rule, target, kSettleMargin, ball);
  }
  return moved;
}

int Repositioner::clear_for_kick_off(sim::World& world, const std::vector<Player>& players, Side kicking) {
  if (kicking != Side::Left && kicking != Side::Right) return 0;
  return clear_team_for_kick_off(world, players, opponent(kicking), false) +
         clear_team_for_kick_off(world, players, kicking, true);
}

int Repositioner::clear_team_for_kick_off(sim::World& world, const std::vector<Player>& players, Side team,
                                          bool team_kicks_off) {
  if (team != Side::Left && team != Side::Right) return 0;
  auto all = spots(world, players);
  const Eigen::Vector2d ball = world.ball_position().head<2>();
  const double circle = rules_.centre_circle_radius;
  const Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Rule rule;
  if (team_kicks_off) {
    // The kicking team may stand in the centre circle, also on the opponents' side of it, but only with all
    // four corners of its rectangle inside.
    rule = [=](const Footprint& f, double slack) {
      return reaches_other_half(team, f.min, f.max, slack) &&
             !(farthest_corner(centre, f.min, f.max, slack) < circle);
    };
  } else {
    rule = [=](const Footprint& f, double slack) {
      return reaches_other_half(team, f.min, f.max, slack) ||
             distance_to_rect(centre, f.min, f.max, slack) < circle;
    };
  }
  const double x = own_sign(team) * rules_.kick_off_clear_x;
  const Target target = [=](const Eigen::Vector2d& xy) { return Eigen::Vector2d(x, xy.y()); };
  return enforce(world, all, team, rule, target, kSettleMargin, ball);
}

int Repositioner::repel_for_kick(sim::World& world, const std::vector<Player>& players, Side taker,
                                 const Eigen::Vector3d& ball) {
  if (taker != Side::Left && taker != Side::Right) return 0;
  auto all = spots(world, players);
  const Eigen::Vector2d b = ball.head<2>();
  const double d = rules_.kick_repel_dist;
  const Rule rule = [=](const Footprint& f, double slack) { return (f.centre - b).norm() < d + slack; };
  const Target target = [&](const Eigen::Vector2d& xy) { return pushed_out(taker, b, d, xy); };
  return enforce(world, all, taker, rule, target, kOnCircle, b);
}

int Repositioner::clear_opponents(sim::World& world, const std::vector<Player>& players, Side taker,
                                  const Eigen::Vector3d& ball, bool goal_kick) {
  if (taker != Side::Left && taker != Side::Right) return 0;
  auto all = spots(world, players);
  const Eigen::Vector2d b = ball.head<2>();
  const Side opp = opponent(taker);
  const double move = rules_.free_kick_move_dist;
  if (goal_kick) {
    // The taker's penalty area, x from the goal line to the area's field-side edge.
    const double half_length = spec_.field.length / 2.0;
    const double edge_x = own_sign(taker) * (half_length - spec_.field.penalty_length);
    const Eigen::Vector2d area_min(std::min(edge_x, own_sign(taker) * half_length),
                                   -(spec_.field.penalty_width + spec_.field.goal_width) / 2.0);
    const Eigen::Vector2d area_max(std::max(edge_x, own_sign(taker) * half_length), -area_min.y());
    const Rule rule = [=](const Footprint& f, double slack) {
      return (f.max.array() + slack > area_min.array()).all() &&
             (f.min.array() - slack < area_max.array()).all();
    };
    const double x = edge_x + own_sign(opp) * move;
    const Target target = [=](const Eigen::Vector2d& xy) { return Eigen::Vector2d(x, xy.y()); };
    return enforce(world, all, opp, rule, target, kSettleMargin, b);
  }
  const double radius = rules_.free_kick_distance;
  const Rule rule = [=](const Footprint& f, double slack) {
    return distance_to_rect(b, f.min, f.max, slack) < radius;
  };
  const Target target = [&](const Eigen::Vector2d& xy) { return moved_back(opp, b, move, xy); };
  return enforce(world, all, opp, rule, target, kSettleMargin, b);
}

int Repositioner::clear_for_drop_ball(sim::World& world, const std::vector<Player>& players,
                                      const Eigen::Vector3d& ball) {
  auto all = spots(world, players);
  const Eigen::Vector2d b = ball.head<2>();
  const double radius = rules_.drop_ball_clear_radius;
  const double move = rules_.drop_ball_move_dist;
  const Rule rule = [=](const Footprint& f, double slack) {
    return distance_to_rect(b, f.min, f.max, slack) < radius;
  };
  int moved = 0;
  for (const Side side : {Side::Left, Side::Right}) {
    const Target target = [&](const Eigen::Vector2d& xy) { return moved_back(side, b, move, xy); };
    moved += enforce(world, all, side, rule, target, kSettleMargin, b);
  }
  return moved;
}

int Repositioner::keep_opponents_away(sim::World& world, const std::vector<Player>& players, Side passer,
                                      const Eigen::Vector3d& ball) {
  if (passer != Side::Left && passer != Side::Right) return 0;
  auto all = spots(world, players);
  const Eigen::Vector2d b = ball.head<2>();
  const Side opp = opponent(passer);
  const double d = rules_.pass_mode_min_opp_ball_dist;
  const Rule rule = [=](const Footprint& f, double slack) { return (f.centre - b).norm() < d + slack; };
  const Target target = [&](const Eigen::Vector2d& xy) { return pushed_out(opp, b, d, xy); };
  return enforce(world, all, opp, rule, target, kOnCircle, b);
}

}  // namespace kicklab::referee
