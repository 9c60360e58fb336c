#pragma once
// One IK kick on the embedded simulator: the kicklab agent (its world model, motion manager and skill
// player, so the kick follows the agent's own ball estimate) stands with the ball placed at the kick's
// offset by the trainer, then a tiny behaviour asks for the kick's skill with MotionRequest::ball; the
// trial measures where the ball went relative to the robot's heading and whether the robot fell.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>

#include "agent/agent.hpp"
#include "agent/behavior/behavior.hpp"
#include "agent/motion/motion_manager.hpp"
#include "server/inprocess_agent.hpp"
#include "server/simulation.hpp"

namespace kicklab::ik_kick_test {

constexpr double kCycle = 0.02;  // s

struct KickTrial {
  bool fell = false;           // the torso tilted beyond 45 degrees before the ball had moved 0.1 m
  bool fell_after = false;     // fell at any time in the trial
  double distance = 0.0;       // m, of the ball from its start at the end
  double direction = 0.0;      // rad, of the ball's displacement relative to the robot's heading, + = left
  bool kicked = false;         // the ball moved more than 0.1 m
};

// Requests the kick once the robot has stood `settle_s`, with the ball estimate each cycle, then stands.
class KickOnce : public agent::Behavior {
 public:
  KickOnce(std::string skill, double settle_s) : skill_(std::move(skill)), settle_(settle_s) {}
  std::string_view name() const override { return "kick-once"; }
  bool is_ready(const agent::BehaviorInput&) const override { return true; }
  bool execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) override {
    out.motion.head_scan = false;
    out.motion.head_pitch = -45.0 * std::numbers::pi / 180.0;  // look at the feet
    if (in.ball.known) out.motion.ball = in.self.to_ground(in.ball.position);
    if (start_ < 0.0) start_ = in.game.server_time;
    if (done_ || in.game.server_time - start_ < settle_) {
      out.motion.kind = agent::MotionRequest::Kind::Stand;
      return false;
    }
    if (in.motion.busy && !started_ && std::getenv("KICKLAB_IK_DEBUG") && out.motion.ball) {
      std::printf("kick starts with the ball estimate at (%.3f %.3f)\n", out.motion.ball->x(), out.motion.ball->y());
    }
    if (in.motion.busy) started_ = true;
    if (started_ && !in.motion.busy) done_ = true;
    out.motion.kind = done_ ? agent::MotionRequest::Kind::Stand : agent::MotionRequest::Kind::Skill;
    out.motion.skill = skill_;
    return false;
  }

 private:
  std::string skill_;
  double settle_;
  double start_ = -1.0;
  bool started_ = false, done_ = false;
};

class AgentAdapter : public server::InProcessAgent {
 public:
  explicit AgentAdapter(agent::AgentConfig c) : agent_(std::move(c)) {}
  std::string connect() override { return agent_.connect(); }
  std::string act(std::string_view perception) override { return agent_.act(perception); }
  agent::Agent& agent() { return agent_; }

 private:
  agent::Agent agent_;
};

// `ball` = where the ball is put relative to the robot (x right, y forward; m).
inline KickTrial run_kick(const std::string& skill, const Eigen::Vector2d& ball, std::uint64_t seed,
                          bool noise = true, std::string param_overlay = {}) {
  server::SimulationOptions options;
  options.seed = seed;
  options.noise = noise;
  server::Simulation sim(options);
  agent::AgentConfig config;
  config.team = "ikkick";
  config.unum = 1;
  config.seed = seed;
  config.param_overlay = std::move(param_overlay);
  auto owned = std::make_unique<AgentAdapter>(config);
  AgentAdapter& adapter = *owned;
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "ik-kick-trial");
  for (int i = 0; i < 100; ++i) {
    sim.cycle();
    const auto info = sim.agent(id);
    if (info && info->robot && info->unum != 0) break;
  }
  const auto robot = *sim.agent(id)->robot;
  sim.receive_trainer("(playMode PlayOn)");
  const double start_x = -2.0, start_y = 0.0;
  const double z = sim.world().torso_pose(robot).translation().z();
  sim.receive_trainer(fmt::format("(agent (unum 1)(team Left)(move {} {} {} 0))", start_x, start_y, z));
  for (int i = 0; i < 25; ++i) sim.cycle();
  // The ball relative to the torso's levelled axes (forward = its y axis, right = its x axis).
  const auto place_ball = [&] {
    const Eigen::Isometry3d t = sim.world().torso_pose(robot);
    Eigen::Vector3d forward = t.rotation() * Eigen::Vector3d::UnitY();
    forward.z() = 0.0;
    forward.normalize();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d p = t.translation() + ball.x() * right + ball.y() * forward;
    sim.receive_trainer(fmt::format("(ball (pos {} {} 0.042)(vel 0 0 0))", p.x(), p.y()));
  };
  place_ball();
  constexpr double kSettle = 2.0;  // s: the stand, and the world model finding the ball
  adapter.agent().set_task(std::make_unique<KickOnce>(skill, kSettle));
  const auto up_z = [&] { return (sim.world().torso_pose(robot).rotation() * Eigen::Vector3d::UnitZ()).z(); };
  const double min_up = std::cos(45.0 * std::numbers::pi / 180.0);
  // The ball is held at its spot while the robot settles (the stand may nudge it).
  for (int i = 0; i < static_cast<int>(kSettle / kCycle) - 5; ++i) {
    sim.cycle();
    if (i % 10 == 0) place_ball();
  }
  const Eigen::Isometry3d torso = sim.world().torso_pose(robot);
  Eigen::Vector3d heading = torso.rotation() * Eigen::Vector3d::UnitY();
  heading.z() = 0.0;
  heading.normalize();
  const Eigen::Vector3d ball0 = sim.world().ball_position();
  KickTrial r;
  if (std::getenv("KICKLAB_IK_DEBUG")) {
    const Eigen::Vector3d rel = torso.inverse() * ball0;
    std::printf("heading (%.3f %.3f) ball in torso frame (%.3f %.3f %.3f)\n", heading.x(), heading.y(), rel.x(),
                rel.y(), rel.z());
  }
  constexpr double kTrial = 6.0;  // s: the kick (about 1.7 s) and the ball rolling out
  for (int i = 0; i < static_cast<int>(kTrial / kCycle); ++i) {
    sim.cycle();
    const Eigen::Vector3d d = sim.world().ball_position() - ball0;
    const bool moved = Eigen::Vector2d(d.x(), d.y()).norm() > 0.1;
    if (up_z() < min_up) {
      r.fell_after = true;
      if (!moved && !r.kicked) r.fell = true;
    }
    if (moved) r.kicked = true;
    if (std::getenv("KICKLAB_IK_DEBUG") && i % 5 == 0) {
      const Eigen::Vector3d b = sim.world().ball_position();
      std::printf("t %.2f ball (%.3f %.3f) up %.3f %s\n", i * kCycle, b.x(), b.y(), up_z(),
                  std::string(adapter.agent().motion().playing()).c_str());
    }
  }
  const Eigen::Vector3d d = sim.world().ball_position() - ball0;
  r.distance = Eigen::Vector2d(d.x(), d.y()).norm();
  r.direction = std::atan2(heading.x() * d.y() - heading.y() * d.x(), heading.x() * d.x() + heading.y() * d.y());
  return r;
}

}  // namespace kicklab::ik_kick_test
