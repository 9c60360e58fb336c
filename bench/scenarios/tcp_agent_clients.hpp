#pragma once
// Scripted agents over real TCP sockets, all served by one client thread, as rcssserver3d's speed was
// measured with one process driving all its agents (rcssserver3d.md 8.3). Each socket sends its scene on
// connecting and answers every perception at once with what a ScriptedAgent would send (init, beam, then
// every hinge and (syn)), in rcssserver3d's 4-byte big-endian framing. The thread only moves bytes: it does
// not parse the perceptions, so what is timed is the server.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "server/scripted_agent.hpp"

namespace kicklab::bench {

class TcpAgentClients {
 public:
  // Connects one blocking socket per config to 127.0.0.1:port and sends its scene. The server's acceptor
  // must be listening (the kernel completes the connection before the server accepts it). Throws
  // std::runtime_error when a socket cannot connect.
  TcpAgentClients(std::uint16_t port, std::vector<server::ScriptedAgentConfig> configs);
  ~TcpAgentClients();  // stop()
  TcpAgentClients(const TcpAgentClients&) = delete;
  TcpAgentClients& operator=(const TcpAgentClients&) = delete;

  // Starts the client thread.
  void start();
  // Shuts the sockets down, joins the thread; then throws std::runtime_error if the thread had failed.
  void stop();

  std::uint64_t perceptions_received() const { return perceptions_.load(std::memory_order_relaxed); }

 private:
  void serve();

  std::vector<server::ScriptedAgentConfig> configs_;
  std::vector<int> fds_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> perceptions_{0};
  std::string error_;  // written by the thread before it ends, read after join
};

}  // namespace kicklab::bench
