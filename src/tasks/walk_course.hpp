#pragma once
// goToTarget and dribbling on the embedded simulator (issue 6):
//   - RandomTargetCourse, the training-only behaviour of the acceptance's "random-target course": seeded
//     random targets in a field region, each with a random final heading, reached with GoToTarget; the
//     next one when reached (after holding it briefly) or after a timeout;
//   - run_random_target_course: that course on tasks::run_walk, with the count of targets reached;
//   - run_walk_with_ball: tasks::run_walk with the ball placed at a spot and its ground-truth track
//     recorded (for dribbling).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "agent/behavior/behavior.hpp"
#include "agent/behavior/go_to_target.hpp"
#include "agent/core/parameters.hpp"
#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {

// The walk's parameter set names for a robot type (what GoToTarget and Dribble may ask for).
std::vector<std::string> walk_set_names(int robot_type, const std::filesystem::path& data_dir = {},
                                        const std::vector<std::filesystem::path>& walk_files = {});
// The behaviour parameters an agent of that type runs with (agent::load_agent_parameters).
agent::Parameters behavior_parameters(int robot_type, const std::filesystem::path& data_dir = {});

struct CourseConfig {
  double half_length = 6.0;  // m: targets within |x| < half_length, |y| < half_width (team frame)
  double half_width = 4.0;
  double min_leg = 1.0;          // m: each target this far from the previous one at least ...
  double max_leg = 3.0;          // m: ... and at most (so a slow walk still reaches several in a run)
  double target_timeout = 25.0;  // s: a target not reached by then is given up
  double hold_time = 0.5;        // s standing at a reached target before the next (the stop is part of it)
};

// Shared between the course (owned by the agent) and whoever ran it.
struct CourseProgress {
  int targets = 0;  // targets handed out
  int reached = 0;
  int timed_out = 0;
  std::vector<Eigen::Vector2d> reached_at;  // the self-pose estimate when each was reached (team frame)
};

class RandomTargetCourse : public agent::Behavior {
 public:
  RandomTargetCourse(const agent::Parameters& params, std::vector<std::string> walk_sets, CourseConfig config,
                     std::uint64_t seed, std::shared_ptr<CourseProgress> progress);
  std::string_view name() const override { return "RandomTargetCourse"; }
  bool is_ready(const agent::BehaviorInput&) const override { return true; }
  bool execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) override;  // never done: false

  const agent::GoToTarget& go_to_target() const { return go_; }

 private:
  void next_target(const Eigen::Vector2d& from);

  agent::GoToTarget go_;
  CourseConfig config_;
  std::mt19937_64 rng_;
  std::shared_ptr<CourseProgress> progress_;
  bool started_ = false;
  double target_time_ = 0.0;  // s on the current target
  bool reached_ = false;      // the current target has been reached
  double held_time_ = 0.0;    // s since reaching it
};

struct CourseRunResult {
  WalkRunResult walk;
  CourseProgress progress;
};

// The course for `run.duration` s (run.task is replaced by the course; the course's seed is run.seed).
CourseRunResult run_random_target_course(WalkRunConfig run, const CourseConfig& course = {});

struct BallSample {
  double time = 0.0;                                   // s since the task began
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, field frame
};

struct BallWalkResult {
  WalkRunResult walk;
  std::vector<BallSample> ball;  // every cycle of the task, like walk.track
};

// run_walk with the ball at rest at `ball` (field frame) from the start of the settle time.
BallWalkResult run_walk_with_ball(const WalkRunConfig& config, const Eigen::Vector2d& ball);

}  // namespace kicklab::tasks
