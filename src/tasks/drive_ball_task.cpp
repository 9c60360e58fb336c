#include "tasks/drive_ball_task.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "agent/behavior/dribble.hpp"
#include "tasks/go_to_target_task.hpp"
#include "tasks/task_settings.hpp"
#include "tasks/walk_course.hpp"

namespace kicklab::tasks {

DriveBallSettings DriveBallSettings::from_toml(const toml::table& t, const std::string& origin) {
  using namespace settings;
  check_keys(t,
             {"robot_type", "learned_set", "walk_sets", "duration_s", "ball_x", "ball_y", "target_x", "target_y",
              "start_distance_m", "settle_time_s", "fall_penalty_m", "noise", "held_layers"},
             "drive-ball-to-goal", origin);
  DriveBallSettings s;
  s.robot_type = settings::robot_type(t, origin);
  s.learned_set = text(t, "learned_set", origin);
  s.walk_sets = texts(t, "walk_sets", origin);
  if (std::find(s.walk_sets.begin(), s.walk_sets.end(), s.learned_set) == s.walk_sets.end()) {
    throw opt::OptError(origin + ": settings.walk_sets must include the learned set '" + s.learned_set +
                        "' (else the candidate is never walked)");
  }
  s.held_layers = settings::held_layers(t, s.walk_sets, s.learned_set, origin);
  s.duration_s = at_least(t, "duration_s", 1.0, origin);
  s.ball = Eigen::Vector2d(number(t, "ball_x", origin), number(t, "ball_y", origin));
  s.target = Eigen::Vector2d(number(t, "target_x", origin), number(t, "target_y", origin));
  s.start_distance_m = range(t, "start_distance_m", origin);
  s.settle_time_s = at_least(t, "settle_time_s", 0.0, origin);
  s.fall_penalty_m = at_least(t, "fall_penalty_m", 0.0, origin);
  s.noise = boolean(t, "noise", origin);
  return s;
}

DriveBallStart drive_ball_start(const DriveBallSettings& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double bearing = 2.0 * std::numbers::pi * unit(rng);
  const double distance = s.start_distance_m[0] + (s.start_distance_m[1] - s.start_distance_m[0]) * unit(rng);
  DriveBallStart start;
  start.position = s.ball + distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  start.heading_deg = 360.0 * unit(rng) - 180.0;
  return start;
}

DriveBallTask::DriveBallTask(DriveBallSettings settings, std::vector<std::string> parameters,
                             const std::vector<double>& initial, std::filesystem::path data_dir)
    : settings_(std::move(settings)), parameters_(std::move(parameters)), data_dir_(std::move(data_dir)) {
  check_walk_candidate("drive-ball-to-goal", settings_.robot_type, data_dir_,
                       walk_task_layers(settings_.held_layers, settings_.learned_set, walk_layer(initial)),
                       settings_.walk_sets);
}

std::string DriveBallTask::walk_layer(const std::vector<double>& x) const {
  return walk_candidate_layer("drive-ball-to-goal", parameters_, x);
}

DriveBallResult DriveBallTask::run(const std::vector<double>& x, std::uint64_t seed) const {
  const DriveBallSettings& s = settings_;
  DriveBallResult r;
  r.start = drive_ball_start(s, seed);
  WalkRunConfig run;
  run.robot_type = s.robot_type;
  run.seed = seed;
  run.noise = s.noise;
  run.settle_time = s.settle_time_s;
  run.duration = s.duration_s;
  run.start = r.start.position;
  run.start_heading_deg = r.start.heading_deg;
  run.stop_after_fall = true;
  run.ball = s.ball;
  run.data_dir = data_dir_;
  run.walk_set_layers = walk_task_layers(s.held_layers, s.learned_set, walk_layer(x));
  const agent::Parameters params = behavior_parameters(s.robot_type, data_dir_);
  const std::vector<std::string> sets = s.walk_sets;
  const Eigen::Vector2d target = s.target;
  run.task = [&params, sets, target]() -> std::unique_ptr<agent::Behavior> {
    return std::make_unique<agent::Dribble>(params, sets, target);
  };
  r.walk = run_walk(run);
  r.fell = r.walk.fell;
  if (!r.walk.track.empty()) {
    r.progress_m = (s.ball - s.target).norm() - (r.walk.track.back().ball - s.target).norm();
  }
  r.fitness = r.progress_m - (r.fell ? s.fall_penalty_m : 0.0);
  return r;
}

opt::TrialOutcome DriveBallTask::trial(const std::vector<double>& x, std::uint64_t seed) {
  const DriveBallResult r = run(x, seed);
  return {r.fitness, !r.fell};
}

std::string DriveBallTask::format_params(const opt::SearchSpace& space, const std::vector<double>& x) const {
  return walk_set_params("drive-ball-to-goal", settings_.learned_set, settings_.robot_type, space, x);
}

std::unique_ptr<DriveBallTask> make_drive_ball_task(const opt::TaskFile& file) {
  DriveBallSettings settings = DriveBallSettings::from_toml(file.settings, file.path.string());
  return built_for_file(file, "drive-ball-to-goal", [&] {
    return std::make_unique<DriveBallTask>(std::move(settings), file.space.names(), file.space.initial());
  });
}

}  // namespace kicklab::tasks
