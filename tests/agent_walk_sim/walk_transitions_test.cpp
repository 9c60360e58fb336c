// The walk's transitions on the embedded simulator (issue 6, "Acceptance"): stopping from full speed, and
// switching between parameter sets while walking, without falling, for every robot type over seeded runs;
// and a fall while walking is detected and followed by the get-up. (The acceptance's random-target course
// is tests/agent_behavior's RandomTargetCourseSim: goToTarget over 60 s, 10 seeds per type.)
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>

#include "agent/motion/walk/walk_sets.hpp"
#include "temp_file.hpp"
#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {
namespace {

constexpr int kSeeds = 10;

WalkRunConfig scripted(int type, std::uint64_t seed, std::vector<WalkSegment> segments) {
  WalkRunConfig c;
  c.robot_type = type;
  c.seed = seed;
  double total = 0.0;
  for (const auto& s : segments) total += s.duration;
  c.duration = total;
  c.start_spread = 0.5;
  c.heading_spread_deg = 30.0;
  c.settle_spread = 0.3;
  c.task = [segments] { return std::make_unique<ScriptedWalk>(segments); };
  return c;
}

agent::WalkCommand full(double forward, double side, double turn, const std::string& set = "initial") {
  agent::WalkCommand c{forward, side, turn, set};
  return c;
}

class WalkTransitions : public ::testing::TestWithParam<int> {};

// Full speed forward for 5 s, then a stop: no fall; the slowing steps (stop_step_fraction) carry the robot
// less than a metre on, and from 3.5 s after the stop command (steps decayed, cool-down, stand) the torso
// stays within a few centimetres.
TEST_P(WalkTransitions, StopsFromFullSpeed) {
  const int type = GetParam();
  constexpr double kWalk = 5.0, kStand = 5.0, kSettled = 3.5;
  double worst_drift = 0.0, worst_run_on = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    WalkRunConfig c = scripted(type, seed, {{kWalk, full(1.0, 0.0, 0.0)}});
    c.duration = kWalk + kStand;  // the script ends: the behaviour asks for the stand
    const WalkRunResult r = run_walk(c);
    EXPECT_FALSE(r.fell) << "type " << type << " seed " << seed << ": fell at " << r.fall_time << " s";
    ASSERT_FALSE(r.track.empty());
    EXPECT_GT(forward_distance(r, 0.0, kWalk), 0.15) << "type " << type << " seed " << seed;  // type 3: slow
    const double run_on = forward_distance(r, kWalk, kWalk + kStand);
    EXPECT_LT(run_on, 1.0) << "type " << type << " seed " << seed;
    const double drift = std::hypot(forward_distance(r, kWalk + kSettled, kWalk + kStand),
                                    side_distance(r, kWalk + kSettled, kWalk + kStand));
    EXPECT_LT(drift, 0.03) << "type " << type << " seed " << seed << ": still moving after the stop";
    worst_drift = std::max(worst_drift, drift);
    worst_run_on = std::max(worst_run_on, run_on);
  }
  std::printf("type %d: stopped from full speed in %d seeds, ran on at most %.2f m, then drifted %.3f m\n", type,
              kSeeds, worst_run_on, worst_drift);
}

// Walking forward while the set changes initial -> sprint -> positioning -> initial (each blended in) and
// turning meanwhile: no fall, and still making progress.
TEST_P(WalkTransitions, SwitchesParameterSets) {
  const int type = GetParam();
  const agent::walk::WalkSets sets = agent::walk::load_walk_sets(type);
  ASSERT_TRUE(sets.count("sprint") == 1 && sets.count("positioning") == 1) << "data/params/walk lacks a set";
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const WalkRunResult r = run_walk(scripted(type, seed,
                                              {{3.0, full(1.0, 0.0, 0.0, "initial")},
                                               {3.0, full(1.0, 0.0, 0.0, "sprint")},
                                               {3.0, full(1.0, 0.3, 0.3, "positioning")},
                                               {3.0, full(1.0, 0.0, -0.3, "sprint")},
                                               {3.0, full(0.5, -0.5, 0.0, "initial")}}));
    EXPECT_FALSE(r.fell) << "type " << type << " seed " << seed << ": fell at " << r.fall_time << " s";
    // Mostly forward for 15 s: at least 0.3 m from the start (type 3, on the release's slow set, makes ~0.6).
    EXPECT_GT((r.track.back().position - r.track.front().position).norm(), 0.3) << "type " << type << " seed "
                                                                                << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(AllTypes, WalkTransitions, ::testing::Range(0, 5),
                         [](const auto& info) { return "Type" + std::to_string(info.param); });

// A walk made to fall (a layer with an absurd side shift): the fall is detected, the get-up follows, and
// the robot is upright again within the run.
TEST(WalkFall, FallWhileWalkingIsFollowedByTheGetUp) {
  const kicklab::testing::TempFile layer("walk_fall_layer.toml", "shift_amount = 120.0\nstep_height = 60.0\n");
  WalkRunConfig c = scripted(0, 1, {{3.0, full(1.0, 0.0, 0.0)}});
  c.duration = 15.0;  // 3 s of walking, then the stand (and whatever get-ups it takes)
  c.walk_files = {layer.path()};
  c.stop_after_fall = false;
  const WalkRunResult r = run_walk(c);
  ASSERT_TRUE(r.fell) << "the absurd layer did not make the robot fall";
  EXPECT_GE(r.getups_started, 1);
  bool upright_after = false;
  for (const WalkSample& s : r.track) {
    if (s.time > r.fall_time + 1.0 && s.up_z > 0.95 && s.torso_height > 0.25) upright_after = true;
  }
  EXPECT_TRUE(upright_after) << "fell at " << r.fall_time << " s and never stood up again";
  std::printf("fell at %.2f s, %d get-ups started\n", r.fall_time, r.getups_started);
}

}  // namespace
}  // namespace kicklab::tasks
