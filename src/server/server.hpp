#pragma once
// kicklab's rcssserver3d-compatible server: the agent port (3100) and the monitor/trainer port (3200) over
// TCP, in-process agents, and the loop that runs Simulation::cycle() either in real time (one cycle every
// 20 ms of wall time; late actions apply to the next cycle) or in sync mode (a cycle as soon as every agent
// with a robot has sent (syn); as fast as possible). Single-threaded: one asio::io_context, served between
// cycles and while waiting, so a run is deterministic given the order in which agents speak.
//
// Faults never stop the server or hold up the others: a client that breaks the framing is dropped, a bad
// message gets one (rate-limited) log line and the client carries on, a connection that never sends a
// valid scene is not waited for and is dropped after silent_timeout, and in sync mode an agent that stops
// sending (syn) is skipped after sync_skip_timeout and dropped after sync_drop_timeout.
//
// For benchmarks and tests: run(RunLimits) runs K cycles (or until a condition) and returns the cycle
// count and wall time; simulation().world().ode_seconds() gives the time inside ODE.
#include <asio.hpp>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/session.hpp"
#include "server/simulation.hpp"

namespace kicklab::server {

struct ServerOptions {
  bool sync = false;
  bool listen = true;               // false: no sockets at all (in-process agents only)
  std::string bind = "127.0.0.1";   // rcssserver3d binds every address; kicklab only loopback by default
  std::uint16_t agent_port = 3100;  // 0: any free port (see agent_port())
  std::uint16_t monitor_port = 3200;
  std::size_t max_connections = 64;  // agent connections, robots are limited by SimulationOptions
  std::chrono::milliseconds sync_skip_timeout{2000};
  std::chrono::milliseconds sync_drop_timeout{10000};
  std::chrono::milliseconds handshake_timeout{250};  // sync: wait for an answer in the first 5 cycles
  std::chrono::milliseconds silent_timeout{10000};   // drop a connection with no valid scene after this
  SimulationOptions simulation;
};

struct RunLimits {
  std::optional<std::uint64_t> cycles;           // stop after this many cycles of this run
  std::optional<double> wall_seconds;            // or after this much wall time
  std::function<bool(const Simulation&)> until;  // or when this holds (checked between cycles)
};

struct RunStats {
  std::uint64_t cycles = 0;
  double wall_seconds = 0.0;
  double ode_seconds = 0.0;  // wall time inside ODE's step during this run
  bool quit = false;         // (killsim) or stop()
  double cycles_per_second() const {
    return wall_seconds > 0.0 ? static_cast<double>(cycles) / wall_seconds : 0.0;
  }
};

class Server {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // The bound ports (useful with port 0); 0 when not listening.
  std::uint16_t agent_port() const;
  std::uint16_t monitor_port() const;

  Simulation& simulation() { return sim_; }
  const Simulation& simulation() const { return sim_; }
  const ServerOptions& options() const { return options_; }
  AgentId add_inprocess_agent(std::unique_ptr<InProcessAgent> agent);

  // Runs cycles until a limit is reached, (killsim), or stop(). May be called again to continue.
  RunStats run(const RunLimits& limits = {});
  // From any thread: makes run() return soon.
  void stop();

  // Also gets every monitor frame (message, is_full_state) while set, whether or not a TCP monitor is
  // connected: the browser viewer (src/web) beside RoboViz. Null removes it. Call between runs.
  void set_monitor_observer(Simulation::MonitorSink observer);

  std::size_t agent_connections() const { return agent_sessions_.size(); }
  std::size_t monitor_connections() const { return monitors_.size(); }

 private:
  void accept_agent();
  void accept_monitor();
  void drop_agent(AgentId id, const std::string& why);
  bool wait_for_barrier(Clock::time_point give_up);
  void housekeeping(Clock::time_point now);
  void serve_until(Clock::time_point t);
  void send_to_monitors(const std::string& message, bool full_state);

  ServerOptions options_;
  Simulation sim_;
  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> work_;
  std::optional<asio::ip::tcp::acceptor> agent_acceptor_;
  std::optional<asio::ip::tcp::acceptor> monitor_acceptor_;
  std::map<AgentId, std::shared_ptr<Session>> agent_sessions_;
  std::map<std::uint64_t, std::shared_ptr<Session>> monitors_;
  std::uint64_t next_monitor_ = 1;
  Simulation::MonitorSink monitor_observer_;
  std::atomic<bool> stop_{false};
  Clock::time_point next_tick_{};
  Clock::time_point last_housekeeping_{};
};

}  // namespace kicklab::server
