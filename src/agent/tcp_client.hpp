#pragma once
// Runs an Agent over TCP (rcssserver3d.md 2.1: 4-byte big-endian length framing) until the server closes
// the connection or `stop` is set. Real-time mode: when perceptions queue up (the agent was slow), every
// queued message is read, the older ones are dropped (counted as skipped) and the agent acts on the newest,
// so it never falls behind the server; dt between perceptions tells the agent how many cycles were lost.
#include <atomic>
#include <cstdint>
#include <string>

#include "agent/agent.hpp"

namespace kicklab::agent {

struct ClientReport {
  std::uint64_t perceptions = 0;  // acted on
  std::uint64_t skipped = 0;      // dropped because a newer one was queued
  std::string end;                // why it ended: "server closed the connection", "stopped", an error
};

// Throws std::runtime_error naming host:port when the connection cannot be made.
ClientReport run_tcp_agent(Agent& agent, const std::string& host, std::uint16_t port,
                           const std::atomic<bool>* stop = nullptr);

}  // namespace kicklab::agent
