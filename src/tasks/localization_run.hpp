#pragma once
// The world model's accuracy on the embedded simulator against its ground truth (issue 5): one kicklab
// agent with rcssserver3d's vision noise on, moved about the field along a scripted path at walking speed
// while it scans with its head, and a ball placed at up to 5 m; every vision cycle compares its SelfPose and
// BallEstimate with the simulator's torso and ball positions.
// The walk engine does not exist yet, so the robot is carried along the path by trainer commands each cycle
// ((agent (unum 1)(team Left)(move x y z rot))), and the commanded motion is handed to the world model as the
// Odometry a walk would report. The agent is a small in-process agent around agent::WorldModel (parse,
// update, hold every joint, scan with the head), or kicklab's full agent::Agent (full_agent).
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
  // The scenario (not agent tunables): the head scans hj1 = amplitude sin(2 pi t / period) under P control,
  // and the ball is put every ball_period s at 1..ball_max_distance m in front of the robot, rolling at up
  // to ball_max_speed.
  double head_scan_amplitude = 1.5;  // rad
  double head_scan_period = 4.0;     // s
  double head_gain = 8.0;            // 1/s: joint velocity per rad of error
  double ball_period = 4.0;          // s
  double ball_max_distance = 4.5;    // m
  double ball_max_speed = 1.0;       // m/s
  double warmup = 1.0;               // s of moving before errors count
  // The odometry handed to the world model is the commanded motion times these (a walk's odometry is
  // biased: 1.0 = exact).
  double odometry_translation_scale = 1.0;
  double odometry_rotation_scale = 1.0;
  std::vector<std::filesystem::path> param_files;  // agent parameter overlays (core/parameters.hpp)
  // true: the player is kicklab's full agent::Agent (its behaviour beams it and scans with the head; it
  // reports the walk's odometry, zero until a walk exists, so the world model follows the carried robot
  // by vision alone). false: the small in-process agent above, which hands the commanded motion to the
  // world model as odometry.
  bool full_agent = true;
};

struct LocalizationRunResult {
  std::vector<double> position_errors;  // m, one per vision cycle after the first second
  std::vector<double> heading_errors;   // rad
  std::vector<double> ball_errors;      // m, vision cycles with the ball seen within 5 m
  double position_median = 0.0, position_p95 = 0.0, heading_median = 0.0, ball_median = 0.0;
  double ball_p95 = 0.0;
  double localized_fraction = 0.0;  // of the counted vision cycles with SelfPose::localized
  double seconds_simulated = 0.0;
};

LocalizationRunResult run_localization(const LocalizationRunConfig& config);

}  // namespace kicklab::tasks
