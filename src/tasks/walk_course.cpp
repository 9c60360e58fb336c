#include "tasks/walk_course.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "agent/motion/walk/walk_sets.hpp"

namespace kicklab::tasks {

namespace {

// Draws of a target before the leg-length condition is given up (a region too small for the legs).
constexpr int kTargetDraws = 1000;

}  // namespace

std::vector<std::string> walk_set_names(int robot_type, const std::filesystem::path& data_dir,
                                        const std::vector<std::filesystem::path>& walk_files) {
  std::vector<std::string> names;
  for (const auto& [name, params] : agent::walk::load_walk_sets(robot_type, data_dir, walk_files)) {
    names.push_back(name);
  }
  return names;
}

agent::Parameters behavior_parameters(int robot_type, const std::filesystem::path& data_dir) {
  return agent::load_agent_parameters(robot_type, {}, data_dir);
}

RandomTargetCourse::RandomTargetCourse(const agent::Parameters& params, std::vector<std::string> walk_sets,
                                       CourseConfig config, std::uint64_t seed,
                                       std::shared_ptr<CourseProgress> progress)
    : go_(params, std::move(walk_sets)), config_(config), rng_(seed), progress_(std::move(progress)) {
  if (!progress_) throw std::invalid_argument("random-target course: no progress record");
  if (!(config_.half_length > 0.0 && config_.half_width > 0.0 && config_.min_leg >= 0.0 &&
        config_.max_leg >= config_.min_leg && config_.target_timeout > 0.0 && config_.hold_time >= 0.0)) {
    throw std::invalid_argument("random-target course: the region, legs, timeout or hold time make no sense");
  }
}

void RandomTargetCourse::next_target(const Eigen::Vector2d& from) {
  std::uniform_real_distribution<double> x(-config_.half_length, config_.half_length);
  std::uniform_real_distribution<double> y(-config_.half_width, config_.half_width);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  Eigen::Vector2d target;
  for (int i = 0; i < kTargetDraws; ++i) {
    target = Eigen::Vector2d(x(rng_), y(rng_));
    const double leg = (target - from).norm();
    if (leg >= config_.min_leg && leg <= config_.max_leg) break;
  }
  go_.set_target(target, heading(rng_));
  ++progress_->targets;
  target_time_ = 0.0;
  held_time_ = 0.0;
  reached_ = false;
}

bool RandomTargetCourse::execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) {
  if (!started_) {
    next_target(in.self.position);
    started_ = true;
  }
  const bool at_target = go_.execute(in, out);
  target_time_ += in.game.dt;
  if (at_target && !reached_) {
    reached_ = true;
    ++progress_->reached;
    progress_->reached_at.push_back(in.self.position);
  }
  if (reached_) {
    held_time_ += in.game.dt;
    if (held_time_ >= config_.hold_time) next_target(go_.target());
  } else if (target_time_ >= config_.target_timeout) {
    ++progress_->timed_out;
    next_target(in.self.position);
  }
  return false;
}

CourseRunResult run_random_target_course(WalkRunConfig run, const CourseConfig& course) {
  auto progress = std::make_shared<CourseProgress>();
  const agent::Parameters params = behavior_parameters(run.robot_type, run.data_dir);
  const std::vector<std::string> sets = walk_set_names(run.robot_type, run.data_dir, run.walk_files);
  const std::uint64_t seed = run.seed;
  run.task = [&params, &sets, course, seed, progress]() -> std::unique_ptr<agent::Behavior> {
    return std::make_unique<RandomTargetCourse>(params, sets, course, seed, progress);
  };
  CourseRunResult result;
  result.walk = run_walk(run);
  result.progress = *progress;
  return result;
}

BallWalkResult run_walk_with_ball(const WalkRunConfig& config, const Eigen::Vector2d& ball) {
  WalkRunConfig with_ball = config;
  with_ball.ball = ball;
  BallWalkResult result;
  result.walk = run_walk(with_ball);
  for (const WalkSample& s : result.walk.track) result.ball.push_back(BallSample{s.time, s.ball});
  return result;
}

}  // namespace kicklab::tasks
