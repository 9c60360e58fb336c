#pragma once
// Get-up trials on the embedded simulator (issue 5): a kicklab agent standing on the field is made to fall
// on its front or its back (seeded variations per trial), and its own behaviour must detect the fall and
// get up with the skill files' get-up. A trial succeeds when the robot stands upright again (torso up,
// head high, feet on the ground) and stays so for 1 s, within the time limit.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace kicklab::tasks {

enum class FallSide { Front, Back };

struct GetupTrialsConfig {
  int robot_type = 0;
  FallSide side = FallSide::Front;
  int trials = 20;
  std::uint64_t seed = 1;
  double time_limit = 10.0;  // s from lying (fall detected by the simulator's ground truth) to standing
  std::filesystem::path data_dir;
};

struct GetupTrialsResult {
  int trials = 0;
  int successes = 0;
  std::vector<double> times;  // s from lying to standing, successful trials only
  double median_time = 0.0;
  // The referee's self-collision fouls over every trial's get-up (each freezes the colliding joints for
  // 1 s in a game, which can keep a robot from getting up at all).
  int self_collisions = 0;
};

GetupTrialsResult run_getup_trials(const GetupTrialsConfig& config);

}  // namespace kicklab::tasks
