// Role assignment cost (us per call): the dynamic programme for 8 and 11 players and the brute force over
// all 8! mappings (paper 001 section 6.2), on 32 seeded random instances taken in turn (one instance
// repeated would let branch prediction learn it). `kicklab bench roles` reports the same figures as JSON.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <random>
#include <vector>

#include "agent/behavior/role_assignment.hpp"

namespace kicklab::bench {
namespace {

struct Instance {
  std::vector<Eigen::Vector2d> players, roles;
};

std::vector<Instance> instances(int n) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(n));
  std::uniform_real_distribution<double> x(-15.0, 15.0), y(-10.0, 10.0);
  std::vector<Instance> all(32);
  for (Instance& s : all) {
    for (int i = 0; i < n; ++i) {
      s.players.emplace_back(x(rng), y(rng));
      s.roles.emplace_back(x(rng), y(rng));
    }
  }
  return all;
}

void BM_RoleAssignment(benchmark::State& state) {
  const std::vector<Instance> all = instances(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(agent::role_assignment(all[i].players, all[i].roles));
    i = (i + 1) % all.size();
  }
}
BENCHMARK(BM_RoleAssignment)->Arg(8)->Arg(11)->Unit(benchmark::kMicrosecond);

void BM_RoleAssignmentBruteForce(benchmark::State& state) {
  const std::vector<Instance> all = instances(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(agent::brute_force_role_assignment(all[i].players, all[i].roles));
    i = (i + 1) % all.size();
  }
}
BENCHMARK(BM_RoleAssignmentBruteForce)->Arg(8)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kicklab::bench
