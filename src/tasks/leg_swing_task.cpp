#include "tasks/leg_swing_task.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string_view>

#include "agent/agent.hpp"
#include "agent/motion/joint_control.hpp"
#include "agent/motion/joint_request.hpp"
#include "agent/motion/skill.hpp"
#include "agent/motion/skill_player.hpp"
#include "protocol/perception.hpp"
#include "server/inprocess_agent.hpp"
#include "server/simulation.hpp"
#include "tasks/skill_override_agent.hpp"
#include "tasks/trial_agent.hpp"

namespace kicklab::tasks {

namespace {

constexpr double kCycle = 0.02;                   // s, one simulation cycle (rcssserver3d's step)
constexpr std::string_view kSkillName = "leg_swing";  // the skill the skill file must define
constexpr std::string_view kPrefix = "leg_swing.";    // the skill's parameters: $leg_swing.<name>
constexpr double kDegree = std::numbers::pi / 180.0;

double required_number(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node* n = t.get(key);
  if (n == nullptr) throw opt::OptError(origin + ": [settings] misses '" + key + "'");
  const auto v = n->value<double>();
  if (!v || !std::isfinite(*v)) {
    throw opt::OptError(origin + ":" + std::to_string(n->source().begin.line) + ": settings." + key +
                        " must be a number");
  }
  return *v;
}

double required_nonnegative(const toml::table& t, const std::string& key, const std::string& origin) {
  const double v = required_number(t, key, origin);
  if (v < 0.0) throw opt::OptError(origin + ": settings." + key + " must be >= 0");
  return v;
}


// Cos of the torso's tilt from vertical (1 upright, 0 lying).
double torso_up_z(const sim::World& world, sim::RobotId robot) {
  return (world.torso_pose(robot).rotation() * Eigen::Vector3d::UnitZ()).z();
}

std::filesystem::path data_root(const std::filesystem::path& data_dir) {
  return data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir;
}

}  // namespace

LegSwingSettings LegSwingSettings::from_toml(const toml::table& t, const std::string& origin,
                                             const std::filesystem::path& data_dir) {
  static const std::set<std::string> keys = {
      "robot_type",   "skill_file",  "start_x",       "start_y",     "settle_time_s", "ball_time_s",
      "ball_ahead_m", "ball_side_m", "ball_spread_m", "roll_time_s", "fall_tilt_deg", "skill"};
  for (const auto& [key, value] : t) {
    if (!keys.contains(std::string(key.str()))) {
      throw opt::OptError(origin + ":" + std::to_string(value.source().begin.line) + ": unknown key settings." +
                          std::string(key.str()) + " for the leg-swing task");
    }
  }
  LegSwingSettings s;
  const double type = required_number(t, "robot_type", origin);
  if (type != std::floor(type) || type < 0 || type > 4) {
    throw opt::OptError(origin + ": settings.robot_type must be 0..4");
  }
  s.robot_type = static_cast<int>(type);
  const toml::node* file = t.get("skill_file");
  if (file == nullptr || !file->is_string()) throw opt::OptError(origin + ": settings.skill_file must be a path");
  s.skill_file = data_root(data_dir) / *file->value<std::string>();
  s.start_x = required_number(t, "start_x", origin);
  s.start_y = required_number(t, "start_y", origin);
  s.settle_time_s = required_nonnegative(t, "settle_time_s", origin);
  s.ball_time_s = required_nonnegative(t, "ball_time_s", origin);
  s.ball_ahead_m = required_number(t, "ball_ahead_m", origin);
  s.ball_side_m = required_number(t, "ball_side_m", origin);
  s.ball_spread_m = required_nonnegative(t, "ball_spread_m", origin);
  s.roll_time_s = required_nonnegative(t, "roll_time_s", origin);
  s.fall_tilt_deg = required_number(t, "fall_tilt_deg", origin);
  if (s.fall_tilt_deg <= 0.0 || s.fall_tilt_deg >= 90.0) {
    throw opt::OptError(origin + ": settings.fall_tilt_deg must be in (0, 90)");
  }
  if (const toml::node* skill = t.get("skill")) {
    if (!skill->is_table()) throw opt::OptError(origin + ": settings.skill must be a table");
    for (const auto& [key, value] : *skill->as_table()) {
      const auto v = value.value<double>();
      if (!v) {
        throw opt::OptError(origin + ":" + std::to_string(value.source().begin.line) + ": settings.skill." +
                            std::string(key.str()) + " must be a number");
      }
      s.skill[std::string(key.str())] = *v;
    }
  }
  return s;
}

LegSwingTask::LegSwingTask(LegSwingSettings settings, std::vector<std::string> parameters,
                           std::filesystem::path data_dir)
    : settings_(std::move(settings)),
      parameters_(std::move(parameters)),
      data_dir_(std::move(data_dir)),
      model_(robot::load_nao(settings_.robot_type, data_dir_)),
      agent_params_(agent::load_agent_parameters(settings_.robot_type, {}, data_dir_)) {
  for (const std::string& p : parameters_) {
    if (settings_.skill.contains(p)) {
      throw opt::OptError("leg-swing: '" + p + "' is both a searched parameter and a settings.skill key");
    }
  }
  // Loading the skill once with the initial parameters checks the file, and that every parameter the
  // skill reads is declared (a searched one missing from the task file is an unknown $leg_swing.<name>).
  const agent::Parameters p = skill_parameters(std::vector<double>(parameters_.size(), 0.0));
  agent::SkillLibrary library(model_, p);
  library.load_file(settings_.skill_file);
  library.get(kSkillName);
}

agent::Parameters LegSwingTask::skill_parameters(const std::vector<double>& x) const {
  if (x.size() != parameters_.size()) {
    throw std::invalid_argument(fmt::format("leg-swing: {} parameters for a space of {}", x.size(), parameters_.size()));
  }
  agent::Parameters p = agent_params_;
  for (const auto& [key, value] : settings_.skill) p.declare(std::string(kPrefix) + key, value);
  for (std::size_t i = 0; i < x.size(); ++i) p.declare(std::string(kPrefix) + parameters_[i], x[i]);
  return p;
}

LegSwingResult LegSwingTask::run(const std::vector<double>& x, std::uint64_t seed) {
  const LegSwingSettings& s = settings_;
  const agent::Parameters params = skill_parameters(x);
  agent::SkillLibrary library(model_, params);
  library.load_file(s.skill_file);
  const agent::Skill& swing = library.get(kSkillName);

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double ball_dx = s.ball_spread_m * unit(rng);
  const double ball_dy = s.ball_spread_m * unit(rng);

  server::SimulationOptions options;
  options.seed = seed;
  options.data_dir = data_dir_;
  server::Simulation sim(options);
  auto owned = std::make_unique<SkillOverrideAgent>(
      trial_agent_config("legswing", s.robot_type, data_dir_, seed), model_, agent_params_);
  SkillOverrideAgent& player = *owned;
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "leg-swing-trial");

  LegSwingResult result;
  const double min_up_z = std::cos(s.fall_tilt_deg * kDegree);
  std::optional<sim::RobotId> robot;
  // Cycles for `seconds`, watching for a fall once the robot stands where the trial put it.
  bool watching = false;
  double swing_start = 0.0;
  const auto run_for = [&](double seconds, auto until) {
    if (result.fell) return true;  // a fallen trial is over: the rest would only cost time
    const long cycles = std::lround(seconds / kCycle);
    for (long i = 0; i < cycles; ++i) {
      sim.cycle();
      if (watching && torso_up_z(sim.world(), *robot) < min_up_z) {
        result.fell = true;
        result.fall_s = sim.server_time() - swing_start;
        return true;
      }
      if (until()) return true;
    }
    return false;
  };
  const auto never = [] { return false; };

  // Scene, init and beam; then play on and the trainer's move to the start, facing +x.
  const bool placed = run_for(s.settle_time_s, [&] {
    const auto info = sim.agent(id);
    return info && info->robot && info->unum != 0;
  });
  if (!placed) throw std::runtime_error("leg-swing: the agent did not get a robot");
  robot = sim.agent(id)->robot;
  sim.receive_trainer("(playMode PlayOn)");
  const double z = sim.world().torso_pose(*robot).translation().z();
  sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move {} {} {} 0))", s.start_x, s.start_y, z));
  run_for(s.settle_time_s, never);
  watching = true;

  // The ball at rest before the right foot (its nominal spot relative to the torso plus the seed's offset).
  const Eigen::Isometry3d torso = sim.world().torso_pose(*robot);
  const Eigen::Vector3d ball_local(s.ball_ahead_m + ball_dx, s.ball_side_m + ball_dy, 0.0);
  // The torso's frame: +y forward, +x to the right (the model's convention), flattened onto the ground.
  Eigen::Vector3d heading = torso.rotation() * Eigen::Vector3d::UnitY();
  heading.z() = 0.0;
  heading.normalize();
  const Eigen::Vector3d left(-heading.y(), heading.x(), 0.0);
  const Eigen::Vector3d spot = torso.translation() + ball_local.x() * heading + ball_local.y() * left;
  const double radius = sim.spec().ball.radius;
  sim.receive_trainer(fmt::format("(ball (pos {} {} {})(vel 0 0 0))", spot.x(), spot.y(), radius));
  run_for(s.ball_time_s, never);
  const Eigen::Vector3d ball_start = sim.world().ball_position();

  swing_start = sim.server_time();
  player.play(swing);
  run_for(swing.duration() + s.settle_time_s, [&] { return player.done(); });
  result.swing_s = sim.server_time() - swing_start;
  run_for(s.roll_time_s, never);
  const Eigen::Vector3d ball_end = sim.world().ball_position();
  result.distance = (ball_end - ball_start).head<2>().norm();
  return result;
}

opt::TrialOutcome LegSwingTask::trial(const std::vector<double>& x, std::uint64_t seed) {
  const LegSwingResult r = run(x, seed);
  if (r.fell) return {0.0, false};
  return {r.distance, true};
}

std::string LegSwingTask::format_params(const opt::SearchSpace& space, const std::vector<double>& x) const {
  // A parameter layer for the swing skill: the [leg_swing] table it reads its $leg_swing.<name> from.
  std::string text = "# leg-swing: the best swing found (degrees)\n[leg_swing]\n";
  text += parameter_lines(space.names(), x);
  return text;
}

std::unique_ptr<OptimizationTask> make_leg_swing_task(const opt::TaskFile& file) {
  const std::string origin = file.path.string();
  LegSwingSettings settings = LegSwingSettings::from_toml(file.settings, origin);
  try {
    return std::make_unique<LegSwingTask>(std::move(settings), file.space.names());
  } catch (const opt::OptError&) {
    throw;
  } catch (const std::exception& e) {
    throw opt::OptError(origin + ": leg-swing: " + e.what());
  }
}

}  // namespace kicklab::tasks
