#pragma once
// A server running in a thread of the test, and scripted TCP agents in other threads.
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "server/server.hpp"
#include "test_agents.hpp"

namespace kicklab::server::test {

inline ServerOptions tcp_options(bool sync, std::uint64_t seed = 1) {
  ServerOptions o;
  o.sync = sync;
  o.agent_port = 0;
  o.monitor_port = 0;
  o.simulation.seed = seed;
  return o;
}

class RunningServer {
 public:
  RunningServer(ServerOptions options, RunLimits limits)
      : server_(std::make_unique<Server>(std::move(options))) {
    thread_ = std::thread([this, limits] { stats_ = server_->run(limits); });
  }
  ~RunningServer() {
    if (server_) server_->stop();
    join();
  }
  // Waits for run() to return; the server (and its sockets) stay until close().
  const RunStats& join() {
    if (thread_.joinable()) thread_.join();
    return stats_;
  }
  void close() {
    join();
    server_.reset();
  }
  Server& server() { return *server_; }
  std::uint16_t port() const { return server_->agent_port(); }
  std::uint16_t monitor_port() const { return server_->monitor_port(); }

 private:
  std::unique_ptr<Server> server_;
  std::thread thread_;
  RunStats stats_;
};

// A scripted agent over TCP: scene, then one reply per perception, until `max` perceptions or the server
// closes the connection (or a perception does not come within `timeout`).
struct TcpAgentResult {
  std::vector<std::string> perceptions;
  std::vector<std::chrono::steady_clock::time_point> arrivals;
  bool closed = false;
};

inline TcpAgentResult run_tcp_agent(std::uint16_t port, ScriptedAgentConfig config, std::size_t max,
                                    std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const ScriptedAgentConfig c = with_effectors(std::move(config));
  TcpAgentResult r;
  TcpClient client(port);
  client.send(scripted_scene(c));
  while (r.perceptions.size() < max) {
    auto p = client.receive(timeout);
    if (!p) break;
    r.arrivals.push_back(std::chrono::steady_clock::now());
    client.send(scripted_reply(c, r.perceptions.size()));
    r.perceptions.push_back(std::move(*p));
  }
  r.closed = client.closed();
  return r;
}

// Every perception stamped one cycle after the one before it.
inline ::testing::AssertionResult consecutive(const std::vector<std::string>& perceptions) {
  for (std::size_t i = 1; i < perceptions.size(); ++i) {
    const double dt = perception_time(perceptions[i]) - perception_time(perceptions[i - 1]);
    if (std::abs(dt - 0.02) > 1e-6) {
      return ::testing::AssertionFailure() << "perception " << i << " is " << dt << " s after the one before";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace kicklab::server::test
