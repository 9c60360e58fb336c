// The kick choice's cost (paper 001 section 5.1.1) and the KickBall behaviour's state machine without the
// simulator: poses, costs and choices checked against hand-computed numbers; the behaviour driven with a
// stand-in reach test (the IK's own is exercised by the simulator tests). Parameters: the shipped defaults.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "agent/behavior/kick_ball.hpp"
#include "agent/behavior/kick_choice.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/representations.hpp"

namespace kicklab::agent {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

IkKickDefinition kick(std::string name, robot::LegSide leg, double direction_deg, double x, double y) {
  IkKickDefinition k;
  k.skill = "kick_" + name;
  k.name = std::move(name);
  k.leg = leg;
  k.direction = direction_deg * kDeg;
  k.ball_offset = Eigen::Vector2d(x, y);
  return k;
}

// A right-foot forward kick has the ball before the right foot (x right +), the left one before the left.
const IkKickDefinition kForwardRight = kick("forward_right", robot::LegSide::Right, 0.0, 0.05, 0.2);
const IkKickDefinition kForwardLeft = kick("forward_left", robot::LegSide::Left, 0.0, -0.05, 0.2);
const IkKickDefinition kIn90Right = kick("in90_right", robot::LegSide::Right, 90.0, 0.05, 0.15);
const IkKickDefinition kOut90Left = kick("out90_left", robot::LegSide::Left, -90.0, -0.05, 0.15);

TEST(KickChoice, PosePutsTheBallAtTheOffsetFacingSoTheKickPointsAtTheTarget) {
  const Eigen::Vector2d ball(0.0, 0.0);
  const KickPose forward = kick_pose(kForwardRight, ball, {5.0, 0.0});
  EXPECT_NEAR(forward.heading, 0.0, 1e-12);
  EXPECT_NEAR(forward.position.x(), -0.2, 1e-12);  // 0.2 behind the ball ...
  EXPECT_NEAR(forward.position.y(), 0.05, 1e-12);  // ... and left of it: the ball before the right foot
  // A kick 90 degrees to the left toward a target at +y: facing +x.
  const KickPose in90 = kick_pose(kIn90Right, ball, {0.0, 5.0});
  EXPECT_NEAR(in90.heading, 0.0, 1e-12);
  EXPECT_NEAR(in90.position.x(), -0.15, 1e-12);
  EXPECT_NEAR(in90.position.y(), 0.05, 1e-12);
  // The same pose read back through SelfPose: the ball is at the offset in its ground frame.
  SelfPose self;
  self.position = kick_pose(kForwardLeft, {1.0, 2.0}, {-3.0, 5.0}).position;
  self.heading = kick_pose(kForwardLeft, {1.0, 2.0}, {-3.0, 5.0}).heading;
  EXPECT_NEAR(self.heading, std::atan2(3.0, -4.0), 1e-12);
  EXPECT_TRUE(self.to_ground({1.0, 2.0}).isApprox(kForwardLeft.ball_offset, 1e-12));
}

TEST(KickChoice, BallInPathIsTheCorridorWithoutItsEnds) {
  const Eigen::Vector2d ball(0.0, 0.0);
  EXPECT_TRUE(ball_in_path({1.0, 0.0}, {-0.2, 0.05}, ball, 0.15));    // walking through it from the front
  EXPECT_FALSE(ball_in_path({-1.0, 0.0}, {-0.2, 0.0}, ball, 0.15));   // from behind: ball beyond the end
  EXPECT_FALSE(ball_in_path({1.0, 0.0}, {1.0, 0.0}, ball, 0.15));     // no walk
  // From beside: the segment (0,1) -> (-0.2,-0.05) passes 0.1868 m from the ball.
  EXPECT_FALSE(ball_in_path({0.0, 1.0}, {-0.2, -0.05}, ball, 0.15));
  EXPECT_TRUE(ball_in_path({0.0, 1.0}, {-0.2, -0.05}, ball, 0.19));
  EXPECT_FALSE(ball_in_path({0.0, 1.0}, {-0.2, -0.05}, ball, 0.18));
}

TEST(KickChoice, CostIsDistancePlusTurnOver360PlusTheBallPenalty) {
  const KickCostParams p{0.5, 0.15};
  const Eigen::Vector2d ball(0.0, 0.0);
  const KickPose pose = kick_pose(kForwardRight, ball, {5.0, 0.0});  // (-0.2, 0.05), heading 0
  // Facing the pose heading, 1 m straight behind: distance only.
  KickCost c = kick_cost({-1.2, 0.05}, 0.0, pose, ball, p);
  EXPECT_NEAR(c.dist, 1.0, 1e-12);
  EXPECT_NEAR(c.turn, 0.0, 1e-12);
  EXPECT_NEAR(c.ball, 0.0, 1e-12);
  // Turning 90 degrees costs 0.25, 180 degrees 0.5, and -170 the same as +190 (the wrapped 170).
  EXPECT_NEAR(kick_cost(pose.position, 90.0 * kDeg, pose, ball, p).turn, 0.25, 1e-12);
  EXPECT_NEAR(kick_cost(pose.position, kPi, pose, ball, p).turn, 0.5, 1e-12);
  EXPECT_NEAR(kick_cost(pose.position, 190.0 * kDeg, pose, ball, p).turn, 170.0 / 360.0, 1e-12);
  // In front of the ball facing it: the pose behind the ball costs the walk, the turn and the penalty.
  c = kick_cost({1.0, 0.0}, kPi, pose, ball, p);
  EXPECT_NEAR(c.dist, std::sqrt(1.2 * 1.2 + 0.05 * 0.05), 1e-12);  // 1.20104
  EXPECT_NEAR(c.turn, 0.5, 1e-12);
  EXPECT_NEAR(c.ball, 0.5, 1e-12);
  EXPECT_NEAR(c.total(), 2.20104, 1e-5);
}

// The chosen kick's name ("" for none).
std::string name_of(const std::vector<IkKickDefinition>& kicks, const std::optional<KickChoice>& c) {
  return c ? kicks.at(c->index).name : std::string();
}

TEST(KickChoice, BallAheadTakesTheForwardKickOfTheNearerFoot) {
  const std::vector<IkKickDefinition> kicks{kForwardLeft, kForwardRight, kIn90Right, kOut90Left};
  const KickCostParams p{0.5, 0.15};
  const Eigen::Vector2d ball(0.0, 0.0), target(5.0, 0.0);
  // Robot 1 m behind, 0.1 m left of the ball line: the right foot's pose (-0.2, 0.05) is 0.80156 away, the
  // left's (-0.2, -0.05) 0.81394.
  auto c = choose_kick(kicks, {-1.0, 0.1}, 0.0, ball, target, p);
  ASSERT_TRUE(c);
  EXPECT_EQ(name_of(kicks, c), "forward_right");
  EXPECT_NEAR(c->cost.total(), std::sqrt(0.64 + 0.0025), 1e-12);
  c = choose_kick(kicks, {-1.0, -0.1}, 0.0, ball, target, p);
  EXPECT_EQ(name_of(kicks, c), "forward_left");
  // Hysteresis: with the left kick chosen, the right one 0.0124 cheaper does not replace it within a
  // margin of 0.15, but does without one.
  c = choose_kick(kicks, {-1.0, 0.1}, 0.0, ball, target, p, 0, 0.15);
  EXPECT_EQ(name_of(kicks, c), "forward_left");
  c = choose_kick(kicks, {-1.0, 0.1}, 0.0, ball, target, p, 0, 0.0);
  EXPECT_EQ(name_of(kicks, c), "forward_right");
  EXPECT_FALSE(choose_kick({}, {0.0, 0.0}, 0.0, ball, target, p));
}

TEST(KickChoice, TargetToTheLeftTakesTheKickPointingThere) {
  const std::vector<IkKickDefinition> kicks{kForwardLeft, kForwardRight, kIn90Right, kOut90Left};
  const KickCostParams p{0.5, 0.15};
  const Eigen::Vector2d ball(0.0, 0.0), target(0.0, 5.0);
  // From (-1, 0) facing +x: the 90-degree kick to the left needs no turn, its pose (-0.15, 0.05) is
  // 0.85147 away; the forward right kick needs a quarter turn (0.25) and 0.97082 m.
  const auto c = choose_kick(kicks, {-1.0, 0.0}, 0.0, ball, target, p);
  ASSERT_TRUE(c);
  EXPECT_EQ(name_of(kicks, c), "in90_right");
  EXPECT_NEAR(c->cost.total(), std::sqrt(0.85 * 0.85 + 0.0025), 1e-12);
  EXPECT_NEAR(kick_cost({-1.0, 0.0}, 0.0, kick_pose(kForwardRight, ball, target), ball, p).total(),
              std::sqrt(0.95 * 0.95 + 0.04) + 0.25, 1e-12);
  // A target to the right from the same spot: the outward 90-degree left-foot kick.
  const auto r = choose_kick(kicks, {-1.0, 0.0}, 0.0, ball, {0.0, -5.0}, p);
  EXPECT_EQ(name_of(kicks, r), "out90_left");
}

TEST(KickChoice, DetourWaypointAndSpeedCap) {
  // Walking from the front to the pose behind the ball: the waypoint is 0.3 from the ball, square to the
  // walking direction, on the side the segment passes (+y: it passes at y = 0.0416).
  const Eigen::Vector2d self(1.0, 0.0), pose(-0.2, 0.05), ball(0.0, 0.0);
  const Eigen::Vector2d w = detour_waypoint(self, pose, ball, 0.3);
  EXPECT_NEAR((w - ball).norm(), 0.3, 1e-12);
  EXPECT_NEAR((w - ball).dot(pose - self), 0.0, 1e-12);
  EXPECT_GT(w.y(), 0.29);
  // Exactly through the ball: to the left of the walking direction (walking -x: left is -y).
  EXPECT_TRUE(detour_waypoint({1.0, 0.0}, {-1.0, 0.0}, ball, 0.3).isApprox(Eigen::Vector2d(0.0, -0.3)));
  WalkCommand c;
  c.forward = 0.8;
  c.side = -0.4;
  c.turn = 0.3;
  const WalkCommand capped = cap_speed(c, 0.4);
  EXPECT_NEAR(capped.forward, 0.4, 1e-12);
  EXPECT_NEAR(capped.side, -0.2, 1e-12);
  EXPECT_NEAR(capped.turn, 0.3, 1e-12);
  EXPECT_NEAR(cap_speed(capped, 0.5).forward, 0.4, 1e-12);  // below the cap: unchanged
}

TEST(KickBallParams, ShippedDefaultsAndBadValuesNameTheKey) {
  const Parameters params = load_agent_parameters(0);
  const KickBallParams p = KickBallParams::from(params);
  EXPECT_NEAR(p.cost.ball_penalty, 0.5, 1e-12);
  EXPECT_NEAR(p.start_reach, 0.9, 1e-12);
  EXPECT_EQ(p.reach_samples, 20);
  Parameters bad = params;
  bad.overlay_text("[behavior.kick]\nabort_reach = 0.95\n", "bad_kick.toml");
  try {
    KickBallParams::from(bad);
    FAIL() << "abort_reach above start_reach accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("abort_reach"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad_kick.toml"), std::string::npos) << e.what();
  }
}

// The behaviour's phases with a stand-in reach test: the whole trajectory reachable with the ball within
// 0.25 m of the torso, none beyond.
struct Scene {
  GameInfo game;
  BodyState body;
  SelfPose self;
  BallEstimate ball;
  Players players;
  MotionStatus motion{false, false, true, "initial", 0.34};
  BehaviorInput in() const { return BehaviorInput{game, body, self, ball, players, motion}; }
};

ReachTest near_reach() {
  return [](const IkKickDefinition&, const Eigen::Vector2d& b) { return b.norm() < 0.25 ? 1.0 : 0.0; };
}

TEST(KickBallBehavior, ApproachesKicksWhenReachableAndEndsWhenTheSkillHasPlayed) {
  const Parameters params = load_agent_parameters(0);
  const KickBallParams p = KickBallParams::from(params);
  KickBall kb(params, {"initial", "positioning"}, {kForwardLeft, kForwardRight}, near_reach(), {5.0, 0.0});
  Scene s;
  s.ball.known = true;
  s.self.position = {-1.0, 0.25};  // on the line from the ball through the right kick's pose (-0.2, 0.05)
  BehaviorOutput out;
  EXPECT_TRUE(kb.is_ready(s.in()));
  EXPECT_FALSE(kb.execute(s.in(), out));
  EXPECT_EQ(kb.phase(), KickBall::Phase::Approach);
  ASSERT_NE(kb.chosen(), nullptr);
  EXPECT_EQ(kb.chosen()->name, "forward_right");
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Walk);
  EXPECT_GT(out.motion.walk.forward, 0.5);
  EXPECT_FALSE(kb.detouring());
  EXPECT_NEAR(out.motion.head_pitch, p.head_pitch, 1e-12);
  EXPECT_TRUE(kb.in_lane());  // on the ball -> pose line beyond the pose, facing the target
  // 0.45 m from the ball, 0.25 from the pose, in its lane: GoToTarget's ramp, 0.25 / 0.5 m = 0.5.
  s.self.position = {-0.45, 0.05};
  kb.execute(s.in(), out);
  EXPECT_EQ(kb.phase(), KickBall::Phase::Approach);
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Walk);
  EXPECT_NEAR(out.motion.walk.forward, 0.5, 1e-9);
  // Still stepping when the reach passes: the walk is stopped first (Stand), the kick asked for after.
  s.self.position = {-0.2, 0.05};
  s.motion.stepping = true;
  s.motion.standing = false;
  kb.execute(s.in(), out);
  EXPECT_EQ(kb.phase(), KickBall::Phase::Stop);
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Stand);
  s.motion.stepping = false;
  // At the pose: reachable, the kick's skill with the ball where the ground frame has it.
  s.self.position = {-0.2, 0.05};
  s.game.server_time = 3.0;
  kb.execute(s.in(), out);
  EXPECT_EQ(kb.phase(), KickBall::Phase::Kick);
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Skill);
  EXPECT_EQ(out.motion.skill, "kick_forward_right");
  ASSERT_TRUE(out.motion.ball);
  EXPECT_NEAR(out.motion.ball->x(), 0.05, 1e-12);
  EXPECT_NEAR(out.motion.ball->y(), 0.2, 1e-12);
  EXPECT_NEAR(kb.requested_time(), 3.0, 1e-12);
  EXPECT_LT(kb.started_time(), 0.0);
  // Playing (busy): still asked for, with the started time; played (busy false): done and standing.
  s.motion.busy = true;
  s.game.server_time = 3.02;
  EXPECT_FALSE(kb.execute(s.in(), out));
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Skill);
  EXPECT_NEAR(kb.started_time(), 3.02, 1e-12);
  s.motion.busy = false;
  EXPECT_TRUE(kb.execute(s.in(), out));
  EXPECT_EQ(kb.phase(), KickBall::Phase::Done);
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Stand);
  EXPECT_TRUE(kb.execute(s.in(), out));  // stays done
  EXPECT_EQ(kb.choice_changes(), 0);
}

TEST(KickBallBehavior, GivesUpAKickNotStartedWhenTheBallLeavesAndDetoursRoundIt) {
  const Parameters params = load_agent_parameters(0);
  KickBall kb(params, {"initial", "positioning"}, {kForwardLeft, kForwardRight}, near_reach(), {5.0, 0.0});
  Scene s;
  s.ball.known = true;
  s.self.position = {-0.2, 0.05};
  BehaviorOutput out;
  kb.execute(s.in(), out);
  EXPECT_EQ(kb.phase(), KickBall::Phase::Kick);
  s.ball.position = {1.0, 0.0};  // rolled away before the skill started
  kb.execute(s.in(), out);
  EXPECT_EQ(kb.phase(), KickBall::Phase::Approach);
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Walk);
  EXPECT_LT(kb.requested_time(), 0.0);
  // Beside the ball facing the target: not in a lane, so first the staging point 0.15 m behind the pose.
  KickBall side(params, {"initial", "positioning"}, {kForwardLeft, kForwardRight}, near_reach(), {5.0, 0.0});
  s.self.position = {0.0, 0.6};
  s.self.heading = 0.0;
  side.execute(s.in(), out);
  EXPECT_FALSE(side.in_lane());
  EXPECT_FALSE(side.detouring());
  EXPECT_TRUE(staging_point(kick_pose(kForwardRight, {0.0, 0.0}, {5.0, 0.0}), {0.0, 0.0}, 0.15)
                  .isApprox(Eigen::Vector2d(-0.2 - 0.15 * 0.2 / std::hypot(0.2, 0.05),
                                            0.05 + 0.15 * 0.05 / std::hypot(0.2, 0.05)),
                            1e-12));
  // In front of the ball, facing it: both forward poses are behind it, so the walk goes round it first.
  KickBall front(params, {"initial", "positioning"}, {kForwardLeft, kForwardRight}, near_reach(), {5.0, 0.0});
  s.ball.position = {0.0, 0.0};
  s.self.position = {1.0, 0.0};
  s.self.heading = kPi;
  front.execute(s.in(), out);
  EXPECT_TRUE(front.detouring());
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Walk);
  EXPECT_FALSE(kb.is_ready(Scene{}.in()));  // no ball seen yet
}

}  // namespace
}  // namespace kicklab::agent
