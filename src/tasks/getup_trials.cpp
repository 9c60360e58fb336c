#include "tasks/getup_trials.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "agent/agent.hpp"
#include "agent/core/parameters.hpp"
#include "agent/motion/joint_control.hpp"
#include "agent/motion/joint_request.hpp"
#include "agent/motion/skill.hpp"
#include "agent/motion/skill_player.hpp"
#include "protocol/perception.hpp"
#include "referee/fouls.hpp"
#include "referee/referee.hpp"
#include "robot/model.hpp"
#include "server/inprocess_agent.hpp"
#include "server/simulation.hpp"
#include "tasks/skill_override_agent.hpp"
#include "tasks/trial_agent.hpp"

namespace kicklab::tasks {

namespace {

constexpr double kCycle = 0.02;  // s, one simulation cycle (rcssserver3d's step)

// The trial's settings ("getup_trial.*" in data/agent/defaults/getup.toml, per type in the overlays).
struct TrialSettings {
  double lean_spread = 0.0;      // deg: the fall skills' $getup_trial.lean is uniform in +-spread
  double roll_spread = 0.0;      // deg: $getup_trial.roll likewise (a sideways component of the fall)
  double start_x = 0.0, start_y = 0.0, start_spread = 0.0;  // m: where the robot stands before it falls
  double settle_time = 0.0;      // s the agent stands at its start before it is made to fall
  double fall_timeout = 0.0;     // s for the fall skill to lay the robot down
  double upright_max_tilt = 0.0; // rad: torso z-axis from vertical, standing
  double head_fraction = 0.0;    // standing: head higher than this fraction of its height before the fall
  double lying_max_tilt = 0.0;   // rad: torso z-axis from horizontal, lying
  double lying_torso_height = 0.0;  // m: lying: torso centre below this
  double still_time = 0.0;       // s the robot must stay upright to count as standing

  explicit TrialSettings(const agent::Parameters& p)
      : lean_spread(p.get("getup_trial.lean_spread")),
        roll_spread(p.get("getup_trial.roll_spread")),
        start_x(p.get("getup_trial.start_x")),
        start_y(p.get("getup_trial.start_y")),
        start_spread(p.get("getup_trial.start_spread")),
        settle_time(p.get("getup_trial.settle_time")),
        fall_timeout(p.get("getup_trial.fall_timeout")),
        upright_max_tilt(p.get("getup_trial.upright_max_tilt")),
        head_fraction(p.get("getup_trial.head_fraction")),
        lying_max_tilt(p.get("getup_trial.lying_max_tilt")),
        lying_torso_height(p.get("getup_trial.lying_torso_height")),
        still_time(p.get("getup_trial.still_time")) {}
};

// The simulator's ground truth of the robot's posture.
struct Posture {
  double up_z = 1.0;       // world z of the torso's up axis
  double forward_z = 0.0;  // world z of the torso's forward axis (< 0: face down)
  double torso_z = 0.0;    // m
  double head_z = 0.0;     // m
};

Posture posture(const sim::World& world, sim::RobotId robot, std::size_t head) {
  const Eigen::Isometry3d torso = world.torso_pose(robot);
  Posture p;
  p.up_z = (torso.rotation() * Eigen::Vector3d::UnitZ()).z();
  p.forward_z = (torso.rotation() * Eigen::Vector3d::UnitY()).z();
  p.torso_z = torso.translation().z();
  p.head_z = world.body_pose(robot, head).translation().z();
  return p;
}

bool lying(const Posture& p, const TrialSettings& s) {
  return std::abs(p.up_z) < std::sin(s.lying_max_tilt) && p.torso_z < s.lying_torso_height;
}

bool upright(const Posture& p, const TrialSettings& s, double standing_head_z) {
  return p.up_z > std::cos(s.upright_max_tilt) && p.head_z > s.head_fraction * standing_head_z;
}


struct TrialOutcome {
  bool success = false;
  double time = 0.0;      // s from lying to standing
  int self_collisions = 0;  // the referee's self-collision fouls during the get-up
};

// Runs cycles until `pred()` or `seconds`; true when pred() held.
template <class Pred>
bool run_until(server::Simulation& sim, double seconds, Pred pred) {
  const long cycles = std::lround(seconds / kCycle);
  for (long i = 0; i < cycles; ++i) {
    sim.cycle();
    if (pred()) return true;
  }
  return false;
}

TrialOutcome run_trial(const GetupTrialsConfig& config, const robot::RobotModel& model,
                       const agent::Parameters& base_params, const TrialSettings& s, std::uint64_t trial_seed) {
  std::mt19937_64 rng(trial_seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);

  // This trial's fall: the fall skill of the side with a seeded lean.
  agent::Parameters fall_params = base_params;
  fall_params.set("getup_trial.lean", s.lean_spread * unit(rng));
  fall_params.set("getup_trial.roll", s.roll_spread * unit(rng));
  agent::SkillLibrary fall_skills(model, fall_params);
  fall_skills.load_dir(agent::skills_dir(config.data_dir));
  const agent::Skill& fall_skill =
      fall_skills.get(config.side == FallSide::Front ? "fall_front" : "fall_back");

  server::SimulationOptions options;
  options.seed = trial_seed;
  options.data_dir = config.data_dir;
  server::Simulation sim(options);
  const agent::AgentConfig agent_config =
      trial_agent_config("getup", config.robot_type, config.data_dir, trial_seed);
  auto owned = std::make_unique<SkillOverrideAgent>(agent_config, model, base_params);
  SkillOverrideAgent& player = *owned;
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "getup-trial");

  // Scene, init and beam, then play on and a seeded start spot and heading.
  const bool placed = run_until(sim, s.settle_time, [&] {
    const auto info = sim.agent(id);
    return info && info->robot && info->unum != 0;
  });
  if (!placed) throw std::runtime_error("getup trials: the agent did not get a robot");
  const sim::RobotId robot = *sim.agent(id)->robot;
  const std::size_t head = model.body_by_name("head");
  sim.receive_trainer("(playMode PlayOn)");
  const double x = s.start_x + s.start_spread * unit(rng);
  const double y = s.start_y + s.start_spread * unit(rng);
  const double rot_deg = 180.0 * unit(rng);
  const double z = sim.world().torso_pose(robot).translation().z();
  sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move {} {} {} {}))", x, y, z, rot_deg));
  run_until(sim, s.settle_time, [] { return false; });
  const double standing_head_z = posture(sim.world(), robot, head).head_z;
  if (!upright(posture(sim.world(), robot, head), s, standing_head_z)) return {};  // never stood: a failure

  // The fall: lying by the simulator's ground truth, on the asked side, once the fall skill is over.
  player.play(fall_skill);
  double lying_since = -1.0;
  const bool fell = run_until(sim, s.fall_timeout, [&] {
    const Posture p = posture(sim.world(), robot, head);
    if (lying(p, s) && lying_since < 0.0) lying_since = sim.server_time();
    return lying_since >= 0.0 && player.done();
  });
  player.release();
  if (!fell) return {};
  const Posture down = posture(sim.world(), robot, head);
  if ((down.forward_z < 0.0) != (config.side == FallSide::Front)) return {};  // fell on the other side

  // The agent's own get-up: upright for still_time, starting within the time limit.
  const std::size_t fouls_before = sim.referee().fouls().size();
  double upright_since = -1.0;
  const bool stood = run_until(sim, config.time_limit + s.still_time, [&] {
    const double now = sim.server_time();
    if (upright(posture(sim.world(), robot, head), s, standing_head_z)) {
      if (upright_since < 0.0) upright_since = now;
    } else {
      upright_since = -1.0;
    }
    if (upright_since >= 0.0 && upright_since - lying_since > config.time_limit) return false;
    return upright_since >= 0.0 && now - upright_since >= s.still_time - 1e-9;
  });
  int self_collisions = 0;
  const std::vector<referee::Foul>& fouls = sim.referee().fouls();
  for (std::size_t f = fouls_before; f < fouls.size(); ++f) {
    self_collisions += fouls[f].type == referee::FoulType::SelfCollision ? 1 : 0;
  }
  if (!stood || upright_since - lying_since > config.time_limit) return {false, 0.0, self_collisions};
  return {true, upright_since - lying_since, self_collisions};
}

}  // namespace

GetupTrialsResult run_getup_trials(const GetupTrialsConfig& config) {
  if (config.trials < 0) throw std::invalid_argument("getup trials: negative trial count");
  const robot::RobotModel model = robot::load_nao(config.robot_type, config.data_dir);
  const agent::Parameters params = agent::load_agent_parameters(config.robot_type, {}, config.data_dir);
  const TrialSettings settings(params);
  // One stream of trial seeds per (seed, type, side), so every type and side sees different falls.
  std::mt19937_64 seeds(config.seed * 1000003ULL + static_cast<std::uint64_t>(config.robot_type) * 2ULL +
                        (config.side == FallSide::Front ? 0ULL : 1ULL));

  GetupTrialsResult result;
  result.trials = config.trials;
  for (int t = 0; t < config.trials; ++t) {
    const TrialOutcome o = run_trial(config, model, params, settings, seeds());
    result.self_collisions += o.self_collisions;
    if (!o.success) continue;
    ++result.successes;
    result.times.push_back(o.time);
  }
  if (!result.times.empty()) {
    std::vector<double> sorted = result.times;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size();
    result.median_time = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  }
  return result;
}

}  // namespace kicklab::tasks
