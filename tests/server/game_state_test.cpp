// The minimal game state (referee/game_state.hpp) and the placement rules (server/placement.hpp).
#include "referee/game_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "referee/fouls.hpp"
#include "server/placement.hpp"
#include "sim/spec.hpp"

using namespace kicklab;
using protocol::Side;
using referee::PlayMode;

TEST(GameState, ClockRunsExceptBeforeKickOffAndGameOverAndHalvesEnd) {
  referee::GameState g(referee::GameRules{1.0, false});
  g.advance(0.02);
  EXPECT_EQ(g.time(), 0.0);
  g.set_play_mode(PlayMode::PlayOn);
  for (int k = 0; k < 49; ++k) g.advance(0.02);
  EXPECT_NEAR(g.time(), 0.98, 1e-9);
  EXPECT_EQ(g.half(), 1);
  g.advance(0.02);  // t = 1.0: end of the first half
  EXPECT_EQ(g.half(), 2);
  EXPECT_EQ(g.play_mode(), PlayMode::BeforeKickOff);
  g.advance(0.02);
  EXPECT_NEAR(g.time(), 1.0, 1e-9);
  g.set_play_mode(PlayMode::KickOffRight);
  for (int k = 0; k < 50; ++k) g.advance(0.02);
  EXPECT_EQ(g.play_mode(), PlayMode::GameOver);
  const double end = g.time();
  g.advance(0.02);
  EXPECT_EQ(g.time(), end);
  g.set_time(-3);
  EXPECT_EQ(g.time(), 0.0);
}

TEST(GameState, FirstTeamLeftSecondRightThirdRefused) {
  referee::GameState g;
  EXPECT_EQ(g.join_team("A"), Side::Left);
  EXPECT_EQ(g.join_team("A"), Side::Left);
  EXPECT_EQ(g.join_team("B"), Side::Right);
  EXPECT_FALSE(g.join_team("C").has_value());
  EXPECT_FALSE(g.join_team("").has_value());
  EXPECT_EQ(g.side_of("B"), Side::Right);
  g.set_score(Side::Right, 3);
  EXPECT_EQ(g.score(Side::Right), 3);
  EXPECT_EQ(g.score(Side::Left), 0);
}

TEST(Placement, BeamNoiseStaysInItsBoundsAndClampsInTheTeamFrame) {
  sim::SimSpec spec;  // rcssserver3d's defaults
  std::mt19937_64 rng(1);
  double max_dx = 0, max_rot = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto p = server::beam_placement({-4.0, 2.0, 0.0}, Side::Left, spec, true, rng);
    max_dx = std::max(max_dx, std::abs(p.torso.x() + 4.0));
    max_rot = std::max(max_rot, std::abs(p.yaw * 180 / 3.141592653589793 + 90.0));
    ASSERT_LE(std::abs(p.torso.y() - 2.0), 0.05);
    ASSERT_DOUBLE_EQ(p.torso.z(), 0.4);
  }
  EXPECT_GT(max_dx, 0.045);
  EXPECT_LE(max_dx, 0.05);
  EXPECT_GT(max_rot, 9.5);
  EXPECT_LE(max_rot, 10.0);
  // Right team: (5, 12) is clamped to (0, 10) in its own frame, then mirrored to (0, -10).
  const auto r = server::beam_placement({5.0, 12.0, 0.0}, Side::Right, spec, false, rng);
  EXPECT_DOUBLE_EQ(r.torso.x(), 0.0);
  EXPECT_DOUBLE_EQ(r.torso.y(), -10.0);
}

TEST(Placement, InitPositionsWalkDownTheSideLineAndWrap) {
  sim::SimSpec spec;
  const auto first = server::init_placement(Side::Left, 0, spec);
  EXPECT_DOUBLE_EQ(first.torso.x(), -14.2);
  EXPECT_DOUBLE_EQ(first.torso.y(), 9.2);
  double lowest = 10;
  for (int k = 0; k < 22; ++k) {
    const auto p = server::init_placement(Side::Right, k, spec);
    EXPECT_GT(p.torso.x(), 0.0);
    EXPECT_LE(std::abs(p.torso.x()), 15.0);
    EXPECT_GE(p.torso.y(), -9.2 - 1e-9);
    lowest = std::min(lowest, p.torso.y());
  }
  EXPECT_LT(lowest, -8.0);
  // RepositionOutsidePos: the (repos) trainer command and the foul penalties (measured (3.6, -10.5, 1.0)).
  const Eigen::Vector3d out =
      referee::reposition_outside_position(spec, referee::RefereeRules{}, Side::Left, 2, {0.0, 3.0, 0.042});
  EXPECT_DOUBLE_EQ(out.x(), -3.0);
  EXPECT_DOUBLE_EQ(out.y(), -10.5);
}
