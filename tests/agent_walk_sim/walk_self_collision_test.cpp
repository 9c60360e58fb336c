// The walk never makes the referee call a self-collision (rcssserver3d's FoulOnSelfCollisions: each one
// freezes the colliding parts' joints for a second, which in a game cost the type-3 players a stumble
// every few seconds): every walk set the agent plays with (all but ut_default, the release's reference
// set), of every robot type, over a 10 s course of seeded random commands (forward, sideways, turning and
// stops mixed) and a 10 s full-speed forward walk. The arms' walking posture (data/agent/defaults/walk.toml,
// shoulder roll) keeps the lower arms off the swinging thighs; this test is what catches a posture or a
// longer-armed robot type that brings them back.
#include <gtest/gtest.h>

#include <string>

#include "agent/motion/walk/walk_sets.hpp"
#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {
namespace {

constexpr double kSeconds = 10.0;

std::string pairs_of(const WalkRunResult& r) {
  std::string out;
  for (const std::string& p : r.self_collision_pairs) out += (out.empty() ? "" : ", ") + p;
  return out;
}

class WalkSelfCollision : public ::testing::TestWithParam<int> {};

TEST_P(WalkSelfCollision, NoSetOfTheTypeCollidesWithItself) {
  const int type = GetParam();
  for (const auto& [set, params] : agent::walk::load_walk_sets(type)) {
    if (set == "ut_default") continue;
    WalkRunConfig course;
    course.robot_type = type;
    course.seed = 7;
    course.duration = kSeconds;
    const std::vector<WalkSegment> segments = random_walk_segments(course.seed, kSeconds, set);
    course.task = [segments] { return std::make_unique<ScriptedWalk>(segments); };
    const WalkRunResult random = run_walk(course);
    EXPECT_EQ(random.self_collisions, 0) << "type " << type << " set " << set << " random commands: " << pairs_of(random);

    WalkRunConfig forward = course;
    const std::vector<WalkSegment> straight{{kSeconds, agent::WalkCommand{1.0, 0.0, 0.0, set}}};
    forward.task = [straight] { return std::make_unique<ScriptedWalk>(straight); };
    const WalkRunResult run = run_walk(forward);
    EXPECT_EQ(run.self_collisions, 0) << "type " << type << " set " << set << " forward: " << pairs_of(run);
    // It walked (a robot that stood still would collide with nothing).
    EXPECT_GT(forward_distance(run, 0.0, kSeconds), 0.3) << "type " << type << " set " << set;
  }
}

INSTANTIATE_TEST_SUITE_P(Types, WalkSelfCollision, ::testing::Values(0, 1, 2, 3, 4));

}  // namespace
}  // namespace kicklab::tasks
