// PlayBall's rule of when a team may play the ball: in PlayOn and its own set plays (rcssserver3d's mode
// names end in the side they are for, in either case), never in the opponents', before kick-off, after a
// goal or at the end.
#include <gtest/gtest.h>

#include "agent/behavior/play_ball.hpp"

namespace kicklab::agent {
namespace {

using protocol::Side;

TEST(PlayBall, PlaysInPlayOnAndItsOwnSetPlaysOnly) {
  for (const Side side : {Side::Left, Side::Right}) EXPECT_TRUE(may_play_ball("PlayOn", side));
  EXPECT_TRUE(may_play_ball("KickOff_Left", Side::Left));
  EXPECT_FALSE(may_play_ball("KickOff_Left", Side::Right));
  EXPECT_TRUE(may_play_ball("KickOff_Right", Side::Right));
  EXPECT_TRUE(may_play_ball("free_kick_right", Side::Right));
  EXPECT_FALSE(may_play_ball("free_kick_right", Side::Left));
  EXPECT_TRUE(may_play_ball("corner_kick_left", Side::Left));
  EXPECT_TRUE(may_play_ball("KickIn_Left", Side::Left));
  EXPECT_TRUE(may_play_ball("goal_kick_right", Side::Right));
  EXPECT_FALSE(may_play_ball("goal_kick_right", Side::Left));
  for (const char* mode : {"BeforeKickOff", "GameOver", "Goal_Left", "Goal_Right", "offside_left", "left", ""}) {
    EXPECT_FALSE(may_play_ball(mode, Side::Left)) << mode;
  }
  EXPECT_FALSE(may_play_ball("KickOff_Left", Side::None));
  EXPECT_FALSE(may_play_ball("KickOffLeft", Side::Left));
}

}  // namespace
}  // namespace kicklab::agent
