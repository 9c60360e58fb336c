#pragma once
// Minimal scripted agents for `kicklab server --inprocess`, tests and benchmarks. They speak only the
// protocol: scene, then init on the first perception, beam on the second, then one message per perception
// with hinge velocities and (syn).
//   stand:  every joint at 0 rad/s (the robot stands where it was beamed);
//   wiggle: every joint driven with a sine velocity (the "moves all joints" load of rcssserver3d.md 8.3).
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "server/inprocess_agent.hpp"

namespace kicklab::server {

struct ScriptedAgentConfig {
  enum class Behaviour { Stand, Wiggle } behaviour = Behaviour::Stand;
  int robot_type = 0;
  std::string team = "kicklab";
  int unum = 0;  // 0 = the server picks
  double beam_x = -3.0;
  double beam_y = 0.0;
  double beam_rot_deg = 0.0;
  std::vector<std::string> effectors;  // hinge effector names to drive; empty = the Nao's of robot_type
};

class ScriptedAgent : public InProcessAgent {
 public:
  explicit ScriptedAgent(ScriptedAgentConfig config);
  std::string connect() override;
  std::string act(std::string_view perception) override;
  std::size_t perceptions() const { return perceptions_; }

 private:
  ScriptedAgentConfig config_;
  std::size_t perceptions_ = 0;
};

// The config with `effectors` filled in from the robot model when empty.
ScriptedAgentConfig with_effectors(ScriptedAgentConfig c);

// The messages a scripted agent sends, for clients that are not ScriptedAgent (TCP test clients).
std::string scripted_scene(const ScriptedAgentConfig& c);
std::string scripted_reply(const ScriptedAgentConfig& c, std::size_t perception_index);

// Robot types by place in a team (unum - 1) that keep rcssserver3d's limits (at most 7 of one type, at least
// 3 types, any two types together at most 9; rcssserver3d.md 3.4) whatever the team's size. No type 4: its
// toes double the foot contacts and a standing type-4 Nao costs about twice the physics of the others
// (22 robots with four of type 4: 129 cycles/s exact instead of 159).
inline constexpr int kLegalTeamTypes[11] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2};

// Parses an --inprocess list: comma-separated "<behaviour>[:<count>]" items, e.g. "stand", "stand:22",
// "wiggle:2,stand:3". Agents alternate between two teams only once the first 11 are placed: the first 11
// join team "kicklab" (left), the next 11 "kicklab2" (right); each gets a distinct beam spot and the robot
// type kLegalTeamTypes gives its place in the team.
// Throws std::invalid_argument naming the bad item.
std::vector<ScriptedAgentConfig> parse_inprocess_list(std::string_view list);

}  // namespace kicklab::server
