#include "tasks/localization_run.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "agent/agent.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/field_model.hpp"
#include "agent/world/world_model.hpp"
#include "protocol/perception.hpp"
#include "robot/kinematics.hpp"
#include "robot/model.hpp"
#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"
#include "tasks/trial_agent.hpp"

namespace kicklab::tasks {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kCycle = 0.02;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr const char* kTeam = "kicklab";
constexpr int kHandshakeCycles = 6;
constexpr double kBallCountDistance = 5.0;  // m: the range for the ball error  // scene, init, beam and a few cycles standing before the path starts

long cycle_of(double time) { return std::lround(time / kCycle); }
double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

struct Pose2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;
};

// A figure eight over most of the field, walked forwards at constant speed (arc length parametrized).
class Path {
 public:
  static constexpr double kHalfX = 9.0, kHalfY = 5.0;
  static constexpr int kSamples = 20000;
  Path() {
    length_.push_back(0.0);
    for (int i = 1; i <= kSamples; ++i) {
      length_.push_back(length_.back() + (at(u(i)) - at(u(i - 1))).norm());
    }
  }
  Pose2 pose(double s) const {
    s = std::fmod(s, length_.back());
    const auto it = std::upper_bound(length_.begin(), length_.end(), s);
    const std::size_t i = static_cast<std::size_t>(std::clamp<long>(it - length_.begin(), 1, kSamples));
    const double t = (s - length_[i - 1]) / std::max(length_[i] - length_[i - 1], 1e-12);
    const double uu = u(static_cast<int>(i) - 1) + t * (u(static_cast<int>(i)) - u(static_cast<int>(i) - 1));
    const Eigen::Vector2d d(kHalfX * std::cos(uu), 2.0 * kHalfY * std::cos(2.0 * uu));
    return {at(uu), std::atan2(d.y(), d.x())};
  }

 private:
  static double u(int i) { return 2.0 * kPi * i / kSamples; }
  static Eigen::Vector2d at(double uu) { return {kHalfX * std::sin(uu), kHalfY * std::sin(2.0 * uu)}; }
  std::vector<double> length_;
};

// Motion from pose a to pose b in a's ground frame (x right, y forward), as a walk engine reports it.
agent::Odometry odometry_between(const Pose2& a, const Pose2& b) {
  agent::SelfPose from;
  from.position = a.position;
  from.heading = a.heading;
  agent::Odometry o;
  o.translation = from.to_ground(b.position);
  o.rotation = wrap(b.heading - a.heading);
  return o;
}

struct Sample {
  agent::SelfPose self;
  agent::BallEstimate ball;
};

// The shared state between the task (which moves the robot) and its agent.
struct Script {
  std::map<long, Pose2> commanded;  // cycle of the perception that shows it -> pose
  std::map<long, Sample> estimates; // cycle of a perception with vision -> what the world model said
  Pose2 start;
};

class LocalizationAgent : public server::InProcessAgent {
 public:
  LocalizationAgent(const LocalizationRunConfig& config, Script& script)
      : config_(config),
        script_(script),
        model_(robot::load_nao(config.robot_type, config.data_dir)),
        params_(agent::load_agent_parameters(config.robot_type, config.param_files, config.data_dir)),
        world_(model_, params_, agent::load_default_field_model(config.data_dir), kTeam, config.seed),
        scripted_{} {
    scripted_.team = kTeam;
    scripted_.unum = 1;
    scripted_.robot_type = config.robot_type;
    head_yaw_ = model_.joint_by_perceptor("hj1");
    head_pitch_ = model_.joint_by_perceptor("hj2");
    if (head_yaw_ == robot::RobotModel::npos || head_pitch_ == robot::RobotModel::npos) {
      throw std::runtime_error("localization run: the robot model has no hj1/hj2");
    }
  }

  std::string connect() override { return server::scripted_scene(scripted_); }

  std::string act(std::string_view message) override {
    const protocol::Perception& p = parser_.parse(message);
    const long cycle = p.time ? cycle_of(*p.time) : 0;
    agent::Odometry odometry;
    const auto now = script_.commanded.find(cycle);
    const auto before = script_.commanded.find(cycle - 1);
    if (now != script_.commanded.end() && before != script_.commanded.end()) {
      odometry = odometry_between(before->second, now->second);
      odometry.translation *= config_.odometry_translation_scale;
      odometry.rotation *= config_.odometry_rotation_scale;
    }
    world_.update(p, odometry);
    const std::size_t index = perceptions_++;
    if (index == 0) return server::scripted_reply(scripted_, 0);  // init
    if (index == 1) {
      world_.on_beam(script_.start.position.x(), script_.start.position.y(), script_.start.heading * kRadToDeg);
      return fmt::format("(beam {} {} {})(syn)", script_.start.position.x(), script_.start.position.y(),
                         script_.start.heading * kRadToDeg);
    }
    if (world_.vision().seen) script_.estimates[cycle] = {world_.self(), world_.ball()};

    std::string reply;
    if (index == 2) {
      for (const robot::JointSpec& j : model_.joints) reply += fmt::format("({} 0)", j.effector);
    }
    const double t = p.time.value_or(0.0);
    const double target = config_.head_scan_amplitude * std::sin(2.0 * kPi * t / config_.head_scan_period);
    const std::vector<double>& q = world_.body().joint_angles;
    reply += fmt::format("({} {:.4f})({} {:.4f})(syn)", model_.joints[head_yaw_].effector,
                         config_.head_gain * (target - q[head_yaw_]), model_.joints[head_pitch_].effector,
                         -config_.head_gain * q[head_pitch_]);
    return reply;
  }

 private:
  const LocalizationRunConfig& config_;
  Script& script_;
  robot::RobotModel model_;
  agent::Parameters params_;
  agent::WorldModel world_;
  server::ScriptedAgentConfig scripted_;
  protocol::PerceptionParser parser_;
  std::size_t head_yaw_ = 0, head_pitch_ = 0;
  std::size_t perceptions_ = 0;
};

// kicklab's full agent, with what its world model says recorded at each vision frame.
class FullAgent : public server::InProcessAgent {
 public:
  FullAgent(const LocalizationRunConfig& config, Script& script) : script_(script), agent_(make_config(config)) {}
  std::string connect() override { return agent_.connect(); }
  std::string act(std::string_view message) override {
    std::string reply = agent_.act(message);
    const agent::WorldModel& w = agent_.world();
    if (w.vision().seen) script_.estimates[cycle_of(w.game().server_time)] = {w.self(), w.ball()};
    return reply;
  }

 private:
  static agent::AgentConfig make_config(const LocalizationRunConfig& c) {
    agent::AgentConfig a = trial_agent_config(kTeam, c.robot_type, c.data_dir, c.seed);
    a.param_files = c.param_files;
    return a;
  }
  Script& script_;
  agent::Agent agent_;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(at));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (at - static_cast<double>(i)) * (v[j] - v[i]);
}

}  // namespace

LocalizationRunResult run_localization(const LocalizationRunConfig& config) {
  if (!(config.speed >= 0.0) || !(config.seconds > 0.0)) {
    throw std::invalid_argument("localization run: seconds must be positive and speed not negative");
  }
  server::SimulationOptions options;
  options.seed = config.seed;
  options.noise = config.noise;
  options.data_dir = config.data_dir;
  server::Simulation sim(options);
  const Path path;
  Script script;
  script.start = path.pose(0.0);
  std::unique_ptr<server::InProcessAgent> owned;
  if (config.full_agent) {
    owned = std::make_unique<FullAgent>(config, script);
  } else {
    owned = std::make_unique<LocalizationAgent>(config, script);
  }
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "localization");

  for (int i = 0; i < kHandshakeCycles; ++i) sim.cycle();
  const auto info = sim.agent(id);
  if (!info || !info->robot) throw std::runtime_error("localization run: the agent got no robot");
  const sim::RobotId robot = *info->robot;
  // The torso's height standing straight on the soles (robot type dependent), so each move puts the robot
  // on the ground rather than into it or above it.
  const robot::RobotModel model = robot::load_nao(config.robot_type, config.data_dir);
  const double standing_height =
      -robot::lowest_collider_z(model, robot::forward_kinematics(model, std::vector<double>(model.joints.size(), 0.0)));
  sim.receive_trainer("(playMode PlayOn)");

  std::mt19937_64 rng(config.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double half_length = sim.spec().field.length / 2.0, half_width = sim.spec().field.width / 2.0;
  struct Truth {
    Pose2 torso;
    Eigen::Vector3d ball;
  };
  std::map<long, Truth> truth;
  const long total = std::lround(config.seconds / kCycle);
  const long warmup = std::lround(config.warmup / kCycle);
  const long ball_every = std::max(1L, std::lround(config.ball_period / kCycle));
  const long first = cycle_of(sim.server_time());
  for (long k = 0; k < total; ++k) {
    const Pose2 pose = path.pose(config.speed * kCycle * static_cast<double>(k));
    const double z = standing_height;
    // Applied at the start of the next cycle; the perception built at its end shows it.
    sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move {} {} {} {}))", pose.position.x(),
                                    pose.position.y(), z, pose.heading * kRadToDeg - 90.0));
    script.commanded[first + k + 1] = pose;
    if (k % ball_every == 0) {
      const double distance = 1.0 + unit(rng) * (config.ball_max_distance - 1.0);
      const double bearing = pose.heading + (unit(rng) - 0.5) * kPi / 2.0;
      Eigen::Vector2d b = pose.position + distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
      b.x() = std::clamp(b.x(), -half_length + 1.0, half_length - 1.0);
      b.y() = std::clamp(b.y(), -half_width + 1.0, half_width - 1.0);
      const double speed = unit(rng) * config.ball_max_speed, direction = unit(rng) * 2.0 * kPi;
      sim.receive_trainer(fmt::format("(ball (pos {} {} {})(vel {} {} 0))", b.x(), b.y(),
                                      sim.spec().ball.radius, speed * std::cos(direction),
                                      speed * std::sin(direction)));
    }
    sim.cycle();
    const Eigen::Isometry3d torso = sim.world().torso_pose(robot);
    const Eigen::Vector3d forward = torso.rotation().col(1);
    truth[cycle_of(sim.server_time())] = {{torso.translation().head<2>(), std::atan2(forward.y(), forward.x())},
                                          sim.world().ball_position()};
  }

  LocalizationRunResult r;
  r.seconds_simulated = static_cast<double>(total) * kCycle;
  int localized = 0;
  for (const auto& [cycle, est] : script.estimates) {
    if (cycle < first + 1 + warmup) continue;
    const auto t = truth.find(cycle);
    if (t == truth.end()) continue;
    r.position_errors.push_back((est.self.position - t->second.torso.position).norm());
    r.heading_errors.push_back(std::abs(wrap(est.self.heading - t->second.torso.heading)));
    localized += est.self.localized ? 1 : 0;
    const double ball_distance = (t->second.ball.head<2>() - t->second.torso.position).norm();
    if (est.ball.seen_now && ball_distance <= kBallCountDistance) {
      r.ball_errors.push_back((est.ball.position - t->second.ball.head<2>()).norm());
    }
  }
  r.position_median = percentile(r.position_errors, 0.5);
  r.position_p95 = percentile(r.position_errors, 0.95);
  r.heading_median = percentile(r.heading_errors, 0.5);
  r.ball_median = percentile(r.ball_errors, 0.5);
  r.ball_p95 = percentile(r.ball_errors, 0.95);
  if (!r.position_errors.empty()) {
    r.localized_fraction = static_cast<double>(localized) / static_cast<double>(r.position_errors.size());
  }
  return r;
}

}  // namespace kicklab::tasks
