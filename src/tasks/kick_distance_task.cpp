#include "tasks/kick_distance_task.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>

#include "agent/agent.hpp"
#include "agent/behavior/behavior.hpp"
#include "agent/motion/motion_manager.hpp"
#include "agent/motion/param_kick/param_kick.hpp"
#include "match/agent_player.hpp"
#include "robot/model.hpp"
#include "server/simulation.hpp"
#include "tasks/trial_agent.hpp"

namespace kicklab::tasks {

namespace {

constexpr double kCycle = 0.02;  // s, rcssserver3d's step
// The trainer's move turns the torso to an absolute yaw whose 0 faces +y (rcssserver3d.md 7).
constexpr double kMoveYawOfPlusX = -90.0;
constexpr int kMaxSceneCycles = 50;  // cycles for the server to build the robot and confirm its number
constexpr std::uint64_t kCalibrationSeed = 1;  // the expert's kick without a ball that places the ball

double number(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node* n = t.get(key);
  if (n == nullptr) throw opt::OptError(origin + ": [settings] misses '" + key + "'");
  const auto v = n->value<double>();
  if (!v || !std::isfinite(*v)) {
    throw opt::OptError(origin + ":" + std::to_string(n->source().begin.line) + ": settings." + key +
                        " must be a number");
  }
  return *v;
}

double nonnegative(const toml::table& t, const std::string& key, const std::string& origin) {
  const double v = number(t, key, origin);
  if (v < 0.0) throw opt::OptError(origin + ": settings." + key + " must be >= 0");
  return v;
}

double positive(const toml::table& t, const std::string& key, const std::string& origin) {
  const double v = number(t, key, origin);
  if (v <= 0.0) throw opt::OptError(origin + ": settings." + key + " must be > 0");
  return v;
}

// The trial's behaviour: stand until told, then ask for the kick until the motion layer plays it, then stand.
class KickOnce : public agent::Behavior {
 public:
  explicit KickOnce(std::string leg) : leg_(std::move(leg)) {}
  std::string_view name() const override { return "kick_once"; }
  bool is_ready(const agent::BehaviorInput&) const override { return true; }
  bool execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) override {
    if (asked_ && in.motion.busy) done_ = true;
    out.motion.kind = agent::MotionRequest::Kind::Stand;
    if (go_ && !done_) {
      out.motion.kind = agent::MotionRequest::Kind::Kick;
      out.motion.kick = leg_;
      asked_ = true;
    }
    out.motion.head_scan = false;  // the head still: nothing to localize, and no swinging mass
    return done_;
  }
  void go() { go_ = true; }

 private:
  std::string leg_;
  bool go_ = false, asked_ = false, done_ = false;
};

}  // namespace

KickDistanceSettings KickDistanceSettings::from_toml(const toml::table& t, const std::string& origin) {
  static const std::set<std::string> keys = {
      "robot_type",       "kick_leg",       "start_x",    "start_y",       "settle_time_s", "ball_gap_m",
      "ball_spread_m",    "leave_distance_m", "stop_speed_mps", "max_roll_s", "fall_height_m", "follow_s", "fast_physics"};
  for (const auto& [key, value] : t) {
    if (!keys.contains(std::string(key.str()))) {
      throw opt::OptError(origin + ":" + std::to_string(value.source().begin.line) + ": unknown key settings." +
                          std::string(key.str()) + " for the kick-distance task");
    }
  }
  KickDistanceSettings s;
  const double type = number(t, "robot_type", origin);
  if (type != std::floor(type) || type < 0 || type > 4) throw opt::OptError(origin + ": settings.robot_type must be 0..4");
  s.robot_type = static_cast<int>(type);
  const toml::node* leg = t.get("kick_leg");
  if (leg == nullptr || !leg->is_string() || !agent::param_kick_leg(*leg->value<std::string>())) {
    throw opt::OptError(origin + ": settings.kick_leg must be \"right\" or \"left\"");
  }
  s.kick_leg = *leg->value<std::string>();
  s.start_x = number(t, "start_x", origin);
  s.start_y = number(t, "start_y", origin);
  s.settle_time_s = nonnegative(t, "settle_time_s", origin);
  s.ball_gap_m = number(t, "ball_gap_m", origin);
  s.ball_spread_m = nonnegative(t, "ball_spread_m", origin);
  s.leave_distance_m = positive(t, "leave_distance_m", origin);
  s.stop_speed_mps = positive(t, "stop_speed_mps", origin);
  s.max_roll_s = nonnegative(t, "max_roll_s", origin);
  s.fall_height_m = positive(t, "fall_height_m", origin);
  s.follow_s = nonnegative(t, "follow_s", origin);
  const toml::node* fast = t.get("fast_physics");
  if (fast == nullptr || !fast->is_boolean()) throw opt::OptError(origin + ": settings.fast_physics must be true or false");
  s.fast_physics = *fast->value<bool>();
  return s;
}

KickDistanceTask::KickDistanceTask(KickDistanceSettings settings, std::vector<std::string> parameters,
                                   std::filesystem::path data_dir)
    : settings_(std::move(settings)), parameters_(std::move(parameters)), data_dir_(std::move(data_dir)) {
  const auto& names = agent::param_kick_names();
  for (const std::string& p : parameters_) {
    if (std::find(names.begin(), names.end(), p) == names.end()) {
      throw opt::OptError("kick-distance: '" + p + "' is not a kick parameter (xToe0 zToe0 angT0 angFS0 xToe zToe "
                          "angT1 angFS1 xToe2 zToe2 angT2 angFS2)");
    }
  }
  // The agent's parameters (fails now for a bad data folder); their kick is the expert's (Table II).
  expert_kick_ = agent::ParamKickParams::from(agent::load_agent_parameters(settings_.robot_type, {}, data_dir_));
}

std::string KickDistanceTask::parameter_layer(const std::vector<double>& x) const {
  if (x.size() != parameters_.size()) {
    throw std::invalid_argument(
        fmt::format("kick-distance: {} parameters for a space of {}", x.size(), parameters_.size()));
  }
  std::string text = "[param_kick]\n";
  text += parameter_lines(parameters_, x);
  return text;
}

KickDistanceResult KickDistanceTask::run(const std::vector<double>& x, std::uint64_t seed) {
  const std::string layer = parameter_layer(x);
  return simulate(layer, seed, &ball_spot(), trace_);
}

const Eigen::Vector3d& KickDistanceTask::ball_spot() {
  if (ball_spot_) return *ball_spot_;
  // The expert's kick without a ball (it is put out of the way): the toe's path through the sweep.
  std::vector<KickTraceSample> path;
  simulate("", kCalibrationSeed, nullptr, &path);
  const KickDistanceSettings& s = settings_;
  const double lowest = ball_radius_ * 0.25, highest = 2.0 * ball_radius_;
  double best_speed = -1.0;
  Eigen::Vector3d spot = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const KickTraceSample& a = path[i - 1];
    const KickTraceSample& b = path[i];
    if (b.t < backward_end_ || b.t > expert_kick_.duration() + 0.2) continue;
    const Eigen::Vector2d v = (b.toe - a.toe).head<2>() / kCycle;
    // Not where the ball would lie on the kicking foot at the start (its toe then is path.front()).
    if (b.toe.y() < path.front().toe.y() + ball_radius_) continue;
    if (b.toe.z() < lowest || b.toe.z() > highest || v.y() <= 0.0) continue;
    if (v.norm() > best_speed) {
      best_speed = v.norm();
      // The ball's back at the toe, its centre along the toe's horizontal motion by the half-chord at the
      // toe's height, plus the gap.
      const double below = std::clamp(ball_radius_ - b.toe.z(), 0.0, ball_radius_);
      const double chord = std::sqrt(ball_radius_ * ball_radius_ - below * below);
      const Eigen::Vector2d c = b.toe.head<2>() + (chord + s.ball_gap_m) * v.normalized();
      spot = Eigen::Vector3d(c.x(), c.y(), 0.0);
    }
  }
  if (best_speed < 0.0) {
    throw opt::OptError("kick-distance: the expert kick's toe never sweeps forward at the ball's height; "
                        "no place for the ball");
  }
  ball_spot_ = spot;
  return *ball_spot_;
}

KickDistanceResult KickDistanceTask::simulate(const std::string& layer, std::uint64_t seed,
                                              const Eigen::Vector3d* spot_g_in, std::vector<KickTraceSample>* trace) {
  const KickDistanceSettings& s = settings_;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double ball_dx = s.ball_spread_m * unit(rng);
  const double ball_dy = s.ball_spread_m * unit(rng);

  server::SimulationOptions options;
  options.seed = seed;
  options.data_dir = data_dir_;
  if (s.fast_physics) options.physics = sim::PhysicsMode::Fast;
  server::Simulation sim(options);
  agent::AgentConfig config = trial_agent_config("kick", s.robot_type, data_dir_, seed);
  config.param_overlay = layer;
  auto owned = std::make_unique<match::AgentPlayer>(config);
  agent::Agent& agent = owned->agent();
  auto behaviour = std::make_unique<KickOnce>(s.kick_leg);
  KickOnce& kick_once = *behaviour;
  agent.set_task(std::move(behaviour));
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "kick-distance-trial");

  for (int i = 0; i < kMaxSceneCycles; ++i) {
    sim.cycle();
    const auto info = sim.agent(id);
    if (info && info->robot && info->unum != 0) break;
  }
  const auto info = sim.agent(id);
  if (!info || !info->robot) throw std::runtime_error("kick-distance: the agent did not get a robot");
  const sim::RobotId robot = *info->robot;
  sim.receive_trainer("(playMode PlayOn)");
  const double z = sim.world().torso_pose(robot).translation().z();
  sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move {} {} {} {}))", s.start_x, s.start_y, z,
                                  kMoveYawOfPlusX));
  const long settle = std::lround(s.settle_time_s / kCycle);
  for (long i = 0; i < settle; ++i) sim.cycle();

  // The candidate's kick: its geometry (sole and toe points), its phase times and, for a trace, its plan.
  const robot::RobotModel& model = sim.world().model(robot);
  const agent::ParamKickParams kick_params = agent::ParamKickParams::from(agent.parameters());
  agent::ParamKick plan(model, kick_params);  // its geometry; planned (start) only for a trace
  std::vector<double> angles(model.joints.size());
  for (std::size_t j = 0; j < angles.size(); ++j) angles[j] = sim.world().joint_angle(robot, j);
  const robot::LegSide leg = *agent::param_kick_leg(s.kick_leg);
  backward_end_ = plan.phase_end(agent::KickPhase::Backward);
  // G: the kicking sole centre on the ground, facing the kicking foot's heading.
  const std::size_t foot = model.body_by_name(leg == robot::LegSide::Right ? "rfoot" : "lfoot");
  const Eigen::Isometry3d foot_pose = sim.world().body_pose(robot, foot);
  Eigen::Vector3d forward = foot_pose.rotation() * Eigen::Vector3d::UnitY();
  forward.z() = 0.0;
  forward.normalize();
  const Eigen::Vector3d right(forward.y(), -forward.x(), 0.0);
  Eigen::Vector3d g_origin = foot_pose * plan.sole_offset(leg);
  g_origin.z() = 0.0;
  const auto to_world = [&](const Eigen::Vector3d& p) { return g_origin + p.x() * right + p.y() * forward; };
  const auto to_g = [&](const Eigen::Vector3d& w) {
    const Eigen::Vector3d d = w - g_origin;
    return Eigen::Vector3d(d.dot(right), d.dot(forward), d.z());
  };

  // The ball's spot is fixed, as the paper's robot is placed by the ball whatever its kick: where the
  // expert's toe sweeps fastest at the ball's height (ball_spot()), plus the seeded offset. A candidate's
  // strike (C2's xToe, zToe) may miss it. Without a spot (the calibration) the ball lies out of the way.
  const double radius = sim.spec().ball.radius;
  ball_radius_ = radius;
  const Eigen::Vector3d spot_g = spot_g_in != nullptr ? Eigen::Vector3d(spot_g_in->x() + ball_dx, spot_g_in->y() + ball_dy, 0.0)
                                                      : Eigen::Vector3d(-1.0, -1.0, 0.0);
  const Eigen::Vector3d spot = to_world(spot_g);
  sim.receive_trainer(fmt::format("(ball (pos {} {} {})(vel 0 0 0))", spot.x(), spot.y(), radius));

  // The robot's start: the torso's ground point and heading now.
  const Eigen::Isometry3d torso = sim.world().torso_pose(robot);
  Eigen::Vector3d heading = torso.rotation() * Eigen::Vector3d::UnitY();
  heading.z() = 0.0;
  heading.normalize();
  const Eigen::Vector2d start = torso.translation().head<2>();
  const Eigen::Vector2d along = heading.head<2>();
  const Eigen::Vector2d left(-along.y(), along.x());

  const std::size_t support_foot = model.body_by_name(leg == robot::LegSide::Right ? "lfoot" : "rfoot");
  std::optional<agent::ParamKick> candidate_plan;
  if (trace != nullptr) {
    candidate_plan.emplace(model, kick_params);
    candidate_plan->start(leg, angles);
  }
  kick_once.go();
  KickDistanceResult result;
  const double kick_start = sim.server_time();
  const double duration = kick_params.duration();
  bool left_foot = false, robot_present = true, kick_over = false;
  const double half_length = sim.spec().field.length / 2.0, half_width = sim.spec().field.width / 2.0;
  Eigen::Vector3d ball_start = spot;
  ball_start.z() = radius;
  double kick_end = kick_start + duration;
  const double max_time = kick_start + duration + s.max_roll_s + kCycle;
  while (sim.server_time() < max_time) {
    sim.cycle();
    const Eigen::Vector3d ball = sim.world().ball_position();
    const double moved = (ball - ball_start).head<2>().norm();
    if (moved > s.leave_distance_m) left_foot = true;
    if (moved > 0.0 && sim.world().ball_velocity().norm() > s.stop_speed_mps) result.touched = true;
    if (robot_present && trace != nullptr) {
      const Eigen::Vector3d toe_w = sim.world().body_pose(robot, foot) * plan.toe_offset(leg);
      const double t = sim.server_time() - kick_start;
      const auto yaw_in_g = [&](const Eigen::Isometry3d& body) {
        const Eigen::Vector3d f = body.rotation() * Eigen::Vector3d::UnitY();
        return std::atan2(-f.dot(right), f.dot(forward));  // counter-clockwise from G's +y
      };
      trace->push_back({t, to_g(toe_w), to_g(ball), sim.world().torso_pose(robot).translation().z(),
                         candidate_plan->reached_toe(std::clamp(t, 0.0, duration)),
                         yaw_in_g(sim.world().torso_pose(robot)), yaw_in_g(sim.world().body_pose(robot, support_foot))});
    }
    if (robot_present) {
      const bool fallen = sim.world().torso_pose(robot).translation().z() < s.fall_height_m;
      if (fallen && !left_foot) {
        result.fell = true;
        break;
      }
      if (fallen) result.fell_after = true;
      if (!kick_over && !agent.motion().kicking() && sim.server_time() > kick_start + 2 * kCycle) {
        kick_over = true;
        kick_end = sim.server_time();
      }
      if (kick_over && left_foot) {
        sim.disconnect(id);  // the ball is away: the robot cannot change its roll any more
        robot_present = false;
      }
    }
    if (!robot_present) {
      const bool stopped = sim.world().ball_velocity().head<2>().norm() < s.stop_speed_mps;
      const bool out = std::abs(ball.x()) > half_length || std::abs(ball.y()) > half_width;
      if (stopped || out) break;
    } else if (kick_over && !left_foot && sim.server_time() > kick_end + s.follow_s &&
               sim.world().ball_velocity().norm() < s.stop_speed_mps) {
      break;  // the kick is over and the ball did not go anywhere
    }
  }
  result.kick_s = kick_end - kick_start;
  result.trial_s = sim.server_time();
  const Eigen::Vector2d d = sim.world().ball_position().head<2>() - start;
  result.longitudinal = d.dot(along);
  result.lateral = d.dot(left);
  result.distance = d.norm();
  return result;
}

opt::TrialOutcome KickDistanceTask::trial(const std::vector<double>& x, std::uint64_t seed) {
  const KickDistanceResult r = run(x, seed);
  if (r.fell) return {0.0, false};
  return {r.distance, true};
}

std::string KickDistanceTask::format_params(const opt::SearchSpace& space, const std::vector<double>& x) const {
  // The agent parameter layer (`kicklab agent --params`, AgentConfig::param_files) of the searched names.
  std::string text = "# kick-distance: the kick's parameters found (Table II/III names; m and degrees)\n[param_kick]\n";
  text += parameter_lines(space.names(), x);
  return text;
}

std::unique_ptr<KickDistanceTask> make_kick_distance_task(const opt::TaskFile& file) {
  KickDistanceSettings settings = KickDistanceSettings::from_toml(file.settings, file.path.string());
  return built_for_file(file, "kick-distance", [&] {
    return std::make_unique<KickDistanceTask>(std::move(settings), file.space.names());
  });
}

}  // namespace kicklab::tasks
