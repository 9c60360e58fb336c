#pragma once
// The "drive-ball-to-goal" walk optimization task (issue 9; UT Austin Villa 2011, paper 001 section 4.2, its
// driveBallToGoal2): a kicklab Nao starts at a seeded position and orientation around the ball and dribbles
// it toward the goal with the Dribble behaviour for duration_s; GoToTarget and Dribble switch to the
// "positioning" set within 0.8 m of the ball (behavior.go_to_target.positioning_ball_distance_m), so the
// candidate, a layer of walk parameters on `learned_set` (the positioning set), is walked around and
// through the ball while the goToTarget and sprint sets (the others of `walk_sets`) stay fixed.
//
// A trial: the ball at rest at (ball_x, ball_y); the robot start_distance_m (uniform in the range) from it
// at a uniform bearing, facing a uniform heading; fitness = the ball's distance to the target (target_x,
// target_y: the opponent goal's centre) at the start minus at the end (m, ground truth), minus
// fall_penalty_m for a fall (the run ends 1 s after it). Success: no fall.
//
// [settings] (every key required, unknown keys are OptErrors naming the file): robot_type, learned_set,
// walk_sets, duration_s, ball_x, ball_y, target_x, target_y, start_distance_m ([min, max]), settle_time_s,
// fall_penalty_m, noise; optional: held_layers (as go_to_target_task.hpp's).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "opt/task_file.hpp"
#include "tasks/opt_task.hpp"
#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {

struct DriveBallSettings {
  int robot_type = 0;
  std::string learned_set = "positioning";
  std::vector<std::string> walk_sets;
  std::map<std::string, std::string> held_layers;  // held set -> its layer (an earlier stage's result)
  double duration_s = 0.0;
  Eigen::Vector2d ball = Eigen::Vector2d::Zero(), target = Eigen::Vector2d::Zero();
  std::array<double, 2> start_distance_m{};
  double settle_time_s = 0.0, fall_penalty_m = 0.0;
  bool noise = true;

  static DriveBallSettings from_toml(const toml::table& settings, const std::string& origin);
};

struct DriveBallStart {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // field frame
  double heading_deg = 0.0;                            // 0 = facing +x
};
// The seeded start around the ball.
DriveBallStart drive_ball_start(const DriveBallSettings& settings, std::uint64_t seed);

struct DriveBallResult {
  double fitness = 0.0;
  double progress_m = 0.0;  // the ball's distance to the target at the start minus at the end
  bool fell = false;
  DriveBallStart start;
  WalkRunResult walk;
};

class DriveBallTask : public OptimizationTask {
 public:
  // `parameters`: walk parameter keys, checked with their `initial` values (OptError as GoToTargetTask).
  DriveBallTask(DriveBallSettings settings, std::vector<std::string> parameters, const std::vector<double>& initial,
                std::filesystem::path data_dir = {});
  std::string_view name() const override { return "drive-ball-to-goal"; }
  opt::TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) override;
  std::string format_params(const opt::SearchSpace& space, const std::vector<double>& x) const override;
  DriveBallResult run(const std::vector<double>& x, std::uint64_t seed) const;
  const DriveBallSettings& settings() const { return settings_; }

 private:
  std::string walk_layer(const std::vector<double>& x) const;

  DriveBallSettings settings_;
  std::vector<std::string> parameters_;
  std::filesystem::path data_dir_;
};

std::unique_ptr<DriveBallTask> make_drive_ball_task(const opt::TaskFile& file);

}  // namespace kicklab::tasks
