#include "tasks/kick_approach_task.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

#include "agent/agent.hpp"
#include "agent/behavior/kick_ball.hpp"
#include "agent/core/parameters.hpp"
#include "agent/motion/ik_kicks.hpp"
#include "agent/motion/skill.hpp"
#include "match/agent_player.hpp"
#include "robot/model.hpp"
#include "server/simulation.hpp"
#include "tasks/trial_agent.hpp"
#include "tasks/walk_course.hpp"

namespace kicklab::tasks {

namespace {

constexpr double kCycle = 0.02;  // s, one simulation cycle
constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kPenalty = -1.0;  // the paper's penalty fitness of an attempt
// The trainer's move turns the torso to an absolute yaw whose 0 faces +y (rcssserver3d.md 7).
constexpr double kMoveYawOfPlusX = -90.0;
constexpr int kConnectCycles = 50;  // cycles for init and the robot's creation

const toml::node& required(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node* n = t.get(key);
  if (n == nullptr) throw opt::OptError(origin + ": [settings] misses '" + key + "'");
  return *n;
}

std::string at(const std::string& origin, const toml::node& n) {
  return origin + ":" + std::to_string(n.source().begin.line);
}

double number(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node& n = required(t, key, origin);
  const auto v = n.value<double>();
  if (!v || !std::isfinite(*v)) throw opt::OptError(at(origin, n) + ": settings." + key + " must be a number");
  return *v;
}

double positive(const toml::table& t, const std::string& key, const std::string& origin) {
  const double v = number(t, key, origin);
  if (v <= 0.0) throw opt::OptError(at(origin, required(t, key, origin)) + ": settings." + key + " must be > 0");
  return v;
}

double nonnegative(const toml::table& t, const std::string& key, const std::string& origin) {
  const double v = number(t, key, origin);
  if (v < 0.0) throw opt::OptError(at(origin, required(t, key, origin)) + ": settings." + key + " must be >= 0");
  return v;
}

int whole(const toml::table& t, const std::string& key, const std::string& origin, int lo, int hi) {
  const double v = number(t, key, origin);
  if (v != std::floor(v) || v < lo || v > hi) {
    throw opt::OptError(at(origin, required(t, key, origin)) + ": settings." + key +
                        fmt::format(" must be a whole number in {}..{}", lo, hi));
  }
  return static_cast<int>(v);
}

// SplitMix64: a well-spread seed per approach from the trial's seed and the approach's index.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double up_z(const sim::World& world, sim::RobotId robot) {
  return (world.torso_pose(robot).rotation() * Eigen::Vector3d::UnitZ()).z();
}

// What the KickBall behaviour needs beside the agent's own state: the robot model, the skills and the IK
// kicks, built from the same parameters (the candidate's included) and data as the agent's. Shared by the
// reach test the behaviour holds, so it lives as long as the behaviour.
struct KickKit {
  robot::RobotModel model;
  agent::Parameters params;
  agent::SkillLibrary skills;
  agent::IkKicks kicks;
  KickKit(int robot_type, agent::Parameters p, const std::filesystem::path& data_dir)
      : model(robot::load_nao(robot_type, data_dir)),
        params(std::move(p)),
        skills(load(model, params, data_dir)),
        kicks(model, skills, params, data_dir) {}
  static agent::SkillLibrary load(const robot::RobotModel& m, const agent::Parameters& p,
                                  const std::filesystem::path& data_dir) {
    agent::SkillLibrary s(m, p);
    s.load_dir(agent::skills_dir(data_dir));
    return s;
  }
};

// The kicks the behaviour may choose: all, or those named (each must exist).
std::vector<agent::IkKickDefinition> allowed_kicks(const agent::IkKicks& kicks,
                                                   const std::vector<std::string>& names) {
  if (names.empty()) return kicks.kicks();
  std::vector<agent::IkKickDefinition> out;
  for (const std::string& n : names) out.push_back(kicks.get(n));
  return out;
}

}  // namespace

KickApproachSettings KickApproachSettings::from_toml(const toml::table& t, const std::string& origin) {
  static const std::set<std::string> keys = {
      "robot_type",     "ball_x",         "ball_y",         "target_x",         "target_y",
      "radius_m",       "approaches",     "arc_deg",        "start_spread_m",   "heading_spread_deg",
      "settle_time_s",  "kick_timeout_s", "roll_timeout_s", "stop_distance_m",  "stop_window_s",
      "touch_distance_m", "fall_tilt_deg", "noise",         "kicks"};
  for (const auto& [key, value] : t) {
    if (!keys.contains(std::string(key.str()))) {
      throw opt::OptError(at(origin, value) + ": unknown key settings." + std::string(key.str()) +
                          " for the kick-approach task");
    }
  }
  KickApproachSettings s;
  s.robot_type = whole(t, "robot_type", origin, 0, 4);
  s.ball = Eigen::Vector2d(number(t, "ball_x", origin), number(t, "ball_y", origin));
  s.target = Eigen::Vector2d(number(t, "target_x", origin), number(t, "target_y", origin));
  if ((s.target - s.ball).norm() <= 0.0) {
    throw opt::OptError(origin + ": settings.target_x/target_y must differ from the ball's spot");
  }
  s.radius_m = positive(t, "radius_m", origin);
  s.approaches = whole(t, "approaches", origin, 1, 1000);
  s.arc_deg = nonnegative(t, "arc_deg", origin);
  if (s.arc_deg > 360.0) throw opt::OptError(at(origin, required(t, "arc_deg", origin)) + ": settings.arc_deg must be <= 360");
  s.start_spread_m = nonnegative(t, "start_spread_m", origin);
  s.heading_spread_deg = nonnegative(t, "heading_spread_deg", origin);
  s.settle_time_s = nonnegative(t, "settle_time_s", origin);
  s.kick_timeout_s = positive(t, "kick_timeout_s", origin);
  s.roll_timeout_s = positive(t, "roll_timeout_s", origin);
  s.stop_distance_m = positive(t, "stop_distance_m", origin);
  s.stop_window_s = positive(t, "stop_window_s", origin);
  s.touch_distance_m = positive(t, "touch_distance_m", origin);
  s.fall_tilt_deg = positive(t, "fall_tilt_deg", origin);
  if (s.fall_tilt_deg >= 90.0) {
    throw opt::OptError(at(origin, required(t, "fall_tilt_deg", origin)) + ": settings.fall_tilt_deg must be in (0, 90)");
  }
  if (const toml::node* n = t.get("noise")) {
    const auto v = n->value<bool>();
    if (!v || !n->is_boolean()) throw opt::OptError(at(origin, *n) + ": settings.noise must be true or false");
    s.noise = *v;
  }
  if (const toml::node* n = t.get("kicks")) {
    const toml::array* a = n->as_array();
    if (a == nullptr) throw opt::OptError(at(origin, *n) + ": settings.kicks must be an array of kick names");
    for (const toml::node& e : *a) {
      const auto name = e.value<std::string>();
      if (!name || !e.is_string()) throw opt::OptError(at(origin, e) + ": settings.kicks must hold kick names");
      s.kicks.push_back(*name);
    }
  }
  return s;
}

double approach_angle(const KickApproachSettings& s, int i) {
  const Eigen::Vector2d away = s.ball - s.target;  // behind the ball
  const double behind = std::atan2(away.y(), away.x());
  if (s.approaches <= 1) return behind;
  const double arc = s.arc_deg * kDegree;
  return behind - arc / 2.0 + arc * static_cast<double>(i) / (s.approaches - 1);
}

KickApproachTask::KickApproachTask(KickApproachSettings settings, std::vector<std::string> parameters,
                                   std::filesystem::path data_dir)
    : settings_(std::move(settings)), parameters_(std::move(parameters)), data_dir_(std::move(data_dir)) {
  const agent::Parameters params = agent::load_agent_parameters(settings_.robot_type, {}, data_dir_);
  for (const std::string& p : parameters_) {
    if (!params.has(p)) throw opt::OptError("kick-approach: '" + p + "' is not an agent parameter");
  }
  // The kick list, its skills and the kicks the settings name, checked once before any trial.
  const KickKit kit(settings_.robot_type, params, data_dir_);
  const auto kicks = allowed_kicks(kit.kicks, settings_.kicks);
  if (kicks.empty()) throw opt::OptError("kick-approach: the kick list has no kicks");
  agent::KickBallParams::from(params);
  walk_sets_ = walk_set_names(settings_.robot_type, data_dir_);
}

std::string KickApproachTask::overlay(const std::vector<double>& x) const {
  if (x.size() != parameters_.size()) {
    throw std::invalid_argument(
        fmt::format("kick-approach: {} parameters for a space of {}", x.size(), parameters_.size()));
  }
  // Dotted keys at the root of a TOML text are the flattened names the agent's parameters use.
  std::string text;
  text += parameter_lines(parameters_, x);
  return text;
}

ApproachResult KickApproachTask::run_approach(const std::vector<double>& x, int index, std::uint64_t seed) const {
  const KickApproachSettings& s = settings_;
  ApproachResult result;
  result.angle = approach_angle(s, index);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  result.start = s.ball + s.radius_m * Eigen::Vector2d(std::cos(result.angle), std::sin(result.angle));
  result.start += s.start_spread_m * Eigen::Vector2d(unit(rng), unit(rng));
  const Eigen::Vector2d facing = s.ball - result.start;  // start facing the ball
  const double heading_deg =
      std::atan2(facing.y(), facing.x()) / kDegree + s.heading_spread_deg * unit(rng);

  server::SimulationOptions options;
  options.seed = seed;
  options.noise = s.noise;
  options.data_dir = data_dir_;
  server::Simulation sim(options);
  agent::AgentConfig config = trial_agent_config("kicker", s.robot_type, data_dir_, seed);
  config.param_overlay = overlay(x);
  auto owned = std::make_unique<match::AgentPlayer>(config);
  agent::Agent& agent = owned->agent();
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "kick-approach");
  for (int i = 0; i < kConnectCycles; ++i) {
    sim.cycle();
    const auto info = sim.agent(id);
    if (info && info->robot && info->unum != 0) break;
  }
  const auto info = sim.agent(id);
  if (!info || !info->robot) throw std::runtime_error("kick-approach: the agent did not get a robot");
  const sim::RobotId robot = *info->robot;
  sim.receive_trainer("(playMode PlayOn)");
  const double z = sim.world().torso_pose(robot).translation().z();
  sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move {} {} {} {}))", result.start.x(),
                                  result.start.y(), z, heading_deg + kMoveYawOfPlusX));
  const double radius = sim.spec().ball.radius;
  sim.receive_trainer(fmt::format("(ball (pos {} {} {})(vel 0 0 0))", s.ball.x(), s.ball.y(), radius));
  const long settle = std::lround(s.settle_time_s / kCycle);
  for (long i = 0; i < settle; ++i) sim.cycle();

  // The behaviour, with the IK kicks of the agent's own parameters (the candidate's included).
  auto kit = std::make_shared<const KickKit>(s.robot_type, agent.parameters(), data_dir_);
  const agent::KickBallParams kick_params = agent::KickBallParams::from(kit->params);
  const int samples = kick_params.reach_samples;
  agent::ReachTest reach = [kit, samples](const agent::IkKickDefinition& k, const Eigen::Vector2d& b) {
    return kit->kicks.reachable_fraction(k.name, b, samples);
  };
  auto owned_kick = std::make_unique<agent::KickBall>(kit->params, walk_sets_, allowed_kicks(kit->kicks, s.kicks),
                                                      std::move(reach), s.target);
  const agent::KickBall& kick = *owned_kick;
  agent.set_task(std::move(owned_kick));

  const Eigen::Vector2d ball_start = sim.world().ball_position().head<2>();
  const Eigen::Vector2d toward = (s.target - ball_start).normalized();
  const Eigen::Vector2d left(-toward.y(), toward.x());
  const double min_up_z = std::cos(s.fall_tilt_deg * kDegree);
  const long window = std::max(1L, std::lround(s.stop_window_s / kCycle));
  const long kick_cycles = std::lround(s.kick_timeout_s / kCycle);
  const long roll_cycles = std::lround(s.roll_timeout_s / kCycle);
  std::deque<Eigen::Vector2d> recent;  // the ball over the last `window` cycles after the kick started
  long kick_cycle = -1;
  long cycle = 0;
  for (;; ++cycle) {
    sim.cycle();
    const Eigen::Vector2d ball = sim.world().ball_position().head<2>();
    if (up_z(sim.world(), robot) < min_up_z) {
      result.fell = true;
      break;
    }
    if (kick_cycle < 0) {
      if (kick.started_time() >= 0.0) {
        kick_cycle = cycle;
        result.kicked = true;
        result.time_to_kick = static_cast<double>(cycle + 1) * kCycle;
      } else if ((ball - ball_start).norm() > s.touch_distance_m) {
        result.ran_into = true;
        break;
      } else if (cycle + 1 >= kick_cycles) {
        result.timed_out = true;
        break;
      }
    }
    if (kick_cycle >= 0) {
      recent.push_back(ball);
      if (static_cast<long>(recent.size()) > window) recent.pop_front();
      const bool still = static_cast<long>(recent.size()) == window &&
                         (recent.back() - recent.front()).norm() < s.stop_distance_m;
      // Stopped only once the kick has played: the ball rests during the weight shift before the swing.
      const bool played = kick.phase() == agent::KickBall::Phase::Done;
      if ((still && played) || cycle - kick_cycle >= roll_cycles) break;
    }
  }
  result.duration = static_cast<double>(cycle + 1) * kCycle;
  if (kick.chosen() != nullptr) result.kick = kick.chosen()->name;
  const Eigen::Vector2d moved = sim.world().ball_position().head<2>() - ball_start;
  result.toward = moved.dot(toward);
  result.lateral = moved.dot(left);
  const bool penalized = result.fell || result.ran_into || result.timed_out;
  result.value = penalized ? kPenalty : result.toward;
  return result;
}

KickApproachResult KickApproachTask::run(const std::vector<double>& x, std::uint64_t seed) const {
  KickApproachResult r;
  double sum = 0.0;
  for (int i = 0; i < settings_.approaches; ++i) {
    ApproachResult a = run_approach(x, i, mix_seed(seed, static_cast<std::uint64_t>(i)));
    sum += a.value;
    if (a.fell || a.ran_into || a.timed_out) r.success = false;
    r.approaches.push_back(std::move(a));
  }
  r.fitness = sum / settings_.approaches;
  return r;
}

opt::TrialOutcome KickApproachTask::trial(const std::vector<double>& x, std::uint64_t seed) {
  const KickApproachResult r = run(x, seed);
  return {r.fitness, r.success};
}

std::string KickApproachTask::format_params(const opt::SearchSpace& space, const std::vector<double>& x) const {
  std::string text = "# kick-approach: the best kick found (agent parameters, for --params)\n";
  text += parameter_lines(space.names(), x);
  return text;
}

std::unique_ptr<OptimizationTask> make_kick_approach_task(const opt::TaskFile& file) {
  KickApproachSettings settings = KickApproachSettings::from_toml(file.settings, file.path.string());
  return built_for_file(file, "kick-approach", [&] {
    return std::make_unique<KickApproachTask>(std::move(settings), file.space.names());
  });
}

}  // namespace kicklab::tasks
