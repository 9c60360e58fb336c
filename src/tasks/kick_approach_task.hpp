#pragma once
// The "kick-approach" optimization task (paper 001 section 5.2): the ball rests at a spot, a kicklab Nao
// starts on a half circle behind it (the side away from the target) and runs the KickBall behaviour
// (agent/behavior/kick_ball.hpp): choose a kick, approach, kick toward the target. Each trial is
// `approaches` such attempts from angles spread evenly over `arc_deg` behind the ball (ten over 180
// degrees in the paper; the ends of the arc are beside the ball), each from a fresh scene.
//
// Per approach (ground truth of the simulator):
//   value = the ball's displacement from its spot projected on the ball -> target direction (m), once the
//           ball has stopped (moved less than stop_distance_m in the last stop_window_s, or roll_timeout_s
//           after the kick's skill started);
//   value = -1 (the paper's penalty) when the robot fell (torso beyond fall_tilt_deg from vertical) at any
//           time of the attempt, ran into the ball (the ball moved more than touch_distance_m from its spot
//           before the kick's skill started playing), or the kick's skill did not start within
//           kick_timeout_s of the approach's start (the paper's ten seconds).
// Fitness = the mean over the approaches; success = no approach was penalized.
//
// Searched: agent parameters by their full names (the kicks' "kick_ik.<name>.*" of
// data/agent/defaults/kick_ik.toml: waypoints, the speed through the curve, the ball offset the approach
// aims at; or any other declared agent parameter); the candidate reaches the agent as its parameter
// overlay (AgentConfig::param_overlay), so the kick skill, the IK reach test and the approach all read it.
//
// Seeds: approach i of a trial with seed s runs the simulator and agent (vision noise) on a seed mixed
// from (s, i), and its start gets a seeded offset (uniform in +-start_spread_m, +-heading_spread_deg).
//
// [settings] (every key required unless marked; unknown key = OptError naming the file and line):
//   robot_type                 0..4
//   ball_x, ball_y             m, the ball's spot (field frame)
//   target_x, target_y         m, where the ball should go
//   radius_m                   m, the start circle's radius around the ball
//   approaches                 attempts per trial (>= 1)
//   arc_deg                    the angles' spread behind the ball (0..360)
//   start_spread_m, heading_spread_deg   seeded offsets of each start
//   settle_time_s              s standing at the start before the behaviour begins
//   kick_timeout_s             s to start the kick (paper: 10)
//   roll_timeout_s             s after the kick's start at most until the ball counts as stopped
//   stop_distance_m, stop_window_s       the ball has stopped: moved less than this in that long
//   touch_distance_m           the ball moved this much before the kick: the robot ran into it
//   fall_tilt_deg              torso tilt from vertical beyond which the robot has fallen
//   noise                      (optional, default true) vision and beam noise
//   kicks                      (optional) the kicks the behaviour may choose, by name (default: all)
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "opt/task_file.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::tasks {

struct KickApproachSettings {
  int robot_type = 0;
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
  int approaches = 0;
  double arc_deg = 0.0;
  double start_spread_m = 0.0;
  double heading_spread_deg = 0.0;
  double settle_time_s = 0.0;
  double kick_timeout_s = 0.0;
  double roll_timeout_s = 0.0;
  double stop_distance_m = 0.0;
  double stop_window_s = 0.0;
  double touch_distance_m = 0.0;
  double fall_tilt_deg = 0.0;
  bool noise = true;
  std::vector<std::string> kicks;  // empty: all

  // The task file's [settings]; OptError naming `origin` (and the line) and the key.
  static KickApproachSettings from_toml(const toml::table& settings, const std::string& origin);
};

// The start angle (rad, field frame, from the ball) of approach i of n: spread over arc_deg centred on the
// direction from the target through the ball (straight behind the ball for n = 1).
double approach_angle(const KickApproachSettings& s, int i);

struct ApproachResult {
  double angle = 0.0;          // rad: where the robot started from (field frame, seen from the ball)
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  // m, the robot's start
  bool fell = false;
  bool ran_into = false;
  bool timed_out = false;      // no kick within kick_timeout_s
  bool kicked = false;         // the kick's skill started
  std::string kick;            // the kick chosen last (name)
  double time_to_kick = -1.0;  // s from the approach's start to the kick's skill starting
  double toward = 0.0;         // m, the ball's displacement toward the target
  double lateral = 0.0;        // m, to the left of the ball -> target direction
  double value = 0.0;          // toward, or -1 when penalized
  double duration = 0.0;       // s of simulated time of the attempt
};

struct KickApproachResult {
  std::vector<ApproachResult> approaches;
  double fitness = 0.0;  // mean of the values
  bool success = true;   // none penalized
};

class KickApproachTask : public OptimizationTask {
 public:
  // `parameters`: the search space's names in order, each a declared agent parameter (OptError otherwise);
  // the kick list (data/kicks/ik_kicks.toml) and the kicks named in the settings are checked here too.
  KickApproachTask(KickApproachSettings settings, std::vector<std::string> parameters,
                   std::filesystem::path data_dir = {});
  std::string_view name() const override { return "kick-approach"; }
  opt::TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) override;
  // The candidate as an agent parameter layer (`name = value` lines): for --params.
  std::string format_params(const opt::SearchSpace& space, const std::vector<double>& x) const override;

  KickApproachResult run(const std::vector<double>& x, std::uint64_t seed) const;
  ApproachResult run_approach(const std::vector<double>& x, int index, std::uint64_t seed) const;
  const KickApproachSettings& settings() const { return settings_; }

 private:
  std::string overlay(const std::vector<double>& x) const;

  KickApproachSettings settings_;
  std::vector<std::string> parameters_;
  std::filesystem::path data_dir_;
  std::vector<std::string> walk_sets_;
};

std::unique_ptr<OptimizationTask> make_kick_approach_task(const opt::TaskFile& file);

}  // namespace kicklab::tasks
