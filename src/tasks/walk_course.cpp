#include "tasks/walk_course.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "agent/agent.hpp"
#include "agent/behavior/basic_player.hpp"
#include "agent/motion/motion_manager.hpp"
#include "agent/motion/walk/walk_sets.hpp"
#include "match/agent_player.hpp"
#include "server/simulation.hpp"

namespace kicklab::tasks {

namespace {

constexpr double kCycle = 0.02;  // s
// Fallen by the ground truth, as run_walk judges it: the torso's up axis more than 60 degrees from vertical.
constexpr double kFallenUpZ = 0.5;
constexpr double kAfterFall = 1.0;  // s of track kept after a fall
// Draws of a target before the leg-length condition is given up (a region too small for the legs).
constexpr int kTargetDraws = 1000;

double heading_of(const Eigen::Isometry3d& torso) {
  const Eigen::Vector3d forward = torso.rotation() * Eigen::Vector3d::UnitY();
  return std::atan2(forward.y(), forward.x());
}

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
  // The same scene as run_walk (walk_trials.cpp) plus the ball: placed after the robot's start move, at rest.
  if (!config.task) throw std::invalid_argument("walk run with ball: no task behaviour");
  server::SimulationOptions options;
  options.seed = config.seed;
  options.noise = config.noise;
  options.data_dir = config.data_dir;
  server::Simulation sim(options);
  agent::AgentConfig agent_config;
  agent_config.team = "walk";
  agent_config.unum = 1;
  agent_config.robot_type = config.robot_type;
  agent_config.data_dir = config.data_dir;
  agent_config.seed = config.seed;
  agent_config.walk_files = config.walk_files;
  auto owned = std::make_unique<match::AgentPlayer>(agent_config);
  agent::Agent& agent = owned->agent();
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "walk-ball-run");

  for (int i = 0; i < 50; ++i) {
    sim.cycle();
    const auto info = sim.agent(id);
    if (info && info->robot && info->unum != 0) break;
  }
  const auto info = sim.agent(id);
  if (!info || !info->robot) throw std::runtime_error("walk run with ball: the agent did not get a robot");
  const sim::RobotId robot = *info->robot;
  sim.receive_trainer("(playMode PlayOn)");
  const double z = sim.world().torso_pose(robot).translation().z();
  constexpr double kMoveYawOfPlusX = -90.0;  // the trainer's move: yaw 0 faces +y (rcssserver3d.md 7)
  sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move {} {} {} {}))", config.start.x(),
                                  config.start.y(), z, config.start_heading_deg + kMoveYawOfPlusX));
  const double ball_z = sim.world().ball_position().z();  // resting on the ground: its radius
  sim.receive_trainer(fmt::format("(ball (pos {} {} {})(vel 0 0 0))", ball.x(), ball.y(), ball_z));
  const long settle = std::lround(config.settle_time / kCycle);
  for (long i = 0; i < settle; ++i) sim.cycle();

  agent.set_task(config.task());
  BallWalkResult result;
  WalkRunResult& walk = result.walk;
  const long cycles = std::lround(config.duration / kCycle);
  double unwrapped = heading_of(sim.world().torso_pose(robot));
  double last = unwrapped;
  bool was_getting_up = false;
  for (long i = 0; i <= cycles; ++i) {
    if (i > 0) sim.cycle();
    const Eigen::Isometry3d torso = sim.world().torso_pose(robot);
    const double h = heading_of(torso);
    double d = h - last;
    d -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    unwrapped += d;
    last = h;
    const double t = static_cast<double>(i) * kCycle;
    WalkSample sample;
    sample.time = t;
    sample.position = torso.translation().head<2>();
    sample.heading = unwrapped;
    sample.torso_height = torso.translation().z();
    walk.track.push_back(sample);
    result.ball.push_back(BallSample{t, sim.world().ball_position().head<2>()});
    const bool getting_up = !agent.behavior().getting_up().empty();
    if (getting_up && !was_getting_up) ++walk.getups_started;
    was_getting_up = getting_up;
    const double up_z = (torso.rotation() * Eigen::Vector3d::UnitZ()).z();
    if (!walk.fell && up_z < kFallenUpZ) {
      walk.fell = true;
      walk.fall_time = t;
    }
    if (walk.fell && t > walk.fall_time + kAfterFall) break;
  }
  walk.ik_unreachable_cycles = agent.motion().walk().unreachable_cycles();
  return result;
}

}  // namespace kicklab::tasks
