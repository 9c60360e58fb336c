// Jouandeau & Hugel's parametrised kick (agent/motion/param_kick): Table I's phase times in the generator
// and in the motion layer on the embedded simulator, and the three positions met by the IK (FK of the
// solution) for reachable parameters; the expert's out-of-reach positions are reported.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "agent/agent.hpp"
#include "agent/behavior/behavior.hpp"
#include "agent/core/parameters.hpp"
#include "agent/motion/motion_manager.hpp"
#include "agent/motion/param_kick/param_kick.hpp"
#include "match/agent_player.hpp"
#include "robot/leg_ik.hpp"
#include "robot/model.hpp"
#include "server/simulation.hpp"

namespace kicklab::agent {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The crouched stand's angles (data/agent/defaults/motion.toml) on both legs, everything else 0.
std::vector<double> stand_angles(const robot::RobotModel& model, const Parameters& p) {
  std::vector<double> q(model.joints.size(), 0.0);
  for (const robot::LegSide side : {robot::LegSide::Left, robot::LegSide::Right}) {
    const auto j = robot::leg_joints(model, side);
    q[j[2]] = p.get("motion.stand.hip_pitch_deg") * kDeg;
    q[j[3]] = p.get("motion.stand.knee_pitch_deg") * kDeg;
    q[j[4]] = p.get("motion.stand.ankle_pitch_deg") * kDeg;
  }
  return q;
}

TEST(ParamKick, PhasesTakeTableOneTimes) {
  const robot::RobotModel model = robot::load_nao(0);
  const Parameters params = load_agent_parameters(0);
  const ParamKickParams p = ParamKickParams::from(params);
  const std::array<double, kKickPhases> table_one = {0.22, 0.30, 0.60, 0.40, 0.30, 0.11, 0.11};
  double end = 0.0;
  ParamKick kick(model, p);
  kick.start(robot::LegSide::Right, stand_angles(model, params));
  for (std::size_t i = 0; i < kKickPhases; ++i) {
    EXPECT_DOUBLE_EQ(p.phase_s[i], table_one[i]) << "phase " << i;
    end += table_one[i];
    const auto phase = static_cast<KickPhase>(i);
    EXPECT_NEAR(kick.phase_end(phase), end, 1e-12);
    EXPECT_EQ(kick.phase(end - 1e-3), phase) << "just before the end of phase " << i;
    if (i + 1 < kKickPhases) {
      EXPECT_EQ(kick.phase(end + 1e-3), static_cast<KickPhase>(i + 1));
    }
  }
  EXPECT_NEAR(p.duration(), 2.04, 1e-12);
  EXPECT_NEAR(kick.duration(), 2.04, 1e-12);
}

// Reachable positions: the toe tip at the parameters' offsets from the support foot's ankle and the torso
// pitch.
TEST(ParamKick, GeneratorMeetsReachablePositions) {
  const robot::RobotModel model = robot::load_nao(0);
  Parameters params = load_agent_parameters(0);
  params.overlay_text(
      "[param_kick]\n"
      "xToe0 = -0.03\nzToe0 = 0.01\nangT0 = -8.0\nangFS0 = 15.0\n"
      "xToe = 0.09\nzToe = 0.0\nangT1 = -4.0\nangFS1 = 0.0\n"
      "xToe2 = 0.13\nzToe2 = 0.03\nangT2 = 0.0\nangFS2 = -10.0\n",
      "reachable");
  const ParamKickParams p = ParamKickParams::from(params);
  for (const robot::LegSide leg : {robot::LegSide::Right, robot::LegSide::Left}) {
    ParamKick kick(model, p);
    kick.start(leg, stand_angles(model, params));
    const double side = leg == robot::LegSide::Right ? 1.0 : -1.0;
    const std::array<KickPhase, 3> ends = {KickPhase::Backward, KickPhase::Strike, KickPhase::Forward};
    for (std::size_t i = 0; i < 3; ++i) {
      const double t = kick.phase_end(ends[i]);
      const KickPosition& want = p.positions[i];
      const Eigen::Vector3d toe = kick.reached_toe_from_support(t);
      EXPECT_NEAR(toe.x(), side * p.swing_lateral, 0.005) << "position " << i;
      EXPECT_NEAR(toe.y(), want.x_toe, 0.003) << "position " << i;
      EXPECT_NEAR(toe.z(), want.z_toe, 0.003) << "position " << i;
      EXPECT_NEAR(kick.reached_torso_pitch(t), want.torso_pitch, 0.5 * kDeg) << "position " << i;
    }
    for (const std::string& u : kick.unreachable_phases()) {
      EXPECT_EQ(u.find("backward"), std::string::npos) << u;
      EXPECT_EQ(u.find("strike"), std::string::npos) << u;
      EXPECT_EQ(u.find("forward"), std::string::npos) << u;
    }
  }
}

// Table II's strike and forward positions lie beyond kicklab's Nao's leg: reported, and the toe at strike
// stays at the asked height, as far forward as the leg reaches.
TEST(ParamKick, ExpertStrikeIsReportedOutOfReach) {
  const robot::RobotModel model = robot::load_nao(0);
  const Parameters params = load_agent_parameters(0);
  ParamKick kick(model, ParamKickParams::from(params));
  kick.start(robot::LegSide::Right, stand_angles(model, params));
  EXPECT_FALSE(kick.reachable());
  bool strike = false;
  for (const std::string& u : kick.unreachable_phases()) strike = strike || u.find("strike: kicking leg") == 0;
  EXPECT_TRUE(strike);
  const Eigen::Vector3d toe = kick.reached_toe_from_support(kick.phase_end(KickPhase::Strike));
  EXPECT_NEAR(toe.z(), 0.007, 0.003);
  EXPECT_GT(toe.y(), 0.08);
  EXPECT_LT(toe.y(), 0.22);
  // The backward position (reachable for the kicking leg) is met.
  const Eigen::Vector3d back = kick.reached_toe_from_support(kick.phase_end(KickPhase::Backward));
  EXPECT_NEAR(back.y(), -0.140, 0.003);
  EXPECT_NEAR(back.z(), 0.025, 0.003);
}

class KickOnceNow : public Behavior {
 public:
  std::string_view name() const override { return "kick_once_now"; }
  bool is_ready(const BehaviorInput&) const override { return true; }
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override {
    if (asked_ && in.motion.busy) done_ = true;
    out.motion.kind = MotionRequest::Kind::Stand;
    if (go && !done_) {
      out.motion.kind = MotionRequest::Kind::Kick;
      out.motion.kick = "right";
      asked_ = true;
    }
    return done_;
  }
  bool go = false;

 private:
  bool asked_ = false, done_ = false;
};

// On the simulator the motion layer plays the kick for 2.04 s (+- one cycle), falls or not.
TEST(ParamKick, MotionLayerIsBusyForTheKicksDuration) {
  server::SimulationOptions options;
  options.seed = 5;
  options.physics = sim::PhysicsMode::Fast;
  server::Simulation sim(options);
  AgentConfig config;
  config.team = "kick";
  config.unum = 1;
  auto owned = std::make_unique<match::AgentPlayer>(config);
  Agent& agent = owned->agent();
  auto behaviour = std::make_unique<KickOnceNow>();
  KickOnceNow& kick = *behaviour;
  agent.set_task(std::move(behaviour));
  const auto id = sim.connect_inprocess(std::move(owned), "param-kick-test");
  for (int i = 0; i < 50; ++i) {
    sim.cycle();
    const auto info = sim.agent(id);
    if (info && info->robot && info->unum != 0) break;
  }
  ASSERT_TRUE(sim.agent(id)->robot);
  const sim::RobotId robot = *sim.agent(id)->robot;
  sim.receive_trainer("(playMode PlayOn)");
  const double z = sim.world().torso_pose(robot).translation().z();
  sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move -10 0 {} -90))", z));
  for (int i = 0; i < 30; ++i) sim.cycle();
  EXPECT_FALSE(agent.motion().busy());
  kick.go = true;
  int busy = 0, first = -1, last = -1;
  for (int i = 0; i < 200; ++i) {
    sim.cycle();
    if (agent.motion().kicking()) {
      ++busy;
      if (first < 0) first = i;
      last = i;
    }
  }
  // Started on one cycle, finished 102 cycles (2.04 s) later: busy after 101 of them.
  EXPECT_NEAR(busy * 0.02, 2.04, 0.02 + 1e-9);
  EXPECT_EQ(last - first + 1, busy);
  EXPECT_FALSE(agent.motion().kicking());  // (busy again afterwards: the stand or a get-up plays)
  ASSERT_NE(agent.motion().kick(), nullptr);
  EXPECT_NEAR(agent.motion().kick_time(), 2.04, 1e-9);
}

TEST(ParamKick, UnknownKickNameIsAnError) {
  EXPECT_FALSE(param_kick_leg("center").has_value());
  EXPECT_EQ(param_kick_leg("left"), robot::LegSide::Left);
  EXPECT_EQ(param_kick_leg("right"), robot::LegSide::Right);
}

}  // namespace
}  // namespace kicklab::agent
