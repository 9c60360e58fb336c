#pragma once
// The world model's accuracy on the embedded simulator against its ground truth (issue 5): one kicklab
// agent with rcssserver3d's vision noise on, moved about the field along a scripted path at walking speed
// while it scans with its head, and a ball placed at up to 5 m; every vision cycle compares its SelfPose and
// BallEstimate with the simulator's torso and ball positions.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace kicklab::tasks {

struct LocalizationRunConfig {
  int robot_type = 0;
  double seconds = 60.0;  // simulated time of the path
  double speed = 0.4;     // m/s along the path (about a walk's speed)
  std::uint64_t seed = 1;
  bool noise = true;      // rcssserver3d's vision noise
  std::filesystem::path data_dir;
};

struct LocalizationRunResult {
  std::vector<double> position_errors;  // m, one per vision cycle after the first second
  std::vector<double> heading_errors;   // rad
  std::vector<double> ball_errors;      // m, vision cycles with the ball seen within 5 m
  double position_median = 0.0, position_p95 = 0.0, heading_median = 0.0, ball_median = 0.0;
  double seconds_simulated = 0.0;
};

LocalizationRunResult run_localization(const LocalizationRunConfig& config);

}  // namespace kicklab::tasks
