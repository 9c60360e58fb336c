#pragma once
// rcssserver3d's automatic rules that follow the ball (rcssserver3d.md 6.4, 6.5): goals, ball out with its
// restart and placement, set pieces (1 s pause, then the ball held at its spot until touched), kick-off
// (PlayOn at the first touch) and the drop ball after 15 s without a touch. rcssserver3d runs these in
// GameControlServer::Update after the physics step; the server calls update() once per cycle at that point.
// Not yet here (later parts of issue 3): fouls (fallen players, illegal defence, touching, charging),
// player repositioning (ClearPlayersBeforeKickOff, repel/clear for set pieces), the kick-off scoring
// restriction, the kicker's double touch, pass mode.
#include <cstdint>
#include <optional>
#include <vector>

#include "protocol/side.hpp"
#include "referee/game_state.hpp"
#include "sim/spec.hpp"
#include "sim/world.hpp"

namespace kicklab::referee {

// rcssserver3d's rule times (naosoccersim.rb); field geometry and ball radius come from the SimSpec.
struct RefereeRules {
  double goal_pause = 3.0;       // RuleGoalPauseTime: Goal_X -> KickOff of the conceding team
  double kick_in_pause = 1.0;    // RuleKickInPauseTime: a set piece ignores the ball this long
  double touch_grace = 0.03;     // a touch must come later than mode start + pause + this to give PlayOn
  double drop_ball_time = 15.0;  // RuleDropBallTime: no touch this long in a kick-off / set piece
  double goal_kick_dist = 1.0;   // GoalKickDist: goal kick spot at |x| = length/2 - this
  double out_margin = 0.001;     // the ball is out when its centre is past line + radius + this
};

// Who touched the ball in the last step.
struct BallTouch {
  protocol::Side side = protocol::Side::None;
  int unum = 0;
};

class Referee {
 public:
  explicit Referee(const sim::SimSpec& spec, RefereeRules rules = {});

  // One cycle of rules after the physics step (and the clock). touches: the robots that touched the ball in
  // that step. May change the play mode and score and move the ball.
  void update(GameState& game, sim::World& world, const std::vector<BallTouch>& touches);

  // The last toucher (side None while nobody has touched the ball).
  const BallTouch& last_touch() const { return last_touch_; }
  // Ball touches seen so far (each robot-ball contact of a step counts once).
  std::uint64_t touch_count() const { return touch_count_; }
  // Seconds the current play mode has lasted, as the referee counts it (one cycle per update).
  double mode_time() const { return mode_time_; }

 private:
  void change(GameState& game, PlayMode m);
  void place_ball(sim::World& world, const Eigen::Vector3d& p);
  bool check_goal(GameState& game, sim::World& world, const Eigen::Vector3d& ball);
  bool check_out(GameState& game, sim::World& world, const Eigen::Vector3d& ball);
  void drop_ball(GameState& game, sim::World& world, const Eigen::Vector3d& ball);

  sim::SimSpec spec_;
  RefereeRules rules_;
  BallTouch last_touch_;
  std::uint64_t touch_count_ = 0;
  unsigned seen_changes_ = 0;  // GameState::play_mode_changes() at the last update
  bool seen_changes_valid_ = false;
  double mode_time_ = 0.0;
  bool touched_in_mode_ = false;  // a touch that counts (after a set piece's pause) since the mode began
  std::optional<Eigen::Vector3d> spot_;  // where a set piece holds the ball
  Eigen::Vector3d last_in_field_ = Eigen::Vector3d::Zero();
};

}  // namespace kicklab::referee
