// The walk on the embedded simulator (issue 6, "Acceptance"): for every robot type, 10 seeded runs each of
// walking forward, backward, sideways both ways and turning in place both ways at full command, with
// vision noise on and seeded start spots: no fall in any, and each moves the way it was asked by at least
// a margin. The thresholds are far under what `kicklab bench walk` measures (they catch a walk that goes
// the wrong way or barely moves, not a slow-down: speed is the benchmark's).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {
namespace {

constexpr int kSeeds = 10;
constexpr double kSeconds = 10.0;

struct Direction {
  const char* name;
  agent::WalkCommand command;
  // What 10 s must at least achieve: forward m, left m, counter-clockwise rad (0 = not checked).
  double min_forward, min_left, min_turn;
};

WalkRunConfig config_for(int type, std::uint64_t seed, const agent::WalkCommand& command) {
  WalkRunConfig c;
  c.robot_type = type;
  c.seed = seed;
  c.duration = kSeconds;
  c.start_spread = 0.5;
  c.heading_spread_deg = 30.0;
  c.settle_spread = 0.3;
  c.task = [command] {
    return std::make_unique<ScriptedWalk>(std::vector<WalkSegment>{{kSeconds, command}});
  };
  return c;
}

void walks(int type, const Direction& d) {
  double worst_forward = 1e9, worst_left = 1e9, worst_turn = 1e9;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const WalkRunResult r = run_walk(config_for(type, static_cast<std::uint64_t>(seed), d.command));
    const std::string what = "type " + std::to_string(type) + " " + d.name + " seed " + std::to_string(seed);
    EXPECT_FALSE(r.fell) << what << ": fell at " << r.fall_time << " s";
    const double forward = forward_distance(r, 0.0, kSeconds);
    const double left = side_distance(r, 0.0, kSeconds);
    const double turn = turned(r, 0.0, kSeconds);
    const double sign_f = d.min_forward < 0.0 ? -1.0 : 1.0;
    const double sign_l = d.min_left < 0.0 ? -1.0 : 1.0;
    const double sign_t = d.min_turn < 0.0 ? -1.0 : 1.0;
    if (d.min_forward != 0.0) {
      EXPECT_GE(sign_f * forward, std::abs(d.min_forward)) << what;
    }
    if (d.min_left != 0.0) {
      EXPECT_GE(sign_l * left, std::abs(d.min_left)) << what;
    }
    if (d.min_turn != 0.0) {
      EXPECT_GE(sign_t * turn, std::abs(d.min_turn)) << what;
    }
    worst_forward = std::min(worst_forward, sign_f * forward);
    worst_left = std::min(worst_left, sign_l * left);
    worst_turn = std::min(worst_turn, sign_t * turn);
  }
  std::printf("type %d %s, %d seeds: worst forward %.2f m, left %.2f m, turn %.0f deg in %.0f s\n", type, d.name,
              kSeeds, worst_forward, worst_left, worst_turn * 180.0 / std::numbers::pi, kSeconds);
}

constexpr double kDeg = std::numbers::pi / 180.0;
// One floor for every type: type 3 still walks on the release's slow defaults (0.04-0.05 m/s; the tuned
// types make 4-5 m forward in 10 s), so these only catch a walk that goes the wrong way or stalls.
const Direction kForward{"forward", {1.0, 0.0, 0.0}, 0.3, 0.0, 0.0};
const Direction kBackward{"backward", {-1.0, 0.0, 0.0}, -0.3, 0.0, 0.0};
const Direction kLeft{"left", {0.0, 1.0, 0.0}, 0.0, 0.15, 0.0};
const Direction kRight{"right", {0.0, -1.0, 0.0}, 0.0, -0.15, 0.0};
const Direction kTurnLeft{"turn left", {0.0, 0.0, 1.0}, 0.0, 0.0, 180.0 * kDeg};
const Direction kTurnRight{"turn right", {0.0, 0.0, -1.0}, 0.0, 0.0, -180.0 * kDeg};

class WalkDirections : public ::testing::TestWithParam<int> {};

TEST_P(WalkDirections, Forward) { walks(GetParam(), kForward); }
TEST_P(WalkDirections, Backward) { walks(GetParam(), kBackward); }
TEST_P(WalkDirections, SidewaysLeft) { walks(GetParam(), kLeft); }
TEST_P(WalkDirections, SidewaysRight) { walks(GetParam(), kRight); }
TEST_P(WalkDirections, TurnLeft) { walks(GetParam(), kTurnLeft); }
TEST_P(WalkDirections, TurnRight) { walks(GetParam(), kTurnRight); }

INSTANTIATE_TEST_SUITE_P(AllTypes, WalkDirections, ::testing::Range(0, 5),
                         [](const auto& info) { return "Type" + std::to_string(info.param); });

}  // namespace
}  // namespace kicklab::tasks
