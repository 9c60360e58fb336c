// rcssserver3d's automatic foul referee (SoccerRuleAspect::AutomaticSimpleReferee and what it calls). The
// order of one cycle is rcssserver3d's: count states (CalculateDistanceArrays/ProcessAgentState), ball
// touches (UpdateTimesSinceLastBallTouch), charging, positional fouls per team (AnalyseFouls), touch groups
// per team, then the penalties per team (ClearPlayersAutomatic). rcssserver3d shuffles its players at each
// of these steps; here they are taken in the order given, so a run is reproducible without a generator.
#include "referee/fouls.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace kicklab::referee {
namespace {

using protocol::Side;

// RepositionOutsidePos' constants (hard-coded in soccerruleaspect.cpp, not naosoccersim.rb variables).
constexpr double kOutsideXPerUnum = 0.6;  // x = -+0.6 (7 - unum)
constexpr int kOutsideXUnum = 7;
constexpr double kOutsideYBeyondLine = 0.5;  // y = +-(width/2 + 0.5)
constexpr double kOutsideZ = 1.0;
// The lift while a foul is held: z = 1 + 0.01 * (cycles of the foul).
constexpr double kHoldBaseZ = 1.0;
constexpr double kHoldRisePerCycle = 0.01;
// ResetFoulCounterPlayer credits a reset player with 5 s of standing.
constexpr double kStandingCreditAfterReset = 5.0;

Eigen::Vector2d xy(const Eigen::Vector3d& v) { return {v.x(), v.y()}; }

// |angle of a - angle of b| in degrees, 0..180 (salt's gNormalizeRad then abs); a zero vector has angle 0.
double angle_between_deg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  double d = std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x());
  while (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
  while (d < -std::numbers::pi) d += 2.0 * std::numbers::pi;
  return std::abs(d) * 180.0 / std::numbers::pi;
}

// Union-find over player indices, for touch groups.
struct Groups {
  std::vector<std::size_t> parent;
  explicit Groups(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t{0}); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// SimpleOrder's rank of `unum` by `dist` (1 = nearest); of equal distances the lower number ranks farther.
int simple_rank(const std::map<int, double>& dist, int unum) {
  int rank = 1;
  const double d = dist.at(unum);
  for (const auto& [u, du] : dist) {
    if (u < unum && du < d) ++rank;
    if (u > unum && du <= d) ++rank;
  }
  return rank;
}

}  // namespace

Eigen::Vector3d reposition_outside_position(const sim::SimSpec& spec, const RefereeRules& /*rules*/,
                                            Side side, int unum, const Eigen::Vector3d& ball) {
  const double x = (side == Side::Right ? kOutsideXPerUnum : -kOutsideXPerUnum) * (kOutsideXUnum - unum);
  const double y = (spec.field.width / 2.0 + kOutsideYBeyondLine) * (ball.y() < 0.0 ? 1.0 : -1.0);
  return {x, y, kOutsideZ};
}

ChargingVerdict judge_charging(const RefereeRules& rules, const ChargingPair& pair) {
  std::array<double, 2> speed{}, ball_dist{}, to_ball_deg{}, to_opp_deg{};
  for (int i = 0; i < 2; ++i) {
    speed[i] = pair.velocity[i].norm();
    ball_dist[i] = (pair.ball - pair.position[i]).norm();
    to_ball_deg[i] = angle_between_deg(pair.velocity[i], pair.ball - pair.position[i]);
    to_opp_deg[i] = angle_between_deg(pair.velocity[i], pair.position[1 - i] - pair.position[i]);
  }
  ChargingVerdict v;
  v.charging = {true, true};
  if (ball_dist[0] < rules.charging_max_ball_rules_dist ||
      ball_dist[1] < rules.charging_max_ball_rules_dist) {
    // Near the ball a player that heads for the ball at least as much as for the opponent is playing the
    // ball.
    for (int i = 0; i < 2; ++i) {
      v.charging[i] = to_ball_deg[i] >= to_opp_deg[i] &&
                      to_ball_deg[i] >= rules.charging_min_ball_speed_angle_deg &&
                      speed[i] >= rules.charging_min_speed;
    }
    if (!v.charging[0] && !v.charging[1]) {
      // Both go for the ball: the one clearly farther from it charges, if it came in at a clearly different
      // angle (or the other stood still).
      const double delta_dist = std::abs(ball_dist[0] - ball_dist[1]);
      const double delta_ang = std::abs(to_opp_deg[0] - to_opp_deg[1]);
      if (delta_dist > rules.charging_min_delta_dist) {
        v.charging[0] = ball_dist[0] > ball_dist[1] &&
                        (delta_ang > rules.charging_min_delta_ang_deg || speed[1] < rules.charging_min_speed);
        v.charging[1] = ball_dist[1] > ball_dist[0] &&
                        (delta_ang > rules.charging_min_delta_ang_deg || speed[0] < rules.charging_min_speed);
      }
    }
  }
  for (int i = 0; i < 2; ++i) {
    // Speed towards the point halfway between the contact and the opponent's torso.
    Eigen::Vector2d to_collision = (pair.contact + pair.position[1 - i]) / 2.0 - pair.position[i];
    if (to_collision.norm() > 0.0) to_collision.normalize();
    const double collision_speed = pair.velocity[i].dot(to_collision);
    v.charging[i] = v.charging[i] && speed[i] >= rules.charging_min_speed &&
                    collision_speed >= rules.charging_min_collision_speed;
  }
  v.called_off = (v.charging[0] && v.charging[1]) ||
                 (pair.contact - pair.ball).norm() < rules.charging_min_coll_ball_dist;
  return v;
}

FoulReferee::FoulReferee(const sim::SimSpec& spec, const RefereeRules& rules) : spec_(spec), rules_(rules) {}

bool FoulReferee::penalised(Side side, int unum) const {
  const auto it = records_.find({static_cast<int>(side), unum});
  if (it == records_.end() || !it->second.foul) return false;
  const FoulType t = *it->second.foul;
  return t == FoulType::Incapable || t == FoulType::Charging || t == FoulType::Crowding ||
         (t == FoulType::IllegalDefence && rules_.illegal_defence_beam_penalty) ||
         (t == FoulType::Touching && rules_.touching_foul_beam_penalty);
}

FoulReferee::PlayerRecord FoulReferee::fresh_record() const {
  const double dt = spec_.physics.cycle;
  PlayerRecord r;
  r.standing = static_cast<int>(std::lround(kStandingCreditAfterReset / dt));
  r.since_ball_touch = static_cast<int>(std::lround(rules_.charging_immunity_time / dt));
  r.charging_time = static_cast<int>(std::lround(rules_.charging_collision_min_time / dt));
  r.since_moved = static_cast<int>(std::lround(rules_.charging_moved_exempt_time / dt));
  r.velocities.assign(static_cast<std::size_t>(std::max(rules_.charging_velocity_cycles, 1)),
                      Eigen::Vector2d::Zero());
  return r;
}

void FoulReferee::moved(Side side, int unum) {
  const auto it = records_.find({static_cast<int>(side), unum});
  if (it != records_.end()) it->second.since_moved = 0;
}

bool FoulReferee::enforceable(const PlayerRecord& r) const {
  // MaxFoulTime is 0 in rcssserver3d 0.7.3: a foul is enforced from the cycle it is called.
  return r.foul.has_value();
}

bool FoulReferee::in_own_area(Side team, const Eigen::Vector2d& p) const {
  const double half_length = spec_.field.length / 2.0;
  const double half_width = (spec_.field.penalty_width + spec_.field.goal_width) / 2.0;
  const double x = team == Side::Right ? -p.x() : p.x();
  return x >= -half_length && x <= -half_length + spec_.field.penalty_length && std::abs(p.y()) <= half_width;
}

// Just outside the own penalty area (its edge + agent_radius) by the shortest way that does not go into the
// goal: over the front line or over one of the side lines.
Eigen::Vector2d FoulReferee::outside_area(Side team, const Eigen::Vector2d& p) const {
  const double sign = team == Side::Right ? -1.0 : 1.0;  // mirror the right team onto the left
  const double x = sign * p.x();
  const double front = -spec_.field.length / 2.0 + spec_.field.penalty_length + rules_.agent_radius;
  const double side = (spec_.field.penalty_width + spec_.field.goal_width) / 2.0 + rules_.agent_radius;
  const double via_front = front - x;
  const double via_plus = side - p.y();
  const double via_minus = p.y() + side;
  if (via_front <= via_plus && via_front <= via_minus) return {sign * front, p.y()};
  if (via_plus <= via_minus) return {p.x(), side};
  return {p.x(), -side};
}

void FoulReferee::call(PlayerRecord& r, FoulType type) {
  r.foul = type;
  r.foul_time += 1;
  r.recorded = false;
}

void FoulReferee::count_states(sim::World& world, const std::vector<Player>& players) {
  const double dt = spec_.physics.cycle;
  const double field_y = spec_.field.width / 2.0 + rules_.fallen_side_margin;
  for (const auto& p : players) {
    auto [it, added] = records_.try_emplace(key(p), fresh_record());
    (void)added;
    PlayerRecord& r = it->second;
    const Eigen::Vector3d pos = world.torso_pose(p.robot).translation();
    r.prev_inside_area = r.inside_area;
    r.inside_area = in_own_area(p.side, xy(pos)) && !enforceable(r);
    // Off the field's sides (where the penalty puts players) nobody counts as fallen.
    const bool on_field = std::abs(pos.y()) < field_y;
    if (pos.z() < rules_.not_standing_height && on_field) {
      ++r.not_standing;
      r.standing = 0;
    }
    if (pos.z() < rules_.on_ground_height && on_field) ++r.ground;
    if (pos.z() >= rules_.not_standing_height) {
      ++r.standing;
      r.ground = 0;
    }
    if (r.standing > rules_.stand_reset_time / dt) r.not_standing = 0;
    ++r.since_ball_touch;
    ++r.charging_time;
    ++r.since_moved;
  }
}

std::vector<std::vector<std::size_t>> FoulReferee::touch_groups(const sim::World& world,
                                                                const std::vector<Player>& players) const {
  std::map<sim::RobotId, std::size_t> index;
  for (std::size_t i = 0; i < players.size(); ++i) index[players[i].robot] = i;
  Groups g(players.size());
  for (const auto& c : world.contacts()) {
    if (c.other != sim::ContactEvent::Other::Robot) continue;
    const auto a = index.find(c.robot);
    const auto b = index.find(c.other_robot);
    if (a != index.end() && b != index.end()) g.join(a->second, b->second);
  }
  std::vector<std::vector<std::size_t>> groups(players.size());
  for (std::size_t i = 0; i < players.size(); ++i) groups[g.find(i)].push_back(i);
  return groups;  // indexed by each group's smallest member; other entries empty
}

void FoulReferee::analyse_charging(const sim::World& world, const std::vector<Player>& players,
                                   const std::vector<std::vector<std::size_t>>& groups,
                                   const std::vector<std::size_t>& group_of) {
  if (!rules_.use_charging) return;
  const double dt = spec_.physics.cycle;
  const Eigen::Vector2d ball = xy(world.ball_position());
  const double area_front = -spec_.field.length / 2.0 + spec_.field.penalty_length;
  const double area_half_width = (spec_.field.penalty_width + spec_.field.goal_width) / 2.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& members = groups[g];
    if (members.size() != 2 || group_of[members[0]] != g) continue;
    std::array<std::size_t, 2> who{members[0], members[1]};
    if (players[who[0]].side == players[who[1]].side) continue;
    if (players[who[0]].side != Side::Left) std::swap(who[0], who[1]);  // rcssserver3d walks the left team
    std::array<PlayerRecord*, 2> rec{&records_.at(key(players[who[0]])), &records_.at(key(players[who[1]]))};

    ChargingPair pair;
    pair.ball = ball;
    std::array<bool, 2> goalie_in_area{false, false};
    for (int i = 0; i < 2; ++i) {
      const Player& p = players[who[i]];
      pair.position[i] = xy(world.torso_pose(p.robot).translation());
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (const auto& v : rec[i]->velocities) sum += v;
      pair.velocity[i] = sum / static_cast<double>(rec[i]->velocities.size());
      // A goalie counts as in its area also behind its goal line.
      const double x = p.side == Side::Right ? -pair.position[i].x() : pair.position[i].x();
      goalie_in_area[i] = p.unum == 1 && x <= area_front && std::abs(pair.position[i].y()) <= area_half_width;
    }
    const double moved_limit = rules_.charging_moved_exempt_time / dt;
    if (rec[0]->not_standing != 0 || rec[1]->not_standing != 0 || rec[0]->since_moved < moved_limit ||
        rec[1]->since_moved < moved_limit || enforceable(*rec[0]) || enforceable(*rec[1])) {
      continue;
    }
    // The contact point: halfway between the touching bodies of the one and of the other.
    std::array<Eigen::Vector2d, 2> body_sum{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
    std::array<int, 2> body_count{0, 0};
    for (const auto& c : world.contacts()) {
      if (c.other != sim::ContactEvent::Other::Robot) continue;
      for (int i = 0; i < 2; ++i) {
        if (c.robot == players[who[i]].robot && c.other_robot == players[who[1 - i]].robot) {
          body_sum[i] += xy(world.body_pose(c.robot, c.body).translation());
          ++body_count[i];
        }
      }
    }
    for (int i = 0; i < 2; ++i) {
      body_sum[i] = body_count[i] > 0 ? Eigen::Vector2d(body_sum[i] / body_count[i]) : pair.position[i];
    }
    pair.contact = (body_sum[0] + body_sum[1]) / 2.0;

    const ChargingVerdict verdict = judge_charging(rules_, pair);
    const double immunity = rules_.charging_immunity_time / dt;
    for (int i = 0; i < 2; ++i) {
      if (!verdict.charging[i]) continue;
      PlayerRecord& me = *rec[i];
      PlayerRecord& other = *rec[1 - i];
      // The victim inherits the charger's protection: a goalie charging in its own area, or a charger that
      // just played the ball, cannot make the other one the offender of the same contact.
      if (goalie_in_area[i]) {
        other.since_ball_touch = 0;
      } else if (me.since_ball_touch < immunity) {
        other.since_ball_touch = std::min(other.since_ball_touch, me.since_ball_touch);
      }
      other.charging_time = std::min(other.charging_time, me.charging_time);
    }
    std::array<bool, 2> charging = verdict.charging;
    if (verdict.called_off) charging = {false, false};
    for (int i = 0; i < 2; ++i) {
      PlayerRecord& me = *rec[i];
      if (charging[i] && !goalie_in_area[i] && me.charging_time >= rules_.charging_collision_min_time / dt &&
          me.since_ball_touch >= immunity) {
        call(me, FoulType::Charging);
      }
    }
    if (!charging[0] && !charging[1]) {
      rec[0]->charging_time = 0;
      rec[1]->charging_time = 0;
    }
  }
}

void FoulReferee::analyse_positions(Side team, const GameState& game, const std::vector<Player>& players,
                                    const sim::World& world) {
  const double dt = spec_.physics.cycle;
  const Eigen::Vector2d own_goal(team == Side::Right ? spec_.field.length / 2.0 : -spec_.field.length / 2.0,
                                 0.0);
  const Eigen::Vector2d ball = xy(world.ball_position());
  int inside = 0;
  // Distances of every player not under a foul to the ball and to the own goal (the goalie in its area
  // counts as 0 there), for crowding (2nd/3rd nearest the ball) and for "the one the goalie pushed out"
  // (rank max+1 by distance to the goal).
  std::map<int, double> ball_dist, goal_dist;
  double closest_opponent = 1000.0;  // rcssserver3d's "nobody" distance
  const PlayerRecord* goalie = nullptr;
  for (const auto& p : players) {
    const Eigen::Vector2d pos = xy(world.torso_pose(p.robot).translation());
    if (p.side != team) {
      closest_opponent = std::min(closest_opponent, (pos - ball).norm());
      continue;
    }
    const PlayerRecord& r = records_.at(key(p));
    if (p.unum == 1) goalie = &r;
    if (enforceable(r)) continue;
    if (r.inside_area) ++inside;
    ball_dist[p.unum] = (pos - ball).norm();
    goal_dist[p.unum] = p.unum == 1 && r.inside_area ? 0.0 : (pos - own_goal).norm();
  }
  const bool goalie_entered = goalie != nullptr && !goalie->prev_inside_area && goalie->inside_area;
  const int max_inside = rules_.max_players_inside_own_area;
  // At its own kick-off a team may crowd the ball.
  const PlayMode mode = game.play_mode();
  const bool check_crowding = !((mode == PlayMode::KickOffLeft && team == Side::Left) ||
                                (mode == PlayMode::KickOffRight && team == Side::Right));
  const bool opponent_at_ball = closest_opponent < rules_.min_opp_distance;

  for (const auto& p : players) {
    if (p.side != team) continue;
    PlayerRecord& r = records_.at(key(p));
    if (enforceable(r)) continue;
    const bool field_player = p.unum != 1;
    const bool crowd_check = check_crowding && field_player && opponent_at_ball;
    if (crowd_check && ball_dist.at(p.unum) <= rules_.min_3pl_distance + 0.01 &&
        simple_rank(ball_dist, p.unum) == 3) {
      call(r, FoulType::Crowding);
    } else if (crowd_check && ball_dist.at(p.unum) <= rules_.min_2pl_distance + 0.01 &&
               simple_rank(ball_dist, p.unum) == 2) {
      call(r, FoulType::Crowding);
    } else if (inside > max_inside && field_player && r.inside_area &&
               (!r.prev_inside_area ||
                (goalie_entered && simple_rank(goal_dist, p.unum) == max_inside + 1))) {
      call(r, FoulType::IllegalDefence);
      --inside;
    } else if (field_player && (r.ground > rules_.ground_max_time / dt ||
                                r.not_standing > rules_.not_standing_max_time / dt)) {
      call(r, FoulType::Incapable);
    } else if (!field_player && (r.ground > rules_.goalie_ground_max_time / dt ||
                                 r.not_standing > rules_.goalie_not_standing_max_time / dt)) {
      call(r, FoulType::Incapable);
    } else {
      r.foul_time = 0;
      r.foul.reset();
    }
  }
}

void FoulReferee::analyse_touch_groups(Side team, const std::vector<Player>& players, const sim::World& world,
                                       std::vector<std::vector<std::size_t>>& groups,
                                       const std::vector<std::size_t>& group_of) {
  const auto max_size = static_cast<std::size_t>(std::max(rules_.max_touch_group_size, 0));
  const auto erase = [](std::vector<std::size_t>& g, std::size_t i) { std::erase(g, i); };
  for (std::size_t i = 0; i < players.size(); ++i) {
    if (players[i].side != team) continue;
    auto& group = groups[group_of[i]];
    PlayerRecord& me = records_.at(key(players[i]));
    if (enforceable(me)) {
      erase(group, i);  // a player under a foul is no longer part of any group
      continue;
    }
    if (me.last_group_size != 1 || group.size() <= max_size) continue;
    // I was touching nobody last cycle and my joining makes the group too large.
    std::size_t mine = 0;
    std::optional<std::size_t> last_opponent, last_teammate;  // the last non-goalie of each team
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const std::size_t m : group) {
      centre += xy(world.torso_pose(players[m].robot).translation());
      if (enforceable(records_.at(key(players[m])))) continue;
      if (players[m].side == team) ++mine;
      if (players[m].unum != 1 || rules_.max_touch_group_size < 2) {
        (players[m].side == team ? last_teammate : last_opponent) = m;
      }
    }
    centre /= static_cast<double>(group.size());
    std::optional<std::size_t> offender;
    if (mine >= group.size() - mine) {
      // My team has the majority: I am the offender, or a teammate if I am the goalie (goalies are spared).
      offender = players[i].unum == 1 && rules_.max_touch_group_size > 1 ? last_teammate : std::optional(i);
    } else {
      offender = last_opponent;  // the other team has the majority: one of them goes
    }
    if (!offender) continue;
    PlayerRecord& r = records_.at(key(players[*offender]));
    call(r, FoulType::Touching);
    r.push_from = centre;
    erase(group, *offender);
  }
}

Eigen::Vector3d FoulReferee::safe_outside_spot(const sim::World& world, const std::vector<Player>& players,
                                               std::size_t self, Eigen::Vector3d spot,
                                               const std::vector<Eigen::Vector2d>& taken) const {
  // rcssserver3d's safe reposition, simplified: the spot, then spots stepped agent_radius along the side
  // line, alternately either way, until no other robot or spot of this cycle is within two agent radii.
  const double clearance = 2.0 * rules_.agent_radius;
  const auto free = [&](const Eigen::Vector2d& c) {
    for (std::size_t j = 0; j < players.size(); ++j) {
      if (j == self) continue;
      if ((xy(world.torso_pose(players[j].robot).translation()) - c).norm() < clearance) return false;
    }
    return std::none_of(taken.begin(), taken.end(),
                        [&](const Eigen::Vector2d& t) { return (t - c).norm() < clearance; });
  };
  const Eigen::Vector2d base = xy(spot);
  for (int attempt = 0; attempt <= rules_.max_safe_reposition_attempts; ++attempt) {
    const int k = (attempt + 1) / 2;
    const double dx = (attempt % 2 == 1 ? 1.0 : -1.0) * k * rules_.agent_radius;
    const Eigen::Vector2d c = base + Eigen::Vector2d(dx, 0.0);
    if (free(c)) {
      spot.x() = c.x();
      spot.y() = c.y();
      return spot;
    }
  }
  return spot;  // no free spot found: the plain one, as rcssserver3d falls back to it
}

void FoulReferee::reset_counters(PlayerRecord& r, const PlayerRecord& fresh) {
  r.ground = fresh.ground;
  r.not_standing = fresh.not_standing;
  r.standing = fresh.standing;
  r.inside_area = false;
  r.prev_inside_area = false;
  r.foul.reset();
  r.foul_time = 0;
  r.recorded = false;
  r.since_ball_touch = fresh.since_ball_touch;
  r.charging_time = fresh.charging_time;
}

void FoulReferee::enforce(Side team, const GameState& game, sim::World& world,
                          const std::vector<Player>& players, std::vector<Eigen::Vector2d>& taken) {
  const double dt = spec_.physics.cycle;
  for (std::size_t i = 0; i < players.size(); ++i) {
    const Player& p = players[i];
    if (p.side != team) continue;
    PlayerRecord& r = records_.at(key(p));
    if (!enforceable(r)) continue;
    if (!r.recorded) {
      fouls_.push_back(Foul{static_cast<int>(fouls_.size()) + 1, *r.foul, p.side, p.unum, game.time()});
      r.recorded = true;
    }
    Eigen::Vector3d pos = world.torso_pose(p.robot).translation();
    r.since_moved = 0;
    if (penalised(p.side, p.unum)) {
      if (r.foul_time <= rules_.foul_hold_time / dt) {
        // Held in the air where it is, a little higher every cycle (and out of every contact).
        ++r.foul_time;
        pos.z() = kHoldBaseZ + kHoldRisePerCycle * r.foul_time;
        world.translate_robot(p.robot, pos);
      } else {
        Eigen::Vector3d spot =
            reposition_outside_position(spec_, rules_, p.side, p.unum, world.ball_position());
        if (rules_.foul_hold_time > 0.0) spot.z() = rules_.agent_radius;
        spot = safe_outside_spot(world, players, i, spot, taken);
        taken.push_back(xy(spot));
        world.translate_robot(p.robot, spot);
        reset_counters(r, fresh_record());
      }
    } else if (*r.foul == FoulType::IllegalDefence) {
      const Eigen::Vector2d out = outside_area(p.side, xy(pos));
      world.translate_robot(p.robot, Eigen::Vector3d(out.x(), out.y(), pos.z()));
      r.foul.reset();
      r.foul_time = 0;
      r.inside_area = false;
    } else {
      // Touching: pushed touch_push_dist straight away from the group's centre (towards the own goal when
      // it stands on the centre).
      Eigen::Vector2d dir = xy(pos) - r.push_from;
      if (dir.norm() < 1e-9) dir = Eigen::Vector2d(p.side == Side::Right ? 1.0 : -1.0, 0.0);
      const Eigen::Vector2d to = xy(pos) + dir.normalized() * rules_.touch_push_dist;
      world.translate_robot(p.robot, Eigen::Vector3d(to.x(), to.y(), pos.z()));
      r.foul.reset();
      r.foul_time = 0;
    }
  }
}

void FoulReferee::update(const GameState& game, sim::World& world, const std::vector<Player>& players,
                         const std::vector<std::pair<Side, int>>& ball_touchers) {
  const double dt = spec_.physics.cycle;
  const double now = world.time();
  const PlayerRecord fresh = fresh_record();
  // The Referee does not call this while the game is paused; rcssserver3d resets every counter then
  // (ResetFoulCounter), so a gap in the calls does the same. The velocity history restarts from rest.
  if (last_world_time_ && now - *last_world_time_ > 1.5 * dt) {
    for (auto& [k, r] : records_) {
      reset_counters(r, fresh);
      r.velocities = fresh.velocities;
    }
  }
  last_world_time_ = now;
  // Players that left take their counters with them.
  std::erase_if(records_, [&](const auto& kv) {
    return std::none_of(players.begin(), players.end(), [&](const Player& p) { return key(p) == kv.first; });
  });

  count_states(world, players);
  for (const auto& [side, unum] : ball_touchers) {
    const auto it = records_.find({static_cast<int>(side), unum});
    if (it != records_.end()) it->second.since_ball_touch = 0;
  }

  auto groups = touch_groups(world, players);
  std::vector<std::size_t> group_of(players.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (const std::size_t m : groups[g]) group_of[m] = g;
  }
  analyse_charging(world, players, groups, group_of);
  analyse_positions(Side::Left, game, players, world);
  analyse_positions(Side::Right, game, players, world);
  analyse_touch_groups(Side::Left, players, world, groups, group_of);
  analyse_touch_groups(Side::Right, players, world, groups, group_of);

  std::vector<Eigen::Vector2d> taken;
  enforce(Side::Left, game, world, players, taken);
  enforce(Side::Right, game, world, players, taken);

  for (std::size_t i = 0; i < players.size(); ++i) {
    PlayerRecord& r = records_.at(key(players[i]));
    r.last_group_size = groups[group_of[i]].size();
    // Sampled after the penalties, as rcssserver3d samples at the end of its update.
    std::rotate(r.velocities.rbegin(), r.velocities.rbegin() + 1, r.velocities.rend());
    r.velocities.front() = xy(world.torso_velocity(players[i].robot));
  }
}

}  // namespace kicklab::referee
