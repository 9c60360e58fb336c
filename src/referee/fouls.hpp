#pragma once
// rcssserver3d's automatic foul referee (soccerruleaspect.cpp; rcssserver3d.md 6.7): fallen ("incapable")
// players, illegal defence (too many players in the own penalty area), touching groups and charging, with
// the penalties rcssserver3d applies (lifted for foul_hold_time, then beamed to RepositionOutsidePos; or
// moved out of the area / pushed from the group). Counters are per player and per cycle. Every foul is
// recorded once, in the cycle it is called (the monitor sends them as (foul <index> <type> <team 1|2>
// <unum>)); the older soccerruleaspect.cpp appends the same foul again in every cycle of its hold.
// Crowding is here but off with rcssserver3d 0.7.3's values (all its distances 0). Self-collision freezes
// joints rather than moving players and is not here.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "protocol/side.hpp"
#include "referee/game_state.hpp"
#include "referee/player.hpp"
#include "referee/rules.hpp"
#include "sim/spec.hpp"
#include "sim/world.hpp"

namespace kicklab::referee {

// rcssserver3d's TFoulType indices (what the monitor's foul predicate carries).
enum class FoulType : int {
  Crowding = 0,
  Touching = 1,
  IllegalDefence = 2,
  IllegalAttack = 3,
  Incapable = 4,
  KickOff = 5,
  Charging = 6,
  SelfCollision = 7,
};

struct Foul {
  int index = 0;  // 1, 2, ... in the order they were called
  FoulType type = FoulType::Incapable;
  protocol::Side side = protocol::Side::None;  // the offender's side
  int unum = 0;
  double game_time = 0.0;
};

// RepositionOutsidePos (6.7): x = -+0.6 (7 - unum) (left -, right +), y = (width/2 + 0.5) on the side away
// from the ball (ball y < 0 -> +, else -), z = 1.0: what the trainer's (repos ...) gives (7.3 measured
// (3.6, -10.5, 1.0) for right 1 with the ball at the centre). The foul penalty beams to this spot with
// z = agent_radius instead (rcssserver3d does so whenever FoulHoldTime > 0).
Eigen::Vector3d reposition_outside_position(const sim::SimSpec& spec, const RefereeRules& rules,
                                            protocol::Side side, int unum, const Eigen::Vector3d& ball);

// One opponent pair in contact as the charging rule sees it (AnalyseChargingFouls): torso positions and
// velocities averaged over charging_velocity_cycles, in the field plane, the contact point and the ball.
struct ChargingPair {
  std::array<Eigen::Vector2d, 2> position{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<Eigen::Vector2d, 2> velocity{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  Eigen::Vector2d contact = Eigen::Vector2d::Zero();
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();
};

struct ChargingVerdict {
  std::array<bool, 2> charging{false, false};  // who ran into whom (speed, angles, collision speed)
  bool called_off = false;  // both charge, or the contact is within charging_min_coll_ball_dist of the ball
};

// The geometric part of rcssserver3d's charging rule: near the ball (either player within
// charging_max_ball_rules_dist) a player charges only if it is not heading for the ball more than for the
// opponent; far from it every fast player may charge; then each needs speed >= charging_min_speed and a
// speed towards the contact >= charging_min_collision_speed. Timing, immunity and the goalie are not here.
ChargingVerdict judge_charging(const RefereeRules& rules, const ChargingPair& pair);

class FoulReferee {
 public:
  FoulReferee(const sim::SimSpec& spec, const RefereeRules& rules);

  // One cycle, after the physics step, whenever the game is not paused (not BeforeKickOff, Goal_X,
  // GameOver: the Referee does not call it then). `ball_touchers` are the players that touched the ball in
  // the last step (for charging's immunity). Fouls called in this cycle are appended to fouls().
  void update(const GameState& game, sim::World& world, const std::vector<Player>& players,
              const std::vector<std::pair<protocol::Side, int>>& ball_touchers);

  const std::vector<Foul>& fouls() const { return fouls_; }
  // True while the player is being held after a foul (lifted, waiting to be beamed out).
  bool penalised(protocol::Side side, int unum) const;
  // The Referee moved this player (a restart's repositioning): like rcssserver3d's MoveAgent, that exempts it
  // from charging for charging_moved_exempt_time. The foul referee's own moves count by themselves.
  void moved(protocol::Side side, int unum);

 private:
  // rcssserver3d's per-player counters (playerGround, playerNotStanding, ... in soccerruleaspect.cpp), in
  // cycles. A fresh record is what ResetFoulCounterPlayer leaves.
  struct PlayerRecord {
    int ground = 0;            // cycles below on_ground_height since the torso was last at standing height
    int not_standing = 0;      // cycles below not_standing_height, reset after standing stand_reset_time
    int standing = 0;          // consecutive cycles at or above not_standing_height
    bool inside_area = false;  // in the own penalty area this cycle (players under a foul do not count)
    bool prev_inside_area = false;
    std::optional<FoulType> foul;  // the foul being enforced
    int foul_time = 0;             // cycles of the enforced foul: 1 when called, then counts the hold
    bool recorded = false;         // the foul is in fouls_
    Eigen::Vector2d push_from = Eigen::Vector2d::Zero();  // touching: the group centre it is pushed from
    int since_ball_touch = 0;                 // cycles since it touched the ball (charging immunity)
    int charging_time = 0;                    // cycles since a contact of it was judged no charge
    int since_moved = 0;                      // cycles since this referee moved it
    std::vector<Eigen::Vector2d> velocities;  // torso velocity of the last cycles, newest first
    std::size_t last_group_size = 1;          // its touch group's size last cycle
  };
  using Key = std::pair<int, int>;  // (side, unum)
  static Key key(const Player& p) { return {static_cast<int>(p.side), p.unum}; }

  PlayerRecord fresh_record() const;
  // What ResetFoulCounterPlayer clears: the foul counters, not the velocity history, the touch group or the
  // time since the last move.
  static void reset_counters(PlayerRecord& r, const PlayerRecord& fresh);
  bool enforceable(const PlayerRecord& r) const;
  void count_states(sim::World& world, const std::vector<Player>& players);
  std::vector<std::vector<std::size_t>> touch_groups(const sim::World& world,
                                                     const std::vector<Player>& players) const;
  void analyse_charging(const sim::World& world, const std::vector<Player>& players,
                        const std::vector<std::vector<std::size_t>>& groups,
                        const std::vector<std::size_t>& group_of);
  void analyse_positions(protocol::Side team, const GameState& game, const std::vector<Player>& players,
                         const sim::World& world);
  void analyse_touch_groups(protocol::Side team, const std::vector<Player>& players, const sim::World& world,
                            std::vector<std::vector<std::size_t>>& groups,
                            const std::vector<std::size_t>& group_of);
  void enforce(protocol::Side team, const GameState& game, sim::World& world,
               const std::vector<Player>& players, std::vector<Eigen::Vector2d>& taken);
  Eigen::Vector3d safe_outside_spot(const sim::World& world, const std::vector<Player>& players,
                                    std::size_t self, Eigen::Vector3d spot,
                                    const std::vector<Eigen::Vector2d>& taken) const;
  Eigen::Vector2d outside_area(protocol::Side team, const Eigen::Vector2d& p) const;
  bool in_own_area(protocol::Side team, const Eigen::Vector2d& p) const;
  void call(PlayerRecord& r, FoulType type);

  sim::SimSpec spec_;
  RefereeRules rules_;
  std::vector<Foul> fouls_;
  std::map<Key, PlayerRecord> records_;
  std::optional<double> last_world_time_;  // world time of the last update (a gap = the game was paused)
};

}  // namespace kicklab::referee
