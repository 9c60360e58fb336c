// Prints the simulator's speed in both physics modes, in one run so that they share the machine's load (no
// timed assertion: the machine is shared). Targets of issue 2 on one core: Exact 1 Nao >= 3000 cycles/s,
// 22 Naos >= 150 with >= 85% of wall time inside the ODE step; Fast 1 Nao >= 10000, 22 Naos >= 500.
// The runs still check that every robot keeps standing, so a fast but broken step fails.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <vector>

#include "robot/model.hpp"
#include "sim/world.hpp"

namespace kicklab::sim {
namespace {

struct Speed {
  double cpu_cps = 0;
  double ode_share = 0;
};

Speed report(PhysicsMode mode, int robots, int cycles) {
  SimSpec spec = default_sim_spec();
  spec.physics.mode = mode;
  World world(spec, 1);
  const robot::RobotModel model = robot::load_nao(0);
  std::vector<RobotId> ids;
  for (int i = 0; i < robots; ++i)  // spread over the field, 2.5 m apart
    ids.push_back(
        world.add_robot(model, {-12.5 + 2.5 * (i % 11), i < 11 ? -4.0 : 4.0, 0.4}, -std::numbers::pi / 2));
  auto cycle = [&] {
    for (RobotId id : ids)
      for (std::size_t j = 0; j < model.joints.size(); ++j) world.set_joint_velocity(id, j, 0.0);
    world.step();
  };
  for (int k = 0; k < 50; ++k) cycle();  // land first
  const double ode0 = world.ode_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (int k = 0; k < cycles; ++k) cycle();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  Speed s{cycles / cpu, (world.ode_seconds() - ode0) / wall};
  std::printf(
      "%s %2d Nao(s): %7.0f cycles/s wall, %7.0f cycles per CPU second, %.1f %% of wall in the step\n",
      mode == PhysicsMode::Exact ? "exact" : "fast ", robots, cycles / wall, s.cpu_cps, 100.0 * s.ode_share);
  for (RobotId id : ids) EXPECT_NEAR(world.torso_pose(id).translation().z(), 0.3839, 0.002);
  return s;
}

void compare(int robots, int cycles) {
  const Speed exact = report(PhysicsMode::Exact, robots, cycles);
  const Speed fast = report(PhysicsMode::Fast, robots, cycles);
  std::printf("fast / exact: %.2fx\n", fast.cpu_cps / exact.cpu_cps);
}

TEST(SpeedReport, OneNao) { compare(1, 1000); }
TEST(SpeedReport, TwentyTwoNaos) { compare(22, 200); }

}  // namespace
}  // namespace kicklab::sim
