// The automatic referee (referee/referee.hpp) in the running simulator: every scene is set up through the
// trainer interface with two standing scripted robots (Left "A" 1 at (-3, 0), Right "B" 1 at (3, 0)), and
// the play mode, score and ball placement that follow are checked against rcssserver3d.md 6.2, 6.4, 6.5.
#include "referee/referee.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"

using namespace kicklab;
using protocol::Side;
using referee::PlayMode;

namespace {

constexpr double kR = 0.042;  // ball radius

server::SimulationOptions options() {
  server::SimulationOptions o;
  o.seed = 11;
  o.noise = false;
  return o;
}

class RefereeScene : public ::testing::Test {
 protected:
  void SetUp() override {
    add("A", 1);
    add("B", 1);
    run(8);  // scene, init, beam, and a few cycles to stand
    ASSERT_TRUE(sim.find_agent(Side::Left, 1).has_value());
    ASSERT_TRUE(sim.find_agent(Side::Right, 1).has_value());
  }

  void add(const std::string& team, int unum) {
    server::ScriptedAgentConfig c;
    c.team = team;
    c.unum = unum;
    c.beam_x = -3.0;
    sim.connect_inprocess(std::make_unique<server::ScriptedAgent>(server::with_effectors(c)));
  }
  void run(int n) {
    for (int k = 0; k < n; ++k) sim.cycle();
  }
  // Cycles until the play mode leaves `from` (at most max); returns how many ran.
  int run_while(PlayMode from, int max) {
    for (int k = 1; k <= max; ++k) {
      sim.cycle();
      if (mode() != from) return k;
    }
    return max + 1;
  }
  void trainer(const std::string& m) { sim.receive_trainer(m); }
  void ball_to(double x, double y, double z, double vx = 0, double vy = 0, double vz = 0) {
    trainer(fmt::format("(ball (pos {} {} {})(vel {} {} {}))", x, y, z, vx, vy, vz));
  }
  PlayMode mode() const { return sim.game_state().play_mode(); }
  Eigen::Vector3d ball() const { return sim.world().ball_position(); }
  // Puts the ball on the robot's feet, sweeping along its torso's x, until the referee records a touch.
  bool touch(Side side) {
    const auto id = sim.find_agent(side, 1);
    const auto robot = sim.agent(*id)->robot;
    const std::uint64_t before = sim.referee().touch_count();
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector3d t = sim.world().torso_pose(*robot).translation();
      ball_to(t.x() + 0.1 - 0.01 * k, t.y() + 0.055, kR);
      sim.cycle();
      if (sim.referee().touch_count() > before) return sim.referee().last_touch().side == side;
    }
    return false;
  }

  server::Simulation sim{options()};
};

TEST_F(RefereeScene, BallInTheRightGoalIsGoalLeftThenKickOffRightAfterThreeSeconds) {
  trainer("(playMode PlayOn)");
  ball_to(14.6, 0.4, kR, 3.0, 0.0, 0.0);
  const int n = run_while(PlayMode::PlayOn, 50);
  ASSERT_LE(n, 50);
  EXPECT_EQ(mode(), PlayMode::GoalLeft);
  EXPECT_EQ(sim.game_state().score(Side::Left), 1);
  EXPECT_EQ(sim.game_state().score(Side::Right), 0);
  EXPECT_GT(ball().x(), 15.0);
  EXPECT_LT(ball().x(), 15.0 + 3.0 * 0.02 + 0.01);  // found in the cycle it crossed
  const int pause = run_while(PlayMode::GoalLeft, 200);
  EXPECT_EQ(mode(), PlayMode::KickOffRight);
  EXPECT_EQ(pause, 151);  // the rcssserver3d recording's goal pause (tests/replay/rules_game_test.cpp)
  run(1);
  EXPECT_NEAR(ball().x(), 0.0, 1e-3);
  EXPECT_NEAR(ball().y(), 0.0, 1e-3);
  EXPECT_NEAR(ball().z(), kR, 2e-3);
  // The kick-off: PlayOn at the first touch.
  EXPECT_EQ(mode(), PlayMode::KickOffRight);
  ASSERT_TRUE(touch(Side::Right));
  run(1);
  EXPECT_EQ(mode(), PlayMode::PlayOn);
}

TEST_F(RefereeScene, BallInTheLeftGoalIsGoalRight) {
  trainer("(playMode PlayOn)");
  ball_to(-14.7, -0.8, kR, -3.0, 0.0, 0.0);
  ASSERT_LE(run_while(PlayMode::PlayOn, 50), 50);
  EXPECT_EQ(mode(), PlayMode::GoalRight);
  EXPECT_EQ(sim.game_state().score(Side::Right), 1);
  EXPECT_EQ(run_while(PlayMode::GoalRight, 200), 151);
  EXPECT_EQ(mode(), PlayMode::KickOffLeft);
}

TEST_F(RefereeScene, BallOnTheGoalRoofOrBesideThePostIsNoGoal) {
  trainer("(playMode PlayOn)");
  ball_to(15.3, 0.0, 0.95);  // drops onto the roof (top at 0.86): centre stays above 0.8 + r
  run(40);
  EXPECT_GT(ball().z(), 0.8 + kR);
  EXPECT_GT(ball().x(), 15.0);
  EXPECT_EQ(mode(), PlayMode::PlayOn);
  ball_to(15.3, 1.3, kR);  // beside the post, behind the line: out, but nobody touched it
  run(10);
  EXPECT_EQ(mode(), PlayMode::PlayOn);
  ball_to(15.3, 0.9, kR);  // between the posts: goal
  run(1);
  EXPECT_EQ(mode(), PlayMode::GoalLeft);
}

TEST_F(RefereeScene, OutOverTheSideLineIsAKickInForTheOtherTeamHeldUntilTouched) {
  trainer("(playMode PlayOn)");
  ASSERT_TRUE(touch(Side::Left));
  ball_to(4.0, 9.9, kR, 0.5, 2.0, 0.0);
  ASSERT_LE(run_while(PlayMode::PlayOn, 50), 50);
  EXPECT_EQ(mode(), PlayMode::KickInRight);
  EXPECT_NEAR(ball().y(), 10.0 - kR, 1e-6);
  EXPECT_GT(ball().x(), 4.0);
  EXPECT_LT(ball().x(), 4.2);
  const Eigen::Vector3d spot = ball();
  // A touch inside the 1 s pause does not start play.
  ASSERT_TRUE(touch(Side::Right));
  run(1);
  EXPECT_EQ(mode(), PlayMode::KickInRight);
  // After the 1 s pause the ball is held: a kick moves it for one step only.
  run(55);
  ball_to(spot.x(), spot.y(), kR, -3.0, 0.0, 0.0);
  run(1);
  EXPECT_NEAR((ball() - spot).norm(), 0.0, 1e-6);
  EXPECT_EQ(mode(), PlayMode::KickInRight);
  // A robot's touch ends it (the ball is put on the taker's feet for one step).
  const std::uint64_t before = sim.referee().touch_count();
  ASSERT_TRUE(touch(Side::Right));
  EXPECT_GT(sim.referee().touch_count(), before);
  run(1);
  EXPECT_EQ(mode(), PlayMode::PlayOn);
}

TEST_F(RefereeScene, OverTheGoalLineCornerOrGoalKickByWhoTouchedLast) {
  trainer("(playMode PlayOn)");
  ASSERT_TRUE(touch(Side::Right));  // the right goal's defender
  ball_to(14.9, 4.0, kR, 2.0, 0.0, 0.0);
  ASSERT_LE(run_while(PlayMode::PlayOn, 50), 50);
  EXPECT_EQ(mode(), PlayMode::CornerKickLeft);
  EXPECT_NEAR(ball().x(), 15.0 - kR, 1e-6);
  EXPECT_NEAR(ball().y(), (20.0 + 2.1) / 4.0 - kR, 1e-6);

  trainer("(playMode PlayOn)");
  ASSERT_TRUE(touch(Side::Left));
  ball_to(14.9, -4.0, kR, 2.0, 0.0, 0.0);
  ASSERT_LE(run_while(PlayMode::PlayOn, 50), 50);
  EXPECT_EQ(mode(), PlayMode::GoalKickRight);
  EXPECT_NEAR(ball().x(), 14.0, 1e-6);
  EXPECT_NEAR(ball().y(), 0.0, 1e-6);

  trainer("(playMode PlayOn)");
  ASSERT_TRUE(touch(Side::Left));  // the left goal's defender
  ball_to(-14.9, -4.0, kR, -2.0, 0.0, 0.0);
  ASSERT_LE(run_while(PlayMode::PlayOn, 50), 50);
  EXPECT_EQ(mode(), PlayMode::CornerKickRight);
  EXPECT_NEAR(ball().x(), -(15.0 - kR), 1e-6);
  EXPECT_NEAR(ball().y(), -((20.0 + 2.1) / 4.0 - kR), 1e-6);
}

TEST_F(RefereeScene, NoOutWhileNobodyEverTouchedTheBall) {
  trainer("(playMode PlayOn)");
  ball_to(2.0, 9.9, kR, 0.0, 2.0, 0.0);
  run(30);
  EXPECT_GT(ball().y(), 10.0 + kR);
  EXPECT_EQ(mode(), PlayMode::PlayOn);
  EXPECT_EQ(sim.referee().last_touch().side, Side::None);
}

TEST_F(RefereeScene, KickOffWithoutATouchForFifteenSecondsIsADropBall) {
  trainer("(kickOff Left)");
  // Strictly more than 15 s counted from the mode's first cycle (GetModeTime() > RuleDropBallTime).
  EXPECT_EQ(run_while(PlayMode::KickOffLeft, 800), 752);
  EXPECT_EQ(mode(), PlayMode::PlayOn);
}

TEST_F(RefereeScene, SetPieceDropBallMovesTheBallOutOfThePenaltyArea) {
  ball_to(14.0, 1.0, kR);
  trainer("(playMode goal_kick_right)");
  ASSERT_LE(run_while(PlayMode::GoalKickRight, 800), 800);
  EXPECT_EQ(mode(), PlayMode::PlayOn);
  EXPECT_NEAR(sim.game_state().time(), 15.0, 0.05);
  EXPECT_NEAR(ball().x(), 13.2, 1e-3);
  EXPECT_NEAR(ball().y(), 3.0, 1e-3);
}

TEST_F(RefereeScene, HalfTimeThenTheOtherTeamKicksOffThenGameOver) {
  trainer("(time 299.9)(playMode PlayOn)");
  run(10);
  EXPECT_EQ(mode(), PlayMode::BeforeKickOff);
  EXPECT_EQ(sim.game_state().half(), 2);
  trainer("(kickOff None)");
  run(1);
  EXPECT_EQ(mode(), PlayMode::KickOffRight);
  trainer("(time 599.9)(playMode PlayOn)");
  run(10);
  EXPECT_EQ(mode(), PlayMode::GameOver);
}

}  // namespace
