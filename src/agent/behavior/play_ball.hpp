#pragma once
// The simplest soccer: every player dribbles the ball toward the opponent goal (the UT paper's "allball"
// positioning, section 6.3: each agent goes to the ball). What a team of kicklab agents plays in a game
// before team play (issue 10) decides roles: enough for the walk's game experiments of issue 9 (GoToTarget
// against Initial, Final against GoToTarget), where the teams differ only in their walk.
//
// Ready when the ball has been seen within ball_memory_s and the play mode lets us play it: PlayOn, or a
// set play of our own side (KickOff_Left for the left team, free kicks, kick-ins, corners, goal kicks). In
// the opponents' set plays, before kick-off and after a goal it is not ready: the basic player stands and
// scans for the ball.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "agent/behavior/behavior.hpp"
#include "agent/behavior/dribble.hpp"
#include "agent/core/parameters.hpp"

namespace kicklab::agent {

// Whether a team on `side` may play the ball in `play_mode` (rcssserver3d's play mode names).
bool may_play_ball(std::string_view play_mode, protocol::Side side);

class PlayBall : public Behavior {
 public:
  static constexpr std::string_view kName = "PlayBall";
  // The opponent goal's centre in the team frame (field 30 m long).
  static constexpr double kGoalX = 15.0;
  // Seconds since the ball was last seen (or heard) after which the player looks for it instead.
  static constexpr double kBallMemory = 4.0;

  PlayBall(const Parameters& params, std::vector<std::string> walk_sets);

  std::string_view name() const override { return kName; }
  bool is_ready(const BehaviorInput& in) const override;
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override;  // never finishes: false

 private:
  Dribble dribble_;
};

}  // namespace kicklab::agent
