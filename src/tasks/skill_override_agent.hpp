#pragma once
// The agent under test with one intervention, for trials that make the robot do something its behaviour
// would not (fall on purpose, swing a leg at a ball): while an override skill is set, the agent's joint
// commands are replaced by that skill's, played with the agent's own skill player and joint controller, so
// the robot moves by its own joints. The agent still acts every cycle, so its world model (and behaviour)
// run as in a game and it finds itself wherever the skill left it.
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
#include "robot/model.hpp"
#include "server/inprocess_agent.hpp"

namespace kicklab::tasks {

class SkillOverrideAgent : public server::InProcessAgent {
 public:
  // `model` must outlive the agent.
  SkillOverrideAgent(agent::AgentConfig config, const robot::RobotModel& model,
                     const agent::Parameters& params);

  std::string connect() override;
  std::string act(std::string_view perception) override;

  // Plays `skill` (which must outlive the override) from the next cycle on, from the measured angles.
  void play(const agent::Skill& skill);
  // Back to the agent's own commands.
  void release() { skill_ = nullptr; }
  // The override skill has played to its end.
  bool done() const { return started_ && player_.is_ready(); }

 private:
  agent::Agent agent_;
  const robot::RobotModel& model_;
  agent::JointController controller_;
  agent::SkillPlayer player_;
  agent::JointRequest request_;
  std::vector<double> angles_;  // rad, model order
  protocol::PerceptionParser parser_;
  const agent::Skill* skill_ = nullptr;
  bool started_ = false;
};

}  // namespace kicklab::tasks
