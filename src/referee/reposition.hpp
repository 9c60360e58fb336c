#pragma once
// rcssserver3d's player moves around restarts (soccerruleaspect.cpp; rcssserver3d.md 6.3-6.5, 6.7): who is
// moved where before a kick-off, at a set piece, at a drop ball and in pass mode. Who breaks a rule is
// decided, as in rcssserver3d, on the player's bounding rectangle (SoccerBase::GetAgentBoundingRect: the
// ground-plane box around all its colliders: a standing Nao is about 0.26 m heel to toe by 0.29 m across,
// a fallen one longer), except the radial pushes (repel, pass mode), which use the torso centre. Every move
// goes through World::translate_robot, as rcssserver3d's SoccerBase::MoveAgent shifts the agent's bodies
// rigidly: x and y change, torso height and orientation (yaw, a fallen robot's lean) are kept, velocities
// are zeroed. Each move is a "safe reposition": the rule's target is kept when it is inside the field and
// clear of the other players (agent_radius circles around the torso centres must not overlap) and of the
// ball; otherwise up to max_safe_reposition_attempts candidates around it are sampled from the seeded
// generator, still obeying the rule and inside the field, and the first clear one wins (the least crowded
// one when none is clear). The Referee calls these; they do not change the play mode.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include "protocol/side.hpp"
#include "referee/player.hpp"
#include "referee/rules.hpp"
#include "sim/spec.hpp"
#include "sim/world.hpp"

namespace kicklab::referee {

class Repositioner {
 public:
  // Where a player stands on the ground plane: its torso centre and its bounding rectangle.
  struct Footprint {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    Eigen::Vector2d min = Eigen::Vector2d::Zero();
    Eigen::Vector2d max = Eigen::Vector2d::Zero();
  };
  // The rectangle around a robot's colliders (world axes), now.
  static Footprint footprint(const sim::World& world, sim::RobotId robot);

  Repositioner(const sim::SimSpec& spec, const RefereeRules& rules, std::uint64_t seed);

  // Every function returns the number of players it moved.

  // BeforeKickOff (6.3), every cycle: a player whose rectangle reaches into the other half is moved to
  // x = -+kick_off_clear_x (left team -, right team +), y kept, unless start_any_field_position.
  int keep_in_own_half(sim::World& world, const std::vector<Player>& players);

  // ClearPlayersBeforeKickOff (6.4), every cycle of KickOff_X: both teams, `kicking` is the side that kicks
  // off (the other team first, as rcssserver3d).
  int clear_for_kick_off(sim::World& world, const std::vector<Player>& players, protocol::Side kicking);
  // One team's half of it. team_kicks_off: its players reaching into the other half go to x = -+
  // kick_off_clear_x unless their rectangle is completely inside the centre circle. Otherwise: players
  // reaching into the other half or touching the centre circle go there.
  int clear_team_for_kick_off(sim::World& world, const std::vector<Player>& players, protocol::Side team,
                              bool team_kicks_off);

  // A set piece after its pause (6.5): RepelPlayersForKick, players of the taking side whose centre is
  // within kick_repel_dist of the ball are pushed out radially to kick_repel_dist, once per set piece (the
  // Referee calls it once).
  int repel_for_kick(sim::World& world, const std::vector<Player>& players, protocol::Side taker,
                     const Eigen::Vector3d& ball);
  // Every cycle of a set piece: opponents of `taker` whose rectangle is within free_kick_distance of the ball
  // are put at x = ball.x -+ free_kick_move_dist (towards their own goal, y kept; when that is off the
  // field, y = ball.y -+ free_kick_move_dist towards the field's long axis, x kept). For a goal kick,
  // instead (rcssserver3d's UpdateGoalKick clears only the area): opponents whose rectangle touches
  // the taker's penalty area go to free_kick_move_dist beyond the area's field-side edge, y kept.
  int clear_opponents(sim::World& world, const std::vector<Player>& players, protocol::Side taker,
                      const Eigen::Vector3d& ball, bool goal_kick);
  // Drop ball (6.5): players of both teams whose rectangle is within drop_ball_clear_radius of the ball are
  // moved drop_ball_move_dist back, as clear_opponents does for one team.
  int clear_for_drop_ball(sim::World& world, const std::vector<Player>& players, const Eigen::Vector3d& ball);
  // Pass mode (6.7), every cycle: opponents of `passer` whose centre is closer than
  // pass_mode_min_opp_ball_dist to the ball are pushed out radially to that distance.
  int keep_opponents_away(sim::World& world, const std::vector<Player>& players, protocol::Side passer,
                          const Eigen::Vector3d& ball);

  // The robots moved since the last call, in move order (the foul referee exempts them from charging).
  std::vector<sim::RobotId> take_moved() { return std::exchange(moved_, {}); }

 private:
  // The players as this call has left them so far (moves update them). A move translates the robot, so
  // the rectangle keeps its offsets from the torso centre.
  struct Spot {
    sim::RobotId robot = 0;
    protocol::Side side = protocol::Side::None;
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    Eigen::Vector2d to_min = Eigen::Vector2d::Zero();  // rectangle corners minus xy
    Eigen::Vector2d to_max = Eigen::Vector2d::Zero();
    Footprint at(const Eigen::Vector2d& p) const { return {p, p + to_min, p + to_max}; }
  };
  // rule(footprint, slack): true while a player standing there breaks the rule, its rectangle (or, for the
  // radial rules, its centre's distance) widened by slack. A moved player must obey with a margin, so that
  // a standing robot's sway does not make it break the rule again in the next cycle.
  using Rule = std::function<bool(const Footprint&, double slack)>;
  // target(xy): where the rule puts a player that stands at xy.
  using Target = std::function<Eigen::Vector2d(const Eigen::Vector2d&)>;

  std::vector<Spot> spots(const sim::World& world, const std::vector<Player>& players) const;
  // Moves every player of `side` (None: both teams) that breaks `rule` to a safe spot near target(xy).
  // settle: the slack the new spot must obey the rule with.
  int enforce(sim::World& world, std::vector<Spot>& all, protocol::Side side, const Rule& rule,
              const Target& target, double settle, const Eigen::Vector2d& ball);
  // The safe reposition of all[self] near `target`.
  Eigen::Vector2d safe_spot(const std::vector<Spot>& all, std::size_t self, const Eigen::Vector2d& target,
                            const std::function<bool(const Eigen::Vector2d&)>& obeys,
                            const Eigen::Vector2d& ball);
  // How far xy is from touching another player's circle or the ball (negative: overlapping).
  double clearance(const std::vector<Spot>& all, std::size_t self, const Eigen::Vector2d& xy,
                   const Eigen::Vector2d& ball) const;
  bool inside_field(const Eigen::Vector2d& xy) const;
  // x = centre.x -+ move (towards `side`'s own goal), y kept; off the field: y towards the long axis.
  Eigen::Vector2d moved_back(protocol::Side side, const Eigen::Vector2d& centre, double move,
                             const Eigen::Vector2d& xy) const;
  // Radially out of the circle (centre, radius); from the centre itself, towards `side`'s own goal.
  Eigen::Vector2d pushed_out(protocol::Side side, const Eigen::Vector2d& centre, double radius,
                             const Eigen::Vector2d& xy) const;
  double uniform01();  // [0, 1) from rng_, the same on every standard library

  sim::SimSpec spec_;
  RefereeRules rules_;
  std::mt19937_64 rng_;
  std::vector<sim::RobotId> moved_;
};

}  // namespace kicklab::referee
