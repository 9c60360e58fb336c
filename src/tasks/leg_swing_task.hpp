#pragma once
// The "leg-swing" optimization task, the framework's simulator-backed example (issue 7): a kicklab Nao
// stands on the field with the ball before its right foot and swings its right leg once, a keyframe skill
// (data/opt/tasks/leg_swing.skl) played through the agent's own skill player and joint PID controller.
// Two parameters are searched, the skill's $leg_swing.<name> values: swing_scale (the joint controller's
// gain factor during the swing, i.e. its speed) and forward_deg (the swing's hip pitch target, degrees,
// the skill language's unit). Fitness = the distance (m, on the
// ground plane) the ball moved from where it was placed to where it is `roll_time_s` after the swing.
// A fall (the torso tilted beyond fall_tilt_deg at any time of the trial) is a failure: success = false
// and value = 0, so optimizers that do not know about failure (CMA-ES) count a fall as no kick at all.
//
// Seed: the ball is placed at its nominal spot plus a seeded offset (uniform in +-ball_spread_m in x and
// y), and the simulator and agent take the seed (vision noise). The physics is deterministic, so the ball
// offset is what makes trials of one candidate differ.
//
// [settings] of the task file (every key required; unknown key = OptError naming the file):
//   robot_type       0..4
//   skill_file       the swing's skill file, relative to the data folder (opt/tasks/leg_swing.skl)
//   start_x, start_y m, where the robot stands (facing +x)
//   settle_time_s    s the robot stands (the agent's crouched stand) before the ball is placed
//   ball_time_s      s between placing the ball and the start of the swing
//   ball_ahead_m, ball_side_m   the ball's nominal spot relative to the torso (forward, left)
//   ball_spread_m    the seeded offset's half-width
//   roll_time_s      s after the swing before the ball's distance is measured
//   fall_tilt_deg    torso tilt from vertical beyond which the robot has fallen
//   [settings.skill] numbers the skill reads as $leg_swing.<key> (times, scales, the weight shift ...)
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agent/core/parameters.hpp"
#include "opt/task_file.hpp"
#include "robot/model.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::tasks {

struct LegSwingSettings {
  int robot_type = 0;
  std::filesystem::path skill_file;  // absolute (resolved against the data folder)
  double start_x = 0.0, start_y = 0.0;
  double settle_time_s = 0.0;
  double ball_time_s = 0.0;
  double ball_ahead_m = 0.0, ball_side_m = 0.0, ball_spread_m = 0.0;
  double roll_time_s = 0.0;
  double fall_tilt_deg = 0.0;
  std::map<std::string, double> skill;  // [settings.skill]

  // The task file's [settings]; OptError naming `origin` and the key.
  static LegSwingSettings from_toml(const toml::table& settings, const std::string& origin,
                                    const std::filesystem::path& data_dir = {});
};

// What one trial measured (the test and the bench read more than the outcome).
struct LegSwingResult {
  double distance = 0.0;  // m the ball moved
  bool fell = false;
  double swing_s = 0.0;   // s of simulated time the swing skill took
  double fall_s = 0.0;    // when it fell: s of simulated time from the start of the swing (< 0: before it)
};

class LegSwingTask : public OptimizationTask {
 public:
  // `parameters`: the search space's names in order; each must be one the skill reads as
  // $leg_swing.<name> (checked when the skill is loaded, in the constructor).
  LegSwingTask(LegSwingSettings settings, std::vector<std::string> parameters,
               std::filesystem::path data_dir = {});
  std::string_view name() const override { return "leg-swing"; }
  opt::TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) override;
  std::string format_params(const opt::SearchSpace& space, const std::vector<double>& x) const override;

  LegSwingResult run(const std::vector<double>& x, std::uint64_t seed);

 private:
  agent::Parameters skill_parameters(const std::vector<double>& x) const;

  LegSwingSettings settings_;
  std::vector<std::string> parameters_;
  std::filesystem::path data_dir_;
  robot::RobotModel model_;
  agent::Parameters agent_params_;
};

std::unique_ptr<OptimizationTask> make_leg_swing_task(const opt::TaskFile& file);

}  // namespace kicklab::tasks
