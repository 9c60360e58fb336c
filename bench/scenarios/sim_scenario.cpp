#include "bench/scenarios/sim_scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <optional>
#include <stdexcept>

#include "bench/scenarios/tcp_agent_clients.hpp"
#include "server/scripted_agent.hpp"
#include "server/server.hpp"

namespace kicklab::bench {

namespace {

double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// Standing as `kicklab server --duration` judges it: torso well above the referee's 0.25 m line, nearly
// upright.
void count_standing(const server::Simulation& sim, ScenarioResult& r) {
  for (const auto& a : sim.agents()) {
    if (!a.robot) continue;
    ++r.robots;
    const auto pose = sim.world().torso_pose(*a.robot);
    const double up_z = std::clamp(pose.linear()(2, 2), -1.0, 1.0);
    const double tilt_deg = std::acos(up_z) * 180.0 / 3.14159265358979323846;
    if (pose.translation().z() > 0.3 && tilt_deg < 30.0) ++r.robots_standing;
  }
}

}  // namespace

std::string transport_name(Transport t) { return t == Transport::Tcp ? "tcp" : "in-process"; }
std::string physics_name(sim::PhysicsMode m) { return m == sim::PhysicsMode::Fast ? "fast" : "exact"; }

ScenarioResult run_scenario(const ScenarioConfig& config) {
  if (config.robots < 1 || config.robots > 22) {
    throw std::invalid_argument(fmt::format("bench: {} robots (1 to 22)", config.robots));
  }
  // Two teams with distinct beam spots, as `kicklab server --inprocess stand:N` places them.
  const auto agents = server::parse_inprocess_list(fmt::format("stand:{}", config.robots));

  server::ServerOptions o;
  o.sync = true;
  o.listen = config.transport == Transport::Tcp;
  o.agent_port = 0;  // any free port: several benchmarks (or a running server) may share the machine
  o.monitor_port = 0;
  o.simulation.seed = config.seed;
  o.simulation.physics = config.physics;
  server::Server srv(o);

  std::optional<TcpAgentClients> clients;
  if (config.transport == Transport::Tcp) {
    clients.emplace(srv.agent_port(), agents);
    clients->start();
  } else {
    for (const auto& c : agents) srv.add_inprocess_agent(std::make_unique<server::ScriptedAgent>(c));
  }

  // Not timed: connection, scene, init, beam and the landing. The limit on wall time only guards against a
  // server that never gets its agents (a broken build), so the benchmark fails instead of hanging.
  srv.run(server::RunLimits{config.warmup_cycles, 120.0, {}});
  if (srv.simulation().robot_count() != static_cast<std::size_t>(config.robots)) {
    if (clients) clients->stop();
    throw std::runtime_error(fmt::format("bench: {} of {} robots in the world after {} warm-up cycles",
                                         srv.simulation().robot_count(), config.robots,
                                         config.warmup_cycles));
  }

  const double cpu0 = cpu_now();
  const auto stats = config.timed_seconds
                         ? srv.run(server::RunLimits{std::nullopt, *config.timed_seconds, {}})
                         : srv.run(server::RunLimits{config.timed_cycles, std::nullopt, {}});
  const double cpu1 = cpu_now();
  if (clients) clients->stop();  // throws if the client thread failed

  ScenarioResult r;
  r.cycles = stats.cycles;
  r.wall_seconds = stats.wall_seconds;
  r.ode_seconds = stats.ode_seconds;
  r.cpu_seconds = cpu1 - cpu0;
  r.cycle_seconds = srv.simulation().spec().physics.cycle;
  count_standing(srv.simulation(), r);
  return r;
}

}  // namespace kicklab::bench
