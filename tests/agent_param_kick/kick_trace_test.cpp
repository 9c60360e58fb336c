// Scratch: a trace of the expert kick in the simulator (printed), for tuning the kick's fixed data.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "agent/agent.hpp"
#include "agent/behavior/behavior.hpp"
#include "agent/core/parameters.hpp"
#include "agent/motion/motion_manager.hpp"
#include "agent/motion/param_kick/param_kick.hpp"
#include "match/agent_player.hpp"
#include "robot/model.hpp"
#include "server/simulation.hpp"

namespace kicklab::agent {
namespace {

class KickNow : public Behavior {
 public:
  std::string_view name() const override { return "kick_now"; }
  bool is_ready(const BehaviorInput&) const override { return true; }
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override {
    if (asked_ && in.motion.busy) done_ = true;
    out.motion.kind = MotionRequest::Kind::Stand;
    if (go && !done_) {
      out.motion.kind = MotionRequest::Kind::Kick;
      out.motion.kick = "right";
      asked_ = true;
    }
    out.motion.head_scan = false;
    return done_;
  }
  bool go = false;

 private:
  bool asked_ = false, done_ = false;
};

TEST(ParamKickTrace, Expert) {
  const robot::RobotModel model = robot::load_nao(0);
  Parameters params = load_agent_parameters(0);
  const char* overlay = std::getenv("KICK_PARAMS");
  if (overlay != nullptr) params.overlay_text(overlay, "env");
  ParamKick plan(model, ParamKickParams::from(params));
  server::SimulationOptions options;
  options.seed = 1;
  options.physics = sim::PhysicsMode::Fast;
  server::Simulation sim(options);
  AgentConfig config;
  config.team = "kick";
  config.unum = 1;
  if (overlay != nullptr) config.param_overlay = overlay;
  auto owned = std::make_unique<match::AgentPlayer>(config);
  Agent& agent = owned->agent();
  auto b = std::make_unique<KickNow>();
  KickNow& kick = *b;
  agent.set_task(std::move(b));
  const auto id = sim.connect_inprocess(std::move(owned), "trace");
  for (int i = 0; i < 50; ++i) {
    sim.cycle();
    const auto info = sim.agent(id);
    if (info && info->robot && info->unum != 0) break;
  }
  const sim::RobotId robot = *sim.agent(id)->robot;
  sim.receive_trainer("(playMode PlayOn)");
  const double z = sim.world().torso_pose(robot).translation().z();
  sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move -10 0 {} -90))", z));
  for (int i = 0; i < 30; ++i) sim.cycle();
  std::vector<double> angles(model.joints.size());
  for (std::size_t j = 0; j < angles.size(); ++j) angles[j] = sim.world().joint_angle(robot, j);
  plan.start(robot::LegSide::Right, angles);
  for (const auto& u : plan.unreachable_phases()) std::printf("unreachable: %s\n", u.c_str());
  const Eigen::Vector3d toe = plan.strike_toe(), reached = plan.reached_toe(plan.phase_end(KickPhase::Strike));
  std::printf("strike toe planned %.3f %.3f %.3f reached %.3f %.3f %.3f support %.3f %.3f\n", toe.x(), toe.y(),
              toe.z(), reached.x(), reached.y(), reached.z(), plan.support_spot().x(), plan.support_spot().y());
  for (int k = 0; k <= 7; ++k) {
    const double tk = k == 0 ? 0.0 : plan.phase_end(static_cast<KickPhase>(k - 1));
    const KickFrame f = plan.frame(tk);
    const Eigen::Vector3d up = f.torso.rotation() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d rt = plan.reached_toe(tk), rs = plan.reached_toe_from_support(tk);
    std::printf("key %d t %.2f torso (%.3f %.3f %.3f) up (%.2f %.2f %.2f) sup (%.3f %.3f %.3f) kick (%.3f %.3f %.3f) toe reached G (%.3f %.3f %.3f) S (%.3f %.3f %.3f) pitch %.1f\n",
                k, tk, f.torso.translation().x(), f.torso.translation().y(), f.torso.translation().z(), up.x(), up.y(), up.z(),
                f.support_sole.translation().x(), f.support_sole.translation().y(), f.support_sole.translation().z(),
                f.kick_sole.translation().x(), f.kick_sole.translation().y(), f.kick_sole.translation().z(), rt.x(), rt.y(), rt.z(),
                rs.x(), rs.y(), rs.z(), plan.reached_torso_pitch(tk) * 57.3);
    std::vector<double> q;
    plan.targets(tk, q);
    std::printf("   right leg deg:");
    for (auto j : robot::leg_joints(model, robot::LegSide::Right)) std::printf(" %.1f", q[j] * 57.3);
    std::printf("   left leg deg:");
    for (auto j : robot::leg_joints(model, robot::LegSide::Left)) std::printf(" %.1f", q[j] * 57.3);
    std::printf("\n");
  }
  kick.go = true;
  const auto lfoot = model.body_by_name("lfoot"), rfoot = model.body_by_name("rfoot");
  for (int i = 0; i < 140; i += 3) {
    for (int c = 0; c < 2; ++c) sim.cycle();
    if (std::getenv("TRACE") == nullptr) break;
    sim.cycle();
    const Eigen::Isometry3d t = sim.world().torso_pose(robot);
    const Eigen::Vector3d up = t.rotation() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d l = sim.world().body_pose(robot, lfoot).translation();
    const Eigen::Vector3d r = sim.world().body_pose(robot, rfoot).translation();
    const double kt = agent.motion().kick_time();
    std::printf("t %.2f kick %.2f phase %d up (%.2f %.2f %.2f) torso (%.3f %.3f %.3f) lf (%.3f %.3f %.3f) rf (%.3f %.3f %.3f)\n",
                i * 0.02, kt, agent.motion().kick() ? static_cast<int>(agent.motion().kick()->phase(kt)) : -1, up.x(),
                up.y(), up.z(), t.translation().x(), t.translation().y(), t.translation().z(), l.x(), l.y(), l.z(), r.x(),
                r.y(), r.z());
  }
}

}  // namespace
}  // namespace kicklab::agent
