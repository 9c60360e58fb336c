#include "agent/agent.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/behavior/basic_player.hpp"
#include "agent/behavior/formation.hpp"
#include "agent/motion/ik_kicks.hpp"
#include "agent/motion/motion_manager.hpp"
#include "agent/motion/skill.hpp"
#include "agent/motion/walk/walk_sets.hpp"
#include "agent/world/field_model.hpp"
#include "agent/world/world_model.hpp"
#include "protocol/parse_error.hpp"
#include "protocol/perception.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

namespace {

// rcssserver3d's fixed simulation step: the server time between two perceptions when none was lost.
constexpr double kServerCycle = 0.02;
constexpr int kRobotTypes = 5;
constexpr int kMaxUnum = 11;
// Hinge velocities below this are sent as 0 (no "-0.0000" on the wire); far below any controller output
// that moves a joint.
constexpr double kZeroVelocity = 5e-5;

void check_config(const AgentConfig& c) {
  if (c.team.empty()) throw std::invalid_argument("agent: the team name is empty");
  // rcssserver3d reads the team name as one S-expression atom; keep to characters every team uses.
  for (const char ch : c.team) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
      throw std::invalid_argument(
          fmt::format("agent: team name '{}' has '{}' (letters, digits, '_' and '-' only)", c.team, ch));
  }
  if (c.unum < 0 || c.unum > kMaxUnum)
    throw std::invalid_argument(fmt::format("agent: unum {} is not 0..11 (0: the server picks)", c.unum));
  if (c.robot_type < 0 || c.robot_type >= kRobotTypes)
    throw std::invalid_argument(fmt::format("agent: robot type {} is not 0..4", c.robot_type));
}

// The pipeline in running order. The motion layer's Odometry reaches the world model one cycle later: the
// localizer declares it as used from the previous cycle (core/module.hpp).
std::vector<ModuleInfo> pipeline() {
  std::vector<ModuleInfo> modules = WorldModel::modules();
  modules.push_back(module_info<BasicPlayer>());
  modules.push_back(module_info<MotionManager>());
  return modules;
}

Parameters load_parameters(const AgentConfig& c) {
  Parameters params = load_agent_parameters(c.robot_type, c.param_files, c.data_dir);
  if (!c.param_overlay.empty()) params.overlay_text(c.param_overlay, "candidate");
  return params;
}

SkillLibrary load_skills(const robot::RobotModel& model, const Parameters& params,
                         const std::filesystem::path& data_dir) {
  SkillLibrary skills(model, params);
  skills.load_dir(skills_dir(data_dir));
  return skills;
}

}  // namespace

struct Agent::Impl {
  Impl(const AgentConfig& c)
      : params(load_parameters(c)),
        model(robot::load_nao(c.robot_type, c.data_dir)),
        field(load_default_field_model(c.data_dir)),
        skills(load_skills(model, params, c.data_dir)),
        world(model, params, field, c.team, c.seed),
        behavior(load_default_kickoff_formation(c.data_dir), params, skills, c.unum),
        motion(model, params, skills, walk::load_walk_sets(c.robot_type, c.data_dir, c.walk_files, c.walk_set_layers)) {}

  Parameters params;
  robot::RobotModel model;
  FieldModel field;
  SkillLibrary skills;
  WorldModel world;
  BasicPlayer behavior;
  MotionManager motion;
  protocol::PerceptionParser parser;
  std::optional<IkKicks> ik_kicks;  // built on first use (Agent::ik_kicks)
  std::optional<double> last_time;
  std::string reply;
};

Agent::Agent(AgentConfig config) : config_(std::move(config)) {
  check_config(config_);
  const std::vector<ModuleInfo> modules = pipeline();
  const std::vector<std::string_view> inputs = WorldModel::inputs();
  check_module_order(modules, inputs);
  impl_ = std::make_unique<Impl>(config_);
}

Agent::~Agent() = default;

const IkKicks& Agent::ik_kicks() {
  if (!impl_->ik_kicks) impl_->ik_kicks.emplace(impl_->model, impl_->skills, impl_->params, config_.data_dir);
  return *impl_->ik_kicks;
}

std::string Agent::connect() {
  return fmt::format("(scene rsg/agent/nao/nao_hetero.rsg {})", config_.robot_type);
}

std::string Agent::act(std::string_view perception) {
  Impl& m = *impl_;
  const protocol::Perception* p = nullptr;
  try {
    p = &m.parser.parse(perception);
  } catch (const protocol::ParseError&) {
    ++faults_;  // keep the last good state; the server still gets its (syn) so sync mode goes on
    return config_.sync ? "(syn)" : "";
  }
  std::string& out = m.reply;
  out.clear();
  if (cycles_ == 0) {
    out += fmt::format("(init (unum {})(teamname {}))", config_.unum, config_.team);
  }
  ++cycles_;
  if (p->time) {
    if (m.last_time) {
      const double gap = *p->time - *m.last_time;
      const long cycles = std::lround(gap / kServerCycle);
      if (cycles > 1) lost_cycles_ += static_cast<std::uint64_t>(cycles - 1);
    }
    m.last_time = *p->time;
  }

  m.world.update(*p, m.motion.odometry());
  const MotionStatus motion = m.motion.status();
  const BehaviorInput in{m.world.game(), m.world.body(),    m.world.self(),
                         m.world.ball(), m.world.players(), motion};
  BehaviorOutput decided;
  m.behavior.execute(in, decided);
  if (decided.beam && beam_allowed(m.world.game().play_mode)) {
    const auto& b = *decided.beam;
    out += fmt::format("(beam {:.4f} {:.4f} {:.4f})", b.x, b.y, b.rot_deg);
    m.world.on_beam(b.x, b.y, b.rot_deg);
  }
  m.motion.update(decided.motion, m.world.body(), m.world.game());
  const std::vector<double>& v = m.motion.velocities();
  for (std::size_t j = 0; j < m.model.joints.size() && j < v.size(); ++j) {
    const double value = std::abs(v[j]) < kZeroVelocity ? 0.0 : v[j];
    out += fmt::format("({} {:.4f})", m.model.joints[j].effector, value);
  }
  // The behaviour's own message, else the world model's team message (pose, fall, ball) when it is our turn.
  const std::string say = decided.say ? *decided.say : m.world.team_message(decided.roles);
  if (!say.empty()) out += fmt::format("(say {})", say);
  if (config_.sync) out += "(syn)";
  return out;
}

const WorldModel& Agent::world() const { return impl_->world; }
const MotionManager& Agent::motion() const { return impl_->motion; }
const Parameters& Agent::parameters() const { return impl_->params; }
const BasicPlayer& Agent::behavior() const { return impl_->behavior; }
void Agent::set_task(std::unique_ptr<Behavior> task) { impl_->behavior.set_task(std::move(task)); }

std::string Agent::describe_modules() const {
  const std::vector<ModuleInfo> modules = pipeline();
  return kicklab::agent::describe_modules(modules);
}

}  // namespace kicklab::agent
