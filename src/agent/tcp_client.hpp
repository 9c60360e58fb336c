#pragma once
// Runs an Agent over TCP (rcssserver3d.md 2.1: 4-byte big-endian length framing) until the server closes
// the connection or `stop` is set. Real-time mode: when perceptions queue up (the agent was slow), every
// queued message is read, the older ones are dropped (counted as skipped) and the agent acts on the newest,
// so it never falls behind the server; dt between perceptions tells the agent how many cycles were lost.
// In sync mode the server waits for our (syn), so nothing ever queues and nothing is skipped.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "agent/agent.hpp"

namespace kicklab::agent {

struct ClientReport {
  std::uint64_t perceptions = 0;  // acted on
  std::uint64_t skipped = 0;      // dropped because a newer one was queued
  std::string end;                // why it ended: "server closed the connection", "stopped", an error
};

struct ClientOptions {
  // Keep retrying the connection this long (the server may still be starting); 0: one attempt.
  double connect_timeout_s = 0.0;
  // Called with each perception acted on and the reply sent (logging, tests comparing paths).
  std::function<void(std::string_view perception, std::string_view reply)> on_cycle;
};

// Throws std::runtime_error naming host:port when the connection cannot be made. `stop` is checked at
// least every 100 ms of waiting for the server.
ClientReport run_tcp_agent(Agent& agent, const std::string& host, std::uint16_t port,
                           const std::atomic<bool>* stop = nullptr);
ClientReport run_tcp_agent(Agent& agent, const std::string& host, std::uint16_t port,
                           const ClientOptions& options, const std::atomic<bool>* stop = nullptr);

}  // namespace kicklab::agent
