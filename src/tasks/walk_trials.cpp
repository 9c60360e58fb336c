#include "tasks/walk_trials.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>

#include "agent/agent.hpp"
#include "agent/behavior/basic_player.hpp"
#include "agent/motion/motion_manager.hpp"
#include "match/agent_player.hpp"
#include "server/simulation.hpp"
#include "tasks/trial_agent.hpp"

namespace kicklab::tasks {

namespace {

constexpr double kCycle = 0.02;  // s
// Fallen by the ground truth: the torso's up axis more than 60 degrees from vertical.
constexpr double kFallenUpZ = 0.5;
constexpr double kAfterFall = 1.0;  // s of track kept after a fall

double heading_of(const Eigen::Isometry3d& torso) {
  const Eigen::Vector3d forward = torso.rotation() * Eigen::Vector3d::UnitY();
  return std::atan2(forward.y(), forward.x());
}

const WalkSample& sample_at(const WalkRunResult& run, double t) {
  if (run.track.empty()) throw std::invalid_argument("walk run: empty track");
  const auto it = std::lower_bound(run.track.begin(), run.track.end(), t,
                                   [](const WalkSample& s, double v) { return s.time < v; });
  return it == run.track.end() ? run.track.back() : *it;
}

}  // namespace

bool ScriptedWalk::execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) {
  double start = 0.0;
  out.motion.kind = agent::MotionRequest::Kind::Stand;
  for (const WalkSegment& s : segments_) {
    if (time_ < start + s.duration) {
      out.motion.kind = agent::MotionRequest::Kind::Walk;
      out.motion.walk = s.command;
      break;
    }
    start += s.duration;
  }
  out.motion.head_scan = true;
  time_ += in.game.dt;
  return out.motion.kind == agent::MotionRequest::Kind::Stand;
}

std::vector<WalkSegment> random_walk_segments(std::uint64_t seed, double seconds, const std::string& set) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> hold(1.0, 2.0), value(-1.0, 1.0);
  std::uniform_int_distribution<int> third(0, 2), fifth(0, 4);
  std::vector<WalkSegment> segments;
  double total = 0.0;
  while (total < seconds) {
    WalkSegment s;
    s.duration = hold(rng);
    s.command.set = set;
    const bool stop = fifth(rng) == 0;
    for (double* v : {&s.command.forward, &s.command.side, &s.command.turn}) {
      const double draw = value(rng);
      *v = stop || third(rng) == 0 ? 0.0 : draw;
    }
    total += s.duration;
    segments.push_back(s);
  }
  return segments;
}

WalkRunResult run_walk(const WalkRunConfig& config) {
  if (!config.task) throw std::invalid_argument("walk run: no task behaviour");
  server::SimulationOptions options;
  options.seed = config.seed;
  options.noise = config.noise;
  options.data_dir = config.data_dir;
  server::Simulation sim(options);
  agent::AgentConfig agent_config = trial_agent_config("walk", config.robot_type, config.data_dir, config.seed);
  agent_config.walk_files = config.walk_files;
  agent_config.walk_set_layers = config.walk_set_layers;
  auto owned = std::make_unique<match::AgentPlayer>(agent_config);
  agent::Agent& agent = owned->agent();
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "walk-run");

  // Scene, init and beam; then play on, the start spot, and standing still for the settle time.
  for (int i = 0; i < 50; ++i) {
    sim.cycle();
    const auto info = sim.agent(id);
    if (info && info->robot && info->unum != 0) break;
  }
  const auto info = sim.agent(id);
  if (!info || !info->robot) throw std::runtime_error("walk run: the agent did not get a robot");
  const sim::RobotId robot = *info->robot;
  sim.receive_trainer("(playMode PlayOn)");
  std::mt19937_64 rng(config.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double x = config.start.x() + config.start_spread * unit(rng);
  const double y = config.start.y() + config.start_spread * unit(rng);
  const double heading = config.start_heading_deg + config.heading_spread_deg * unit(rng);
  const double settle_time = config.settle_time + config.settle_spread * unit(rng);
  const double z = sim.world().torso_pose(robot).translation().z();
  // The trainer's move turns the torso to an absolute yaw whose 0 faces +y (rcssserver3d.md 7).
  constexpr double kMoveYawOfPlusX = -90.0;
  sim.receive_trainer(
      fmt::format("(agent (unum 1)(team Left)(move {} {} {} {}))", x, y, z, heading + kMoveYawOfPlusX));
  if (config.ball) {
    const double ball_z = sim.world().ball_position().z();  // resting on the ground: its radius
    sim.receive_trainer(
        fmt::format("(ball (pos {} {} {})(vel 0 0 0))", config.ball->x(), config.ball->y(), ball_z));
  }
  const long settle = std::lround(std::max(settle_time, 0.0) / kCycle);
  for (long i = 0; i < settle; ++i) sim.cycle();

  agent.set_task(config.task());
  WalkRunResult result;
  const long cycles = std::lround(config.duration / kCycle);
  double unwrapped = heading_of(sim.world().torso_pose(robot));
  double last = unwrapped;
  bool was_getting_up = false;
  const std::size_t fouls_before = sim.referee().fouls().size();
  std::set<std::string> pairs;
  for (long i = 0; i <= cycles; ++i) {
    if (i > 0) sim.cycle();
    const referee::SelfCollisionReferee& self = sim.referee().self_collision_referee();
    for (const auto& [a, b] : self.last_collisions(protocol::Side::Left, 1)) {
      pairs.insert(sim.world().model(robot).bodies[a].name + "/" + sim.world().model(robot).bodies[b].name);
    }
    const Eigen::Isometry3d torso = sim.world().torso_pose(robot);
    const double h = heading_of(torso);
    double d = h - last;
    d -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    unwrapped += d;
    last = h;
    const double t = static_cast<double>(i) * kCycle;
    const double up_z = (torso.rotation() * Eigen::Vector3d::UnitZ()).z();
    result.track.push_back(WalkSample{t, torso.translation().head<2>(), unwrapped, torso.translation().z(),
                                      up_z, sim.world().ball_position().head<2>()});
    const bool getting_up = !agent.behavior().getting_up().empty();
    if (getting_up && !was_getting_up) ++result.getups_started;
    was_getting_up = getting_up;
    if (!result.fell && up_z < kFallenUpZ) {
      result.fell = true;
      result.fall_time = t;
    }
    if (config.stop_after_fall && result.fell && t > result.fall_time + kAfterFall) break;
  }
  result.ik_unreachable_cycles = agent.motion().walk().unreachable_cycles();
  const std::vector<referee::Foul>& fouls = sim.referee().fouls();
  for (std::size_t f = fouls_before; f < fouls.size(); ++f) {
    if (fouls[f].type == referee::FoulType::SelfCollision) ++result.self_collisions;
  }
  result.self_collision_pairs.assign(pairs.begin(), pairs.end());
  return result;
}

double forward_distance(const WalkRunResult& run, double from, double to) {
  const WalkSample& a = sample_at(run, from);
  const WalkSample& b = sample_at(run, to);
  return (b.position - a.position).dot(Eigen::Vector2d(std::cos(a.heading), std::sin(a.heading)));
}

double side_distance(const WalkRunResult& run, double from, double to) {
  const WalkSample& a = sample_at(run, from);
  const WalkSample& b = sample_at(run, to);
  return (b.position - a.position).dot(Eigen::Vector2d(-std::sin(a.heading), std::cos(a.heading)));
}

double turned(const WalkRunResult& run, double from, double to) {
  return sample_at(run, to).heading - sample_at(run, from).heading;
}

}  // namespace kicklab::tasks
