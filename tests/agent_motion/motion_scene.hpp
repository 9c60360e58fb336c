#pragma once
// One in-process agent on the embedded simulator whose effectors come from a motion-layer callback: the
// agent parses its perception (joint angles, time), hands them to the callback and sends the hinge
// velocities it returns, exactly as a TCP agent would. The test reads the simulator's ground truth.
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "agent/world/representations.hpp"
#include "protocol/perception.hpp"
#include "robot/model.hpp"
#include "server/inprocess_agent.hpp"
#include "server/simulation.hpp"

namespace kicklab::motion_test {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Called once per perception after init and beam; returns velocities (rad/s, model order).
using Controller = std::function<std::vector<double>(const agent::BodyState&, const agent::GameInfo&)>;

class MotionAgent : public server::InProcessAgent {
 public:
  MotionAgent(const robot::RobotModel& model, Controller controller, double beam_x, double beam_y)
      : model_(model), controller_(std::move(controller)), beam_x_(beam_x), beam_y_(beam_y) {
    body_.joint_angles.assign(model.joints.size(), 0.0);
  }
  std::string connect() override {
    if (model_.type == 0) return "(scene rsg/agent/nao/nao.rsg)";
    return fmt::format("(scene rsg/agent/nao/nao_hetero.rsg {})", model_.type);
  }
  std::string act(std::string_view message) override {
    const protocol::Perception& p = parser_.parse(message);
    for (const auto& j : p.joints) {
      const std::size_t k = model_.joint_by_perceptor(j.name);
      if (k != robot::RobotModel::npos) body_.joint_angles[k] = j.angle_deg / kDegPerRad;
    }
    if (p.time) {
      game_.dt = last_time_ < 0.0 ? 0.02 : *p.time - last_time_;
      game_.server_time = *p.time;
      last_time_ = *p.time;
    }
    const std::size_t n = perceptions_++;
    if (n == 0) return "(init (unum 1)(teamname motion))(syn)";
    if (n == 1) return fmt::format("(beam {} {} 0)(syn)", beam_x_, beam_y_);
    const std::vector<double> v = controller_(body_, game_);
    std::string out;
    for (std::size_t k = 0; k < v.size(); ++k)
      out += fmt::format("({} {:.6f})", model_.joints[k].effector, v[k]);
    return out + "(syn)";
  }
  bool controlling() const { return perceptions_ > 2; }

 private:
  const robot::RobotModel& model_;
  Controller controller_;
  double beam_x_, beam_y_;
  protocol::PerceptionParser parser_;
  agent::BodyState body_;
  agent::GameInfo game_;
  double last_time_ = -1.0;
  std::size_t perceptions_ = 0;
};

// A simulation with one MotionAgent, connected and beamed (after the constructor the callback runs).
class MotionScene {
 public:
  MotionScene(const robot::RobotModel& model, Controller controller, std::uint64_t seed = 1) {
    server::SimulationOptions o;
    o.seed = seed;
    sim_ = std::make_unique<server::Simulation>(o);
    auto agent = std::make_unique<MotionAgent>(model, std::move(controller), -3.0, 0.0);
    agent_ = agent.get();
    id_ = sim_->connect_inprocess(std::move(agent), "motion");
    for (int i = 0; i < 200 && !agent_->controlling(); ++i) sim_->cycle();
    robot_ = *sim_->agent(id_)->robot;
  }
  server::Simulation& sim() { return *sim_; }
  sim::World& world() { return sim_->world(); }
  sim::RobotId robot() const { return robot_; }
  void cycle() { sim_->cycle(); }

 private:
  std::unique_ptr<server::Simulation> sim_;
  MotionAgent* agent_ = nullptr;
  server::AgentId id_ = 0;
  sim::RobotId robot_ = 0;
};

// Angle between the torso's z axis and the world's up, rad.
inline double torso_tilt(const Eigen::Isometry3d& torso) {
  return std::acos(std::clamp(torso.linear().col(2).z(), -1.0, 1.0));
}

}  // namespace kicklab::motion_test
