// The referee's ball rules beyond goals and outs (rcssserver3d.md 6.4-6.7; soccerruleaspect.cpp): no goal
// straight from a kick-off or an indirect kick, the taker's double touch, free-kick spots out of the
// penalty area, the trainer's drop ball, pass mode and its score wait, and who is credited with a goal.
// Every scene is driven by trainer commands against standing players.
#include <cmath>

#include "scene.hpp"

namespace kicklab::rules_test {
namespace {

constexpr double kR = 0.042;

// Runs while the mode stays `from`, at most `seconds`; returns the new mode.
PlayMode run_while(Scene& s, PlayMode from, double seconds) {
  s.run_until([&] { return s.mode() != from; }, seconds);
  return s.mode();
}

// Three players (rcssserver3d applies the kick-off and indirect-kick rules only with more than two agents):
// L1 just behind the centre spot, L2 far back, R1 in its own half.
Scene kick_off_scene() {
  return Scene({{Side::Left, 1, 0, -0.35, 0.0}, {Side::Left, 2, 0, -6.0, 3.0}, {Side::Right, 1, 0, -6.0, 0.0}});
}

TEST(KickOff, AGoalStraightFromTheKickOffIsAGoalKickForTheDefenders) {
  Scene s = kick_off_scene();
  s.trainer("(kickOff Left)");
  s.run_cycles(2);
  ASSERT_EQ(s.mode(), PlayMode::KickOffLeft);
  ASSERT_TRUE(s.touch(Side::Left, 1));
  EXPECT_EQ(s.mode(), PlayMode::PlayOn);
  s.ball(14.6, 0.2, kR, 3.0);  // nobody else touches it on its way in
  EXPECT_EQ(run_while(s, PlayMode::PlayOn, 1.0), PlayMode::GoalKickRight);
  EXPECT_EQ(s.game().score(Side::Left), 0);
  s.run_cycles(1);
  EXPECT_NEAR(s.ball_position().x(), 14.0, 1e-6);  // the goal kick spot
  EXPECT_NEAR(s.ball_position().y(), 0.0, 1e-6);
}

TEST(KickOff, TheKickingTeamScoresOnceTheOtherTeamTouchedTheBall) {
  Scene s = kick_off_scene();
  s.trainer("(kickOff Left)");
  s.run_cycles(2);
  ASSERT_TRUE(s.touch(Side::Left, 1));
  ASSERT_TRUE(s.touch(Side::Right, 1));
  s.ball(14.6, 0.2, kR, 3.0);
  EXPECT_EQ(run_while(s, PlayMode::PlayOn, 1.0), PlayMode::GoalLeft);
  EXPECT_EQ(s.game().score(Side::Left), 1);
}

TEST(KickOff, TheKickingTeamScoresOnceItTouchedTheBallOutsideTheCentreCircle) {
  Scene s = kick_off_scene();
  s.trainer("(kickOff Left)");
  s.run_cycles(2);
  ASSERT_TRUE(s.touch(Side::Left, 1));
  ASSERT_TRUE(s.touch(Side::Left, 2));  // at (-6, 3): outside the circle
  s.ball(14.6, 0.2, kR, 3.0);
  EXPECT_EQ(run_while(s, PlayMode::PlayOn, 1.0), PlayMode::GoalLeft);
}

TEST(KickOff, WithTwoPlayersTheKickOffMayScore) {
  // rcssserver3d skips the kick-off rules with two agents or fewer (penalty shoot-out set-ups).
  Scene s({{Side::Left, 1, 0, -0.35, 0.0}, {Side::Right, 1, 0, -6.0, 0.0}});
  s.trainer("(kickOff Left)");
  s.run_cycles(2);
  ASSERT_TRUE(s.touch(Side::Left, 1));
  s.ball(14.6, 0.2, kR, 3.0);
  EXPECT_EQ(run_while(s, PlayMode::PlayOn, 1.0), PlayMode::GoalLeft);
}

// A kick-in for Left at (2, 9.958), with L1 next to it; returns once L1 has taken it (PlayOn).
void take_kick_in(Scene& s) {
  s.play_mode(PlayMode::PlayOn);  // BeforeKickOff pins the ball at the centre
  s.move(Side::Left, 1, 2.0, 9.0, 90.0);
  s.ball(2.0, 9.958);
  s.run_cycles(1);
  s.play_mode(PlayMode::KickInLeft);
  s.run(1.2);  // the pause, then the ball is held
  ASSERT_EQ(s.mode(), PlayMode::KickInLeft);
  EXPECT_NEAR(s.ball_position().y(), 10.0 - kR, 1e-6);
  ASSERT_TRUE(s.touch(Side::Left, 1));
  ASSERT_EQ(s.mode(), PlayMode::PlayOn);
}

TEST(SetPiece, AKickInCannotScoreStraightFromTheTakersKick) {
  Scene s = kick_off_scene();
  take_kick_in(s);
  s.ball(14.6, 0.2, kR, 3.0);
  EXPECT_EQ(run_while(s, PlayMode::PlayOn, 1.0), PlayMode::GoalKickRight);
  EXPECT_EQ(s.game().score(Side::Left), 0);
}

TEST(SetPiece, TheTakerTouchingTheBallAgainFirstGivesAnIndirectFreeKickToTheOtherTeam) {
  Scene s = kick_off_scene();
  take_kick_in(s);
  s.ball(0.0, 5.0);  // the ball leaves the taker; nobody touches it for a while
  s.run(0.5);
  ASSERT_EQ(s.mode(), PlayMode::PlayOn);
  ASSERT_TRUE(s.touch(Side::Left, 1));
  s.run_cycles(1);
  EXPECT_EQ(s.mode(), PlayMode::FreeKickRight);
}

TEST(SetPiece, AnotherPlayersTouchInBetweenAllowsTheTakerToPlayOn) {
  Scene s = kick_off_scene();
  take_kick_in(s);
  ASSERT_TRUE(s.touch(Side::Right, 1));
  ASSERT_TRUE(s.touch(Side::Left, 1));
  s.run_cycles(2);
  EXPECT_EQ(s.mode(), PlayMode::PlayOn);
}

TEST(SetPiece, AFreeKickInsideAPenaltyAreaIsTakenFromTheAreasCorner) {
  Scene s = kick_off_scene();
  s.play_mode(PlayMode::PlayOn);
  s.ball(13.6, 0.7);
  s.run_cycles(1);
  s.play_mode(PlayMode::FreeKickLeft);
  s.run(1.2);
  EXPECT_EQ(s.mode(), PlayMode::FreeKickLeft);
  EXPECT_NEAR(s.ball_position().x(), 13.2, 1e-6);  // 15 - penalty length 1.8
  EXPECT_NEAR(s.ball_position().y(), 3.0, 1e-6);   // (3.9 + 2.1) / 2, on the ball's side
}

TEST(DropBall, TheTrainersDropBallLeavesThePenaltyAreaClearsPlayersAndPlaysOn) {
  Scene s = kick_off_scene();
  s.play_mode(PlayMode::PlayOn);
  s.move(Side::Right, 1, 12.6, -2.6);
  s.ball(14.0, -0.5);
  s.run(0.3);
  s.trainer("(dropBall)");
  s.run_cycles(2);
  EXPECT_EQ(s.mode(), PlayMode::PlayOn);
  EXPECT_NEAR(s.ball_position().x(), 13.2, 1e-3);
  EXPECT_NEAR(s.ball_position().y(), -3.0, 1e-3);
  const Eigen::Vector3d r1 = s.torso(Side::Right, 1);
  EXPECT_GT(std::hypot(r1.x() - 13.2, r1.y() + 3.0), 2.0);  // was 0.57 m from the drop
}

TEST(Goals, TheScorerIsTheCreditedTeamsLastToucherAndOwnGoalsAreMarked) {
  Scene s = kick_off_scene();
  s.play_mode(PlayMode::PlayOn);
  s.run_cycles(1);
  ASSERT_TRUE(s.touch(Side::Left, 2));
  s.ball(14.6, 0.2, kR, 3.0);
  ASSERT_EQ(run_while(s, PlayMode::PlayOn, 1.0), PlayMode::GoalLeft);
  ASSERT_EQ(s.sim().referee().goals().size(), 1u);
  const auto g = s.sim().referee().goals()[0];
  EXPECT_EQ(g.team, Side::Left);
  EXPECT_EQ(g.unum, 2);
  EXPECT_FALSE(g.own_goal);
  EXPECT_NEAR(g.game_time, s.game().time(), 0.1);
  // An own goal: Right touches last, the ball goes into Right's goal.
  s.ball(0.0, 5.0);  // out of the goal first, or PlayOn would count it again
  s.run_cycles(1);
  s.play_mode(PlayMode::PlayOn);
  s.run_cycles(1);
  ASSERT_TRUE(s.touch(Side::Right, 1));
  s.ball(14.6, 0.2, kR, 3.0);
  ASSERT_EQ(run_while(s, PlayMode::PlayOn, 1.0), PlayMode::GoalLeft);
  ASSERT_EQ(s.sim().referee().goals().size(), 2u);
  EXPECT_EQ(s.sim().referee().goals()[1].team, Side::Left);
  EXPECT_EQ(s.sim().referee().goals()[1].unum, 0);
  EXPECT_TRUE(s.sim().referee().goals()[1].own_goal);
  EXPECT_EQ(s.game().score(Side::Left), 2);
}

// L1 at (0, 0) facing +x with a still ball 0.3 m ahead; R1 far away unless moved.
struct PassScene {
  std::shared_ptr<std::string> l1 = std::make_shared<std::string>();
  Scene s{{{Side::Left, 1, 0, -3.0, 0.0, l1}, {Side::Left, 2, 0, -6.0, 3.0}, {Side::Right, 1, 0, -6.0, 0.0}}};
  PassScene() {
    s.play_mode(PlayMode::PlayOn);
    s.move(Side::Left, 1, 0.0, 0.0, 0.0);
    s.run(0.5);
    const Eigen::Vector3d t = s.torso(Side::Left, 1);
    s.ball(t.x() + 0.3, t.y());
    s.run(0.3);
  }
  void pass() {
    *l1 = "(pass)";
    s.run_cycles(3);  // reply, then applied in the next cycle
  }
};

TEST(PassMode, APassWithTheBallAtTheFeetAndNoOpponentNearStartsPassModeForFourSeconds) {
  PassScene p;
  p.pass();
  ASSERT_EQ(p.s.mode(), PlayMode::PassLeft);
  EXPECT_TRUE(p.s.sim().referee().pass_score_wait(Side::Left).has_value());
  // It ends after PassModeDuration (nobody touches the still ball).
  EXPECT_EQ(run_while(p.s, PlayMode::PassLeft, 5.0), PlayMode::PlayOn);
  EXPECT_NEAR(p.s.sim().referee().mode_time(), 0.0, 0.05);
  // Then Left cannot score for 10 s unless two teammates touched the ball after it left the circle.
  ASSERT_TRUE(p.s.touch(Side::Left, 2));
  p.s.ball(14.6, 0.2, kR, 3.0);
  EXPECT_EQ(run_while(p.s, PlayMode::PlayOn, 1.0), PlayMode::GoalKickRight);
  EXPECT_EQ(p.s.game().score(Side::Left), 0);
}

TEST(PassMode, TwoTeammatesTouchingAfterTheBallLeftTheCircleAllowAGoal) {
  PassScene p;
  p.pass();
  ASSERT_EQ(p.s.mode(), PlayMode::PassLeft);
  ASSERT_EQ(run_while(p.s, PlayMode::PassLeft, 5.0), PlayMode::PlayOn);
  p.s.ball(-4.0, 3.0);  // out of the 1 m circle
  p.s.run_cycles(2);
  ASSERT_TRUE(p.s.touch(Side::Left, 2));
  ASSERT_TRUE(p.s.touch(Side::Left, 1));
  EXPECT_FALSE(p.s.sim().referee().pass_score_wait(Side::Left).has_value());
  p.s.ball(14.6, 0.2, kR, 3.0);
  EXPECT_EQ(run_while(p.s, PlayMode::PlayOn, 1.0), PlayMode::GoalLeft);
}

TEST(PassMode, AnOpponentNearTheBallOrARecentPassModeRefusesIt) {
  PassScene p;
  const Eigen::Vector3d b = p.s.ball_position();
  p.s.move(Side::Right, 1, b.x() + 0.8, b.y() + 0.3, 180.0);
  p.s.run(0.3);
  p.pass();
  EXPECT_EQ(p.s.mode(), PlayMode::PlayOn);
  p.s.move(Side::Right, 1, 8.0, 0.0, 180.0);
  p.s.run(0.3);
  p.pass();
  ASSERT_EQ(p.s.mode(), PlayMode::PassLeft);
  ASSERT_EQ(run_while(p.s, PlayMode::PassLeft, 5.0), PlayMode::PlayOn);
  p.pass();  // within PassModeRetryWaitTime (3 s) of the last one
  EXPECT_EQ(p.s.mode(), PlayMode::PlayOn);
  p.s.run(3.0);
  p.pass();
  EXPECT_EQ(p.s.mode(), PlayMode::PassLeft);
}

}  // namespace
}  // namespace kicklab::rules_test
