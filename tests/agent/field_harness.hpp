#pragma once
// One kicklab agent (agent/agent.hpp, hosted by match::AgentPlayer) on the embedded simulator, driven cycle
// by cycle, with the simulator's ground truth at hand: where the robot's torso is and whether it is upright.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "agent/agent.hpp"
#include "match/agent_player.hpp"
#include "server/simulation.hpp"

namespace kicklab::agent_test {

inline constexpr double kCycle = 0.02;

// Records every perception and reply of the agent it wraps.
class RecordingPlayer : public server::InProcessAgent {
 public:
  explicit RecordingPlayer(agent::AgentConfig config) : player_(std::move(config)) {}
  std::string connect() override { return player_.connect(); }
  std::string act(std::string_view perception) override {
    perceptions.emplace_back(perception);
    replies.push_back(player_.act(perception));
    return replies.back();
  }
  agent::Agent& agent() { return player_.agent(); }
  std::vector<std::string> perceptions, replies;

 private:
  match::AgentPlayer player_;
};

inline server::SimulationOptions field_options(std::uint64_t seed, bool noise = true) {
  server::SimulationOptions o;
  o.seed = seed;
  o.noise = noise;
  return o;
}

class AgentOnField {
 public:
  AgentOnField(agent::AgentConfig config, std::uint64_t sim_seed, bool noise = true)
      : sim_(field_options(sim_seed, noise)) {
    auto p = std::make_unique<RecordingPlayer>(std::move(config));
    player_ = p.get();
    id_ = sim_.connect_inprocess(std::move(p), "kicklab-agent");
  }
  server::Simulation& sim() { return sim_; }
  RecordingPlayer& player() { return *player_; }
  agent::Agent& agent() { return player_->agent(); }
  server::AgentId id() const { return id_; }
  bool has_robot() const { return sim_.agent(id_) && sim_.agent(id_)->robot.has_value(); }
  Eigen::Isometry3d torso() const { return sim_.world().torso_pose(*sim_.agent(id_)->robot); }
  // Cosine of the angle between the torso's up axis and the vertical.
  double uprightness() const { return torso().linear().col(2).z(); }
  void run(double seconds) {
    for (long i = 0, n = std::lround(seconds / kCycle); i < n; ++i) sim_.cycle();
  }

 private:
  server::Simulation sim_;
  RecordingPlayer* player_ = nullptr;
  server::AgentId id_ = 0;
};

}  // namespace kicklab::agent_test
