// The simulator's hot paths: World::step (the ODE step and what surrounds it: drag, collision, sensors) for
// 1 and 22 standing Naos in exact and fast physics, and a whole Simulation::cycle with in-process agents
// (step plus perceptions, vision, actions), whose difference to World::step is kicklab's per-cycle overhead.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <numbers>
#include <vector>

#include "robot/model.hpp"
#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"
#include "sim/world.hpp"

namespace kicklab::bench {
namespace {

sim::PhysicsMode mode_of(std::int64_t arg) {
  return arg == 0 ? sim::PhysicsMode::Exact : sim::PhysicsMode::Fast;
}

// Args: robots, physics (0 exact, 1 fast).
void BM_WorldStep(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  sim::SimSpec spec = sim::default_sim_spec();
  spec.physics.mode = mode_of(state.range(1));
  sim::World world(spec, 1);
  const robot::RobotModel model = robot::load_nao(0);
  std::vector<sim::RobotId> ids;
  for (int i = 0; i < robots; ++i)  // 2.5 m apart, as the sim speed test places them
    ids.push_back(
        world.add_robot(model, {-12.5 + 2.5 * (i % 11), i < 11 ? -4.0 : 4.0, 0.4}, -std::numbers::pi / 2));
  auto cycle = [&] {
    for (auto id :
         ids)  // every hinge commanded every cycle keeps the robots awake, as the scripted agents do
      for (std::size_t j = 0; j < model.joints.size(); ++j) world.set_joint_velocity(id, j, 0.0);
    world.step();
  };
  for (int k = 0; k < 25; ++k) cycle();  // land
  const double ode0 = world.ode_seconds();
  for (auto _ : state) cycle();
  state.counters["cycles_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["ode_s_per_cycle"] =
      (world.ode_seconds() - ode0) /
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
}
BENCHMARK(BM_WorldStep)
    ->ArgNames({"robots", "fast"})
    ->Args({1, 0})
    ->Args({22, 0})
    ->Args({1, 1})
    ->Args({22, 1})
    ->Unit(benchmark::kMicrosecond);

// Args: robots, physics (0 exact, 1 fast).
void BM_SimulationCycle(benchmark::State& state) {
  server::SimulationOptions o;
  o.seed = 1;
  o.physics = mode_of(state.range(1));
  server::Simulation sim(o);
  for (const auto& c : server::parse_inprocess_list(fmt::format("stand:{}", state.range(0))))
    sim.connect_inprocess(std::make_unique<server::ScriptedAgent>(c));
  for (int k = 0; k < 50; ++k) sim.cycle();  // handshake, beam, landing
  const double ode0 = sim.world().ode_seconds();
  for (auto _ : state) sim.cycle();
  state.counters["cycles_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["ode_s_per_cycle"] =
      (sim.world().ode_seconds() - ode0) /
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
}
BENCHMARK(BM_SimulationCycle)
    ->ArgNames({"robots", "fast"})
    ->Args({1, 0})
    ->Args({22, 0})
    ->Args({1, 1})
    ->Args({22, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kicklab::bench
