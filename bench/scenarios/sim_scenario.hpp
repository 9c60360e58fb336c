#pragma once
// One timed simulator run: N scripted standing Naos (every hinge effector sent every cycle, as the "every
// joint" load of rcssserver3d.md 8.3), hosted in-process or driven over TCP in sync mode, with exact or fast
// physics. The handshake (scene, init, beam) and the landing after the beam are run first and not timed.
#include <cstdint>
#include <optional>
#include <string>

#include "sim/spec.hpp"

namespace kicklab::bench {

enum class Transport { InProcess, Tcp };

struct ScenarioConfig {
  int robots = 1;
  Transport transport = Transport::InProcess;
  sim::PhysicsMode physics = sim::PhysicsMode::Exact;
  std::uint64_t warmup_cycles = 50;  // handshake (about 3 cycles), beam, landing (about 25)
  std::uint64_t timed_cycles = 1000;
  std::optional<double> timed_seconds;  // instead of timed_cycles: as many cycles as fit in this wall time
  std::uint64_t seed = 1;
};

struct ScenarioResult {
  std::uint64_t cycles = 0;    // timed cycles only
  double wall_seconds = 0.0;   // of the timed cycles
  double ode_seconds = 0.0;    // inside ODE's step during the timed cycles
  double cpu_seconds = 0.0;    // process CPU time during the timed cycles (server and TCP client thread)
  int robots = 0;              // robots in the world at the end
  int robots_standing = 0;     // of those, torso above 0.3 m and tilted less than 30 degrees
  double cycle_seconds = 0.0;  // simulated time per cycle (the spec's 20 ms): real time is 1/cycle_seconds
  double cycles_per_second() const {
    return wall_seconds > 0.0 ? static_cast<double>(cycles) / wall_seconds : 0.0;
  }
  // On a shared machine the CPU rate is steadier than the wall rate (TCP: server and client thread together).
  double cycles_per_cpu_second() const {
    return cpu_seconds > 0.0 ? static_cast<double>(cycles) / cpu_seconds : 0.0;
  }
  double real_time_factor() const { return cycles_per_second() * cycle_seconds; }
  double ode_share() const { return wall_seconds > 0.0 ? ode_seconds / wall_seconds : 0.0; }
};

// Runs the scenario in this thread (plus one client thread for Tcp). Throws std::runtime_error when the
// robots do not all appear within the warm-up or a TCP client fails.
ScenarioResult run_scenario(const ScenarioConfig& config);

std::string transport_name(Transport t);
std::string physics_name(sim::PhysicsMode m);

}  // namespace kicklab::bench
