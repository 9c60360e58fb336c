#pragma once
// rcssserver3d's automatic referee (soccerruleaspect.cpp; rcssserver3d.md 6.3-6.7), run once per cycle after
// the physics step, where rcssserver3d's GameControlServer::Update runs it:
//   - the ball rules: goals (with the exceptions for goals straight from a kick-off, an indirect kick, a
//     direct own goal from a set piece, and during a pass mode's score wait), ball out with its restart and
//     placement, set pieces (1 s pause, then the ball held at its spot until touched), kick-off (PlayOn at
//     the first touch), the taker's double touch (an indirect free kick for the other team), the drop ball
//     after 15 s without a touch, and pass mode;
//   - the player moves around restarts (reposition.hpp);
//   - the fouls while the game runs (fouls.hpp), self-collisions with their joint freezes included
//     (self_collision.hpp).
// The Referee owns the rule state; GameState holds what everyone may read (mode, clock, score, teams).
#include <cstdint>
#include <optional>
#include <vector>

#include "protocol/side.hpp"
#include "referee/fouls.hpp"
#include "referee/game_state.hpp"
#include "referee/player.hpp"
#include "referee/reposition.hpp"
#include "referee/rules.hpp"
#include "referee/self_collision.hpp"
#include "sim/spec.hpp"
#include "sim/world.hpp"

namespace kicklab::referee {

// A player that touched the ball in the last step.
struct BallTouch {
  protocol::Side side = protocol::Side::None;
  int unum = 0;
};

struct GoalRecord {
  double game_time = 0.0;
  int half = 1;
  protocol::Side team = protocol::Side::None;  // credited with the goal
  int unum = 0;          // the credited team's last player to touch the ball (0: none did)
  bool own_goal = false;  // the last touch was by the other team
};

class Referee {
 public:
  explicit Referee(const sim::SimSpec& spec, RefereeRules rules = {}, std::uint64_t seed = 0);

  // One cycle of rules after the physics step (and the clock). players: every player with a robot that has
  // passed init; touches: the players whose robot touched the ball in that step. May change the play mode
  // and score and move the ball and players.
  void update(GameState& game, sim::World& world, const std::vector<Player>& players,
              const std::vector<BallTouch>& touches);

  // The trainer's (dropBall): the ball stays, out of the penalty areas and inside the side lines, players
  // within 2 m are moved back, then PlayOn (6.5).
  void drop_ball(GameState& game, sim::World& world, const std::vector<Player>& players);
  // An agent's (pass) effector in PlayOn (6.7): pass_<side> when the player is within max_ball_dist of a
  // (nearly) still ball, no opponent is within min_opp_ball_dist, and the team's last pass mode ended at
  // least retry_wait ago. Returns whether pass mode started.
  bool request_pass(GameState& game, const sim::World& world, const std::vector<Player>& players,
                    protocol::Side side, int unum);

  const RefereeRules& rules() const { return rules_; }
  // The last toucher (side None while nobody has touched the ball).
  const BallTouch& last_touch() const { return last_touch_; }
  // Ball touches seen so far (each robot-ball contact of a step counts once).
  std::uint64_t touch_count() const { return touch_count_; }
  // Seconds the current play mode has lasted, as the referee counts it (one cycle per update).
  double mode_time() const { return mode_time_; }
  const std::vector<GoalRecord>& goals() const { return goals_; }
  // Every foul called (FoulReferee's and self-collisions), in call order, indexed 1, 2, ... across both.
  const std::vector<Foul>& fouls() const { return all_fouls_; }
  const FoulReferee& foul_referee() const { return fouls_; }
  const SelfCollisionReferee& self_collision_referee() const { return self_collisions_; }
  // Whether a self-collision holds the player's joint (index into its model's joints) at 0 rad/s now; the
  // server drops the effector commands of frozen joints.
  bool joint_frozen(protocol::Side side, int unum, std::size_t joint) const;
  std::vector<std::size_t> frozen_joints(protocol::Side side, int unum) const;
  // Seconds left in which `side` cannot score after its pass mode (nullopt when no wait is running).
  std::optional<double> pass_score_wait(protocol::Side side) const;

 private:
  struct KickTaken {  // SetKickTakenValues: the kick that ended a kick-off or set piece
    protocol::Side side = protocol::Side::None;
    int unum = 0;
    double time = 0.0;
    bool indirect = false;
  };
  struct PassWait {  // after a pass mode: the team may not score until two teammates touched the ball
    double until = 0.0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    std::vector<int> touchers;  // distinct teammates that touched after the ball left the circle
    bool left_circle = false;
  };

  void change(GameState& game, PlayMode m);
  void collect_fouls();  // appends the foul referees' new fouls to all_fouls_
  void place_ball(sim::World& world, const Eigen::Vector3d& p);
  void note_touches(const sim::World& world, const std::vector<BallTouch>& touches);
  bool check_taker_double_touch(GameState& game);
  bool check_goal(GameState& game, sim::World& world, const Eigen::Vector3d& ball);
  bool check_out(GameState& game, sim::World& world, const Eigen::Vector3d& ball);
  void award_goal_kick(GameState& game, sim::World& world, protocol::Side team);
  void award_corner_kick(GameState& game, sim::World& world, protocol::Side team, double ball_y);
  void drop_ball_at(GameState& game, sim::World& world, const std::vector<Player>& players, Eigen::Vector3d p);
  void update_set_piece(GameState& game, sim::World& world, const std::vector<Player>& players, PlayMode mode,
                        const Eigen::Vector3d& ball);
  Eigen::Vector3d out_of_penalty_areas(Eigen::Vector3d p) const;
  bool in_penalty_area(const Eigen::Vector3d& p, protocol::Side owner) const;

  sim::SimSpec spec_;
  RefereeRules rules_;
  Repositioner repositioner_;
  FoulReferee fouls_;
  SelfCollisionReferee self_collisions_;
  std::vector<Foul> all_fouls_;       // fouls_'s and self_collisions_'s, renumbered in call order
  std::size_t foul_fouls_seen_ = 0;   // fouls_.fouls() already in all_fouls_
  std::size_t self_fouls_seen_ = 0;   // self_collisions_.fouls() already in all_fouls_
  double now_ = 0.0;  // seconds of referee updates (the game clock stops in some modes; this does not)
  BallTouch last_touch_;
  double last_touch_time_ = -1.0;
  std::uint64_t touch_count_ = 0;
  unsigned seen_changes_ = 0;  // GameState::play_mode_changes() at the last update
  bool seen_changes_valid_ = false;
  double mode_time_ = 0.0;
  bool touched_in_mode_ = false;  // a touch that counts (after a set piece's pause) since the mode began
  bool repel_pending_ = false;    // RepelPlayersForKick still to do for this set piece
  std::optional<Eigen::Vector3d> spot_;  // where a set piece holds the ball
  Eigen::Vector3d last_in_field_ = Eigen::Vector3d::Zero();
  std::optional<KickTaken> kick_taken_;     // the taker's double touch is checked while set
  std::optional<KickTaken> kick_off_taker_;  // the kick-off team may not score while set
  std::size_t connected_players_ = 0;
  double pass_mode_end_[2] = {-1e9, -1e9};   // when each team's last pass mode ended (now_)
  std::optional<PassWait> pass_wait_[2];
  std::vector<GoalRecord> goals_;
};

}  // namespace kicklab::referee
