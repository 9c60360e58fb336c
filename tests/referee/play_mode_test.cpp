#include "referee/play_mode.hpp"

#include <gtest/gtest.h>

using namespace kicklab::referee;

TEST(PlayMode, NamesAndIndicesAreRcssserver3ds) {
  // Indices are what the monitor receives (rcssserver3d.md 6.1).
  EXPECT_EQ(play_mode_name(PlayMode::BeforeKickOff), "BeforeKickOff");
  EXPECT_EQ(static_cast<int>(PlayMode::PlayOn), 3);
  EXPECT_EQ(static_cast<int>(PlayMode::GameOver), 12);
  EXPECT_EQ(static_cast<int>(PlayMode::GoalLeft), 13);
  EXPECT_EQ(static_cast<int>(PlayMode::PassRight), 20);
  EXPECT_EQ(play_mode_name(PlayMode::CornerKickLeft), "corner_kick_left");
  for (std::size_t i = 0; i < kPlayModeCount; ++i) {
    auto m = static_cast<PlayMode>(i);
    ASSERT_EQ(parse_play_mode(play_mode_name(m)), m);
  }
  EXPECT_FALSE(parse_play_mode("playon").has_value());
}

TEST(PlayMode, BeamOnlyBeforeKickOffAndAfterGoals) {
  int allowed = 0;
  for (std::size_t i = 0; i < kPlayModeCount; ++i) allowed += beam_allowed(static_cast<PlayMode>(i)) ? 1 : 0;
  EXPECT_EQ(allowed, 3);
  EXPECT_TRUE(beam_allowed(PlayMode::GoalRight));
  EXPECT_FALSE(beam_allowed(PlayMode::PlayOn));
  EXPECT_TRUE(clock_stopped(PlayMode::GameOver));
  EXPECT_FALSE(clock_stopped(PlayMode::KickOffLeft));
}
