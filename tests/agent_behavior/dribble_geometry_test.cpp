// Dribbling's geometry without the simulator (issue 6): the approach point behind the ball on the
// target -> ball line, "behind the ball", the detour point on the robot's side, when a push holds, and the
// behaviour's phase change from approach to push. Parameters are the shipped defaults.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "agent/behavior/dribble.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/representations.hpp"

namespace kicklab::agent {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(DribbleGeometry, ApproachPointIsBehindTheBallOnTheTargetLine) {
  const Eigen::Vector2d ball(1.0, 1.0), target(4.0, 5.0);  // 3-4-5: direction (0.6, 0.8)
  EXPECT_TRUE(dribble_direction(ball, target).isApprox(Eigen::Vector2d(0.6, 0.8)));
  EXPECT_TRUE(approach_point(ball, target, 0.5).isApprox(Eigen::Vector2d(0.7, 0.6)));
  EXPECT_TRUE(dribble_direction(ball, ball).isApprox(Eigen::Vector2d::UnitX()));  // degenerate: +x
}

TEST(DribbleGeometry, BehindAndDetour) {
  const Eigen::Vector2d ball(0.0, 0.0), target(10.0, 0.0);
  EXPECT_TRUE(behind_ball({-0.3, 0.0}, ball, target, 0.1));
  EXPECT_FALSE(behind_ball({-0.05, 0.0}, ball, target, 0.1));
  EXPECT_FALSE(behind_ball({0.5, 0.2}, ball, target, 0.1));
  // On the target's side, to the left of the line: first level with the ball beside it (the straight line
  // behind it would graze the ball), then from there (no longer ahead) left of and behind it.
  const Eigen::Vector2d beside = detour_point({0.5, 0.2}, ball, target, 0.35);
  EXPECT_NEAR(beside.x(), 0.0, 1e-12);
  EXPECT_NEAR(beside.y(), 0.35, 1e-12);
  const Eigen::Vector2d left = detour_point(beside, ball, target, 0.35);
  EXPECT_NEAR(left.x(), -0.35, 1e-12);
  EXPECT_NEAR(left.y(), 0.35, 1e-12);
  EXPECT_TRUE(behind_ball(left, ball, target, 0.1));
  const Eigen::Vector2d right = detour_point({0.5, -0.2}, ball, target, 0.35);
  EXPECT_NEAR(right.y(), -0.35, 1e-12);
  EXPECT_NEAR(right.x(), 0.0, 1e-12);
}

TEST(DribbleGeometry, PushHoldsOnlyWithTheBallInFront) {
  const DribbleParams p = DribbleParams::from(load_agent_parameters(0));
  EXPECT_TRUE(push_holds({0.0, 0.2}, 0.0, p));                     // ahead
  EXPECT_FALSE(push_holds({1.5 * p.keep_lateral, 0.2}, 0.0, p));   // lost sideways
  EXPECT_FALSE(push_holds({0.0, -0.05}, 0.0, p));                  // behind the torso
  EXPECT_FALSE(push_holds({0.0, 1.5 * p.lose_distance}, 0.0, p));  // rolled away
  EXPECT_FALSE(push_holds({0.0, 0.2}, 1.5 * p.keep_heading, p));   // turned off the line
  EXPECT_TRUE(push_holds({0.0, 0.2}, 2.0 * std::numbers::pi, p));  // wrapped heading
}

TEST(DribbleBehavior, ApproachesThenPushesTowardTheTarget) {
  const Parameters params = load_agent_parameters(0);
  const DribbleParams p = DribbleParams::from(params);
  Dribble dribble(params, {"initial", "positioning"}, Eigen::Vector2d(15.0, 0.0));
  GameInfo game;
  BodyState body;
  SelfPose self;
  BallEstimate ball;
  Players players;
  ball.known = true;
  ball.position = Eigen::Vector2d(0.0, 0.0);
  self.position = Eigen::Vector2d(-1.0, 0.5);
  self.heading = 0.0;
  BehaviorOutput out;
  const MotionStatus motion{false, false, true, "initial", 47.91 / 140.2};
  const BehaviorInput in{game, body, self, ball, players, motion};
  EXPECT_TRUE(dribble.is_ready(in));
  EXPECT_FALSE(dribble.execute(in, out));
  EXPECT_EQ(dribble.phase(), Dribble::Phase::Approach);
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Walk);
  EXPECT_GT(out.motion.walk.forward, 0.0);
  EXPECT_LT(out.motion.walk.side, 0.0);       // the approach point is to the right
  EXPECT_EQ(out.motion.walk.set, "initial");  // 1.1 m from the ball
  EXPECT_NEAR(out.motion.head_pitch, p.head_pitch, 1e-12);
  // At the approach point facing the goal: the push starts, walking forward in "positioning".
  self.position = Eigen::Vector2d(-p.behind_distance, 0.0);
  self.heading = 5.0 * kDeg;
  dribble.execute(in, out);
  EXPECT_EQ(dribble.phase(), Dribble::Phase::Push);
  EXPECT_EQ(dribble.pushes(), 1);
  dribble.execute(in, out);
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Walk);
  EXPECT_NEAR(out.motion.walk.forward, p.push_speed, 0.05);
  EXPECT_LT(out.motion.walk.turn, 0.0);  // back toward the goal's direction
  EXPECT_EQ(out.motion.walk.set, "positioning");
  // The ball rolls off to the side: back to the approach.
  ball.position = Eigen::Vector2d(0.0, 0.5);
  dribble.execute(in, out);
  EXPECT_EQ(dribble.phase(), Dribble::Phase::Approach);
  // Ball at the target: done.
  ball.position = Eigen::Vector2d(15.0, 0.0);
  EXPECT_TRUE(dribble.execute(in, out));
}

}  // namespace
}  // namespace kicklab::agent
