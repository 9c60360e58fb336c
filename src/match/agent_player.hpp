#pragma once
// kicklab's agent (agent/agent.hpp) as an InProcessAgent: the server hands it the same perception strings a
// TCP connection would carry and applies its replies the same way, so in-process and TCP play alike.
#include <string>
#include <string_view>
#include <utility>

#include "agent/agent.hpp"
#include "server/inprocess_agent.hpp"

namespace kicklab::match {

class AgentPlayer : public server::InProcessAgent {
 public:
  explicit AgentPlayer(agent::AgentConfig config) : agent_(std::move(config)) {}
  std::string connect() override { return agent_.connect(); }
  std::string act(std::string_view perception) override { return agent_.act(perception); }
  agent::Agent& agent() { return agent_; }
  const agent::Agent& agent() const { return agent_; }

 private:
  agent::Agent agent_;
};

}  // namespace kicklab::match
