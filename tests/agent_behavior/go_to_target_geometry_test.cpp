// goToTarget's geometry without the simulator (issue 6): bearing -> walk fractions with the release's
// saturation of the larger axis, the slow-down ramp, the turn blend from the target's bearing to the final
// heading, arrival, the paper's parameter-set rules with and without the learned sets, and the behaviour's
// requests from a given self pose. Parameters are the shipped defaults (data/agent/defaults/behavior.toml).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "agent/behavior/go_to_target.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/representations.hpp"

namespace kicklab::agent {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
// The initial set's max side step / max forward step (47.91 mm / 140.2 mm), as MotionStatus reports it.
constexpr double kRatio = 47.91 / 140.2;

GoToTargetParams defaults() { return GoToTargetParams::from(load_agent_parameters(0)); }

// Ground frame: x right, y forward. A point at `bearing` (CCW from forward) and `distance`.
Eigen::Vector2d at(double bearing, double distance) {
  return distance * Eigen::Vector2d(-std::sin(bearing), std::cos(bearing));
}

TEST(GoToTargetGeometry, BearingIsCounterClockwiseFromForward) {
  EXPECT_NEAR(bearing_of(Eigen::Vector2d(0.0, 2.0)), 0.0, 1e-12);             // ahead
  EXPECT_NEAR(bearing_of(Eigen::Vector2d(-1.0, 0.0)), kPi / 2, 1e-12);        // left
  EXPECT_NEAR(bearing_of(Eigen::Vector2d(1.0, 0.0)), -kPi / 2, 1e-12);        // right
  EXPECT_NEAR(std::abs(bearing_of(Eigen::Vector2d(0.0, -1.0))), kPi, 1e-12);  // behind
  EXPECT_EQ(bearing_of(Eigen::Vector2d::Zero()), 0.0);
  // With SelfPose::to_ground: a robot at the origin facing +y has -x on its left and +y ahead.
  SelfPose self;
  self.heading = kPi / 2;
  EXPECT_NEAR(bearing_of(self.to_ground(Eigen::Vector2d(-1.0, 0.0))), kPi / 2, 1e-12);
  EXPECT_NEAR(bearing_of(self.to_ground(Eigen::Vector2d(0.0, 3.0))), 0.0, 1e-12);
}

TEST(GoToTargetGeometry, DirectionSaturatesTheLargerAxis) {
  const double r = 0.8;  // max side / max forward
  WalkCommand c = direction_command(0.0, 1.0, r);
  EXPECT_DOUBLE_EQ(c.forward, 1.0);
  EXPECT_DOUBLE_EQ(c.side, 0.0);
  c = direction_command(kPi / 2, 1.0, r);
  EXPECT_NEAR(c.forward, 0.0, 1e-12);
  EXPECT_NEAR(c.side, 1.0, 1e-12);
  c = direction_command(-kPi / 2, 0.5, r);
  EXPECT_NEAR(c.side, -0.5, 1e-12);
  c = direction_command(kPi, 1.0, r);
  EXPECT_NEAR(c.forward, -1.0, 1e-12);
  // 45 degrees left: the side step's maximum is smaller, so side saturates; the actual steps
  // (forward * 1, side * r) point along the bearing.
  c = direction_command(kPi / 4, 1.0, r);
  EXPECT_NEAR(c.side, 1.0, 1e-12);
  EXPECT_NEAR(c.forward, r, 1e-12);
  EXPECT_NEAR(std::atan2(c.side * r, c.forward), kPi / 4, 1e-12);
  // 30 degrees right: forward saturates (tan 30 / 0.8 < 1), the motion still along the bearing.
  c = direction_command(-30.0 * kDeg, 1.0, r);
  EXPECT_NEAR(c.forward, 1.0, 1e-12);
  EXPECT_NEAR(c.side, -std::tan(30.0 * kDeg) / r, 1e-12);
  EXPECT_NEAR(std::atan2(c.side * r, c.forward), -30.0 * kDeg, 1e-12);
  // Every bearing: fractions within [-1, 1], the larger exactly the speed.
  for (int i = -180; i <= 180; i += 7) {
    c = direction_command(i * kDeg, 0.7, r);
    EXPECT_LE(std::abs(c.forward), 0.7 + 1e-12);
    EXPECT_LE(std::abs(c.side), 0.7 + 1e-12);
    EXPECT_NEAR(std::max(std::abs(c.forward), std::abs(c.side)), 0.7, 1e-12) << i;
    EXPECT_NEAR(wrap_angle(std::atan2(c.side * r, c.forward) - i * kDeg), 0.0, 1e-9) << i;
  }
  EXPECT_TRUE(direction_command(1.0, 0.0, r).stopped());
}

TEST(GoToTargetGeometry, SpeedRampsDownWithDistance) {
  const GoToTargetParams p = defaults();
  EXPECT_DOUBLE_EQ(approach_speed(5.0, p), 1.0);
  EXPECT_DOUBLE_EQ(approach_speed(p.slow_down_distance, p), 1.0);
  const double half = approach_speed(0.5 * p.slow_down_distance, p);
  EXPECT_NEAR(half, std::max(0.5, p.min_speed), 1e-12);
  EXPECT_LT(half, 1.0);
  // Monotone non-increasing as the target comes closer, never below min_speed until arrival.
  double last = 1.0;
  for (double d = p.slow_down_distance; d > p.position_tolerance; d -= 0.01) {
    const double s = approach_speed(d, p);
    EXPECT_LE(s, last + 1e-12);
    EXPECT_GE(s, p.min_speed);
    last = s;
  }
  EXPECT_EQ(approach_speed(0.5 * p.position_tolerance, p), 0.0);
}

TEST(GoToTargetGeometry, TurnsTowardTargetFarAndFinalHeadingNear) {
  const GoToTargetParams p = defaults();
  const double bearing = 60.0 * kDeg, final_error = -40.0 * kDeg;
  EXPECT_DOUBLE_EQ(heading_error_toward(p.far_distance + 1.0, bearing, final_error, p), bearing);
  EXPECT_DOUBLE_EQ(heading_error_toward(0.5 * p.near_distance, bearing, final_error, p), final_error);
  EXPECT_DOUBLE_EQ(heading_error_toward(0.5 * p.near_distance, bearing, std::nullopt, p), 0.0);
  const double mid = heading_error_toward(0.5 * (p.near_distance + p.far_distance), bearing, final_error, p);
  EXPECT_NEAR(mid, 0.5 * (bearing + final_error), 1e-12);
  // The final heading error wraps: 350 deg to the left is 10 deg to the right.
  EXPECT_NEAR(heading_error_toward(0.0, 0.0, 350.0 * kDeg, p), -10.0 * kDeg, 1e-12);

  EXPECT_NEAR(turn_command(0.1, false, p), std::min(p.max_turn, p.turn_gain * 0.1), 1e-12);
  EXPECT_DOUBLE_EQ(turn_command(10.0, false, p), p.max_turn);
  EXPECT_DOUBLE_EQ(turn_command(-10.0, false, p), -p.max_turn);
  EXPECT_LE(p.max_turn, 1.0);
  // In place a tiny error still turns at min_turn (toward it); walking it does not.
  EXPECT_DOUBLE_EQ(turn_command(-0.01, true, p), -p.min_turn);
  EXPECT_NEAR(turn_command(-0.01, false, p), -0.01 * p.turn_gain, 1e-12);
}

TEST(GoToTargetGeometry, CommandWalksAtTheTargetWhileTurning) {
  const GoToTargetParams p = defaults();
  // 3 m away, 90 degrees to the left: a side step to the left, turning left; the turn is hard, so the
  // step is slowed by turn_slow_down in proportion.
  WalkCommand c = command_toward(at(kPi / 2, 3.0), std::nullopt, kRatio, p);
  EXPECT_NEAR(c.forward, 0.0, 1e-9);
  EXPECT_GT(c.turn, 0.0);
  EXPECT_NEAR(c.side, 1.0 - p.turn_slow_down * std::abs(c.turn) / p.max_turn, 1e-9);
  EXPECT_LT(c.side, 1.0);
  // Straight ahead and far: full speed, no turn.
  c = command_toward(at(0.0, 3.0), std::nullopt, kRatio, p);
  EXPECT_NEAR(c.forward, 1.0, 1e-12);
  EXPECT_NEAR(c.turn, 0.0, 1e-12);
  // Behind (to the right side): walks backward-right, turns right (clockwise).
  c = command_toward(at(-150.0 * kDeg, 3.0), std::nullopt, kRatio, p);
  EXPECT_LT(c.forward, 0.0);
  EXPECT_LT(c.side, 0.0);
  EXPECT_LT(c.turn, 0.0);
  // Near, with a final heading to the right: turns right although the target is to the left.
  c = command_toward(at(kPi / 2, 0.3 * p.near_distance), -1.0, kRatio, p);
  EXPECT_GT(c.side, 0.0);
  EXPECT_LT(c.turn, 0.0);
  EXPECT_LT(c.side, 1.0);  // slowed down
  // Within the position tolerance: no translation, turning in place toward the final heading.
  c = command_toward(at(0.3, 0.5 * p.position_tolerance), 0.5, kRatio, p);
  EXPECT_EQ(c.forward, 0.0);
  EXPECT_EQ(c.side, 0.0);
  EXPECT_GT(c.turn, 0.0);
  // Holding a position: no translation even though the estimate is 0.2 m away.
  c = command_toward(at(0.0, 0.2), 0.5, kRatio, p, /*hold_position=*/true);
  EXPECT_EQ(c.forward, 0.0);
  EXPECT_EQ(c.side, 0.0);
}

TEST(GoToTargetGeometry, Arrival) {
  const GoToTargetParams p = defaults();
  EXPECT_TRUE(arrived(0.5 * p.position_tolerance, std::nullopt, p));
  EXPECT_FALSE(arrived(1.5 * p.position_tolerance, std::nullopt, p));
  EXPECT_TRUE(arrived(0.5 * p.position_tolerance, 0.5 * p.heading_tolerance, p));
  EXPECT_FALSE(arrived(0.5 * p.position_tolerance, 1.5 * p.heading_tolerance, p));
  EXPECT_TRUE(arrived(0.0, 2.0 * kPi + 0.5 * p.heading_tolerance, p));  // wrapped
}

TEST(GoToTargetGeometry, SetRulesWithAllSets) {
  const GoToTargetParams p = defaults();
  const std::vector<std::string> all{"initial", "positioning", "sprint"};
  EXPECT_DOUBLE_EQ(p.sprint_bearing, 15.0 * kDeg);
  EXPECT_DOUBLE_EQ(p.positioning_ball_distance, 0.8);
  // Straight ahead and far: sprint; 20 degrees off: initial; near: not sprint.
  EXPECT_EQ(choose_walk_set(10.0 * kDeg, 3.0, std::nullopt, "initial", all, p), "sprint");
  EXPECT_EQ(choose_walk_set(-14.0 * kDeg, 3.0, 5.0, "initial", all, p), "sprint");
  EXPECT_EQ(choose_walk_set(20.0 * kDeg, 3.0, std::nullopt, "initial", all, p), "initial");
  EXPECT_EQ(choose_walk_set(0.0, 0.5 * p.near_distance, std::nullopt, "initial", all, p), "initial");
  // Within 0.8 m of the ball: positioning, whatever the bearing.
  EXPECT_EQ(choose_walk_set(0.0, 3.0, 0.7, "initial", all, p), "positioning");
  EXPECT_EQ(choose_walk_set(90.0 * kDeg, 3.0, 0.7, "initial", all, p), "positioning");
  EXPECT_EQ(choose_walk_set(0.0, 3.0, 0.9, "initial", all, p), "sprint");
}

// Hysteresis: a sprint goes on to sprint_exit_bearing, positioning to positioning_exit_distance; from
// another set the entry thresholds hold.
TEST(GoToTargetGeometry, SetRulesHaveHysteresis) {
  const GoToTargetParams p = defaults();
  const std::vector<std::string> all{"initial", "positioning", "sprint"};
  EXPECT_GT(p.sprint_exit_bearing, p.sprint_bearing);
  EXPECT_GT(p.positioning_exit_distance, p.positioning_ball_distance);
  const double between = 0.5 * (p.sprint_bearing + p.sprint_exit_bearing);
  EXPECT_EQ(choose_walk_set(between, 3.0, std::nullopt, "sprint", all, p), "sprint");
  EXPECT_EQ(choose_walk_set(-between, 3.0, std::nullopt, "sprint", all, p), "sprint");
  EXPECT_EQ(choose_walk_set(between, 3.0, std::nullopt, "initial", all, p), "initial");
  EXPECT_EQ(choose_walk_set(p.sprint_exit_bearing + 0.01, 3.0, std::nullopt, "sprint", all, p), "initial");
  const double ball = 0.5 * (p.positioning_ball_distance + p.positioning_exit_distance);
  EXPECT_EQ(choose_walk_set(0.0, 3.0, ball, "positioning", all, p), "positioning");
  EXPECT_EQ(choose_walk_set(0.0, 3.0, ball, "sprint", all, p), "sprint");
  EXPECT_EQ(choose_walk_set(0.0, 3.0, p.positioning_exit_distance + 0.01, "positioning", all, p), "sprint");
  Parameters params = load_agent_parameters(0);
  params.set("behavior.go_to_target.sprint_exit_bearing_deg", 10.0);  // below sprint_bearing_deg
  EXPECT_THROW(GoToTargetParams::from(params), ParameterError);
}

TEST(GoToTargetGeometry, SetRulesNeverNameAMissingSet) {
  const GoToTargetParams p = defaults();
  const std::vector<std::string> only_initial{"initial"};
  EXPECT_EQ(choose_walk_set(0.0, 3.0, std::nullopt, "initial", only_initial, p), "initial");
  EXPECT_EQ(choose_walk_set(0.0, 3.0, 0.1, "initial", only_initial, p), "initial");
  const std::vector<std::string> with_sprint{"initial", "sprint"};
  EXPECT_EQ(choose_walk_set(0.0, 3.0, 0.1, "initial", with_sprint, p),
            "sprint");  // no positioning: the next rule
  const std::vector<std::string> with_positioning{"initial", "positioning"};
  EXPECT_EQ(choose_walk_set(0.0, 3.0, std::nullopt, "initial", with_positioning, p), "initial");
  EXPECT_EQ(choose_walk_set(0.0, 3.0, 0.1, "initial", with_positioning, p), "positioning");
  EXPECT_EQ(choose_walk_set(0.0, 3.0, std::nullopt, "initial", {}, p), "initial");
}

TEST(GoToTargetGeometry, ParametersAreChecked) {
  Parameters params = load_agent_parameters(0);
  params.set("behavior.go_to_target.far_distance_m", 0.1);  // below near_distance_m
  EXPECT_THROW(GoToTargetParams::from(params), ParameterError);
  params = load_agent_parameters(0);
  params.set("behavior.go_to_target.min_speed", 1.5);
  EXPECT_THROW(GoToTargetParams::from(params), ParameterError);
  params = load_agent_parameters(0);
  params.set("behavior.go_to_target.position_tolerance_m", 0.0);
  EXPECT_THROW(GoToTargetParams::from(params), ParameterError);
}

// The behaviour from given poses: walks, stands and reports done when there, holds against jitter.
bool is_stop(const MotionRequest& m) { return m.kind == MotionRequest::Kind::Stand; }

struct Scene {
  GameInfo game;
  BodyState body;
  SelfPose self;
  BallEstimate ball;
  Players players;
  MotionStatus motion{false, false, true, "initial", kRatio};
  BehaviorInput input() const { return BehaviorInput{game, body, self, ball, players, motion}; }
};

TEST(GoToTargetBehavior, WalksThenStandsAtTheTarget) {
  const Parameters params = load_agent_parameters(0);
  GoToTarget go(params, {"initial", "sprint", "positioning"});
  const GoToTargetParams& p = go.params();
  go.set_target(Eigen::Vector2d(2.0, 0.0), 0.0);
  Scene s;
  s.self.position = Eigen::Vector2d(-1.0, 0.0);
  s.self.heading = 0.0;
  BehaviorOutput out;
  EXPECT_FALSE(go.execute(s.input(), out));
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Walk);
  EXPECT_NEAR(out.motion.walk.forward, 1.0, 1e-9);
  EXPECT_NEAR(out.motion.walk.side, 0.0, 1e-9);
  EXPECT_EQ(out.motion.walk.set, "sprint");
  // The ball near: positioning.
  s.ball.known = true;
  s.ball.position = Eigen::Vector2d(-0.5, 0.0);
  EXPECT_FALSE(go.execute(s.input(), out));
  EXPECT_EQ(out.motion.walk.set, "positioning");
  s.ball.known = false;
  // At the target but 30 degrees off the final heading: turns in place to the right.
  s.self.position = Eigen::Vector2d(2.0 + 0.5 * p.position_tolerance, 0.0);
  s.self.heading = 30.0 * kDeg;
  EXPECT_FALSE(go.execute(s.input(), out));
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Walk);
  EXPECT_EQ(out.motion.walk.forward, 0.0);
  EXPECT_LT(out.motion.walk.turn, 0.0);
  EXPECT_EQ(out.motion.walk.set, "initial");
  // Turned: done, standing.
  s.self.heading = 0.5 * p.heading_tolerance;
  EXPECT_TRUE(go.execute(s.input(), out));
  EXPECT_TRUE(is_stop(out.motion));
  // Localization jitter inside the resume zone keeps it standing; beyond, it walks again.
  s.self.position = Eigen::Vector2d(2.0 - 0.9 * p.resume_distance, 0.0);
  s.self.heading = 0.9 * p.resume_heading;
  EXPECT_TRUE(go.execute(s.input(), out));
  EXPECT_TRUE(is_stop(out.motion));
  s.self.position = Eigen::Vector2d(2.0 - 1.5 * p.resume_distance, 0.0);
  EXPECT_FALSE(go.execute(s.input(), out));
  EXPECT_FALSE(is_stop(out.motion));
  EXPECT_GT(out.motion.walk.forward, 0.0);
  EXPECT_LT(out.motion.walk.forward, 1.0);  // slowed down near the target
}

// Stop asks Stand and is done when the motion layer stands, not before.
TEST(GoToTargetBehavior, StopAsksStandUntilStanding) {
  Stop stop;
  Scene s;
  BehaviorOutput out;
  s.motion.stepping = true;
  s.motion.standing = false;
  EXPECT_FALSE(stop.execute(s.input(), out));
  EXPECT_TRUE(is_stop(out.motion));
  s.motion.stepping = false;
  s.motion.busy = true;  // the stand skill playing
  EXPECT_FALSE(stop.execute(s.input(), out));
  s.motion.busy = false;
  s.motion.standing = true;
  EXPECT_TRUE(stop.execute(s.input(), out));
  EXPECT_TRUE(is_stop(out.motion));
}

// The side fraction comes from the walk set's own side/forward ratio: at 45 degrees a set whose side step
// is a third of its forward step steps sideways at the full fraction and forward at a third.
TEST(GoToTargetGeometry, DirectionUsesTheSetsStepRatio) {
  const WalkCommand c = direction_command(kPi / 4, 1.0, 1.0 / 3.0);
  EXPECT_NEAR(c.side, 1.0, 1e-12);
  EXPECT_NEAR(c.forward, 1.0 / 3.0, 1e-12);
  const WalkCommand even = direction_command(kPi / 4, 1.0, 1.0);
  EXPECT_NEAR(even.side, 1.0, 1e-12);
  EXPECT_NEAR(even.forward, 1.0, 1e-12);
}

}  // namespace
}  // namespace kicklab::agent
