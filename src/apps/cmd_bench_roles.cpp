// `kicklab bench roles`: the cost of the dynamic role assignment (issue 10; paper 001 section 6.2). The paper
// computes f_v for its 8 field players inside one 20 ms decision cycle by a dynamic programme evaluating
// 8 * 2^7 = 1024 mappings instead of the brute force's 8! = 40,320. This times, per call, the dynamic
// programme for 11 and 8 players and the brute force for 8, each on seeded random instances (uniform on a
// 30 x 20 m field) cycled through until a round's time has passed, the median of the rounds (the machine
// is shared: single rounds drift). Before timing, both algorithms must agree on every 8-player instance.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "agent/behavior/role_assignment.hpp"
#include "apps/commands.hpp"

namespace kicklab::apps {

namespace {

using Clock = std::chrono::steady_clock;
using Points = std::vector<Eigen::Vector2d>;
using Assign = std::vector<int> (*)(std::span<const Eigen::Vector2d>, std::span<const Eigen::Vector2d>);

constexpr const char* kBuild = kBuildKind;  // commands.hpp

struct BenchRolesArgs {
  bool json = false;
  bool quick = false;
  std::uint64_t seed = 1;
  int rounds = 5;
  double round_s = 0.3;
};

struct Instance {
  Points players, roles;
};

std::vector<Instance> random_instances(int n, int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> x(-15.0, 15.0), y(-10.0, 10.0);
  std::vector<Instance> all(count);
  for (Instance& s : all) {
    for (int i = 0; i < n; ++i) {
      s.players.emplace_back(x(rng), y(rng));
      s.roles.emplace_back(x(rng), y(rng));
    }
  }
  return all;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Microseconds per call: calls on the instances in turn until round_s has passed (at least one call), the
// median over the rounds. The results feed a volatile sum so that no call is optimised away.
double per_call_us(Assign assign, const std::vector<Instance>& instances, int rounds, double round_s) {
  volatile int sink = 0;
  std::vector<double> us;
  for (int r = 0; r < rounds; ++r) {
    long calls = 0;
    const Clock::time_point start = Clock::now();
    double elapsed = 0.0;
    do {
      const Instance& s = instances[static_cast<std::size_t>(calls) % instances.size()];
      sink = sink + assign(s.players, s.roles).front();
      ++calls;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (elapsed < round_s);
    us.push_back(1e6 * elapsed / static_cast<double>(calls));
  }
  return median(us);
}

int run_bench_roles(const BenchRolesArgs& a) {
  const Clock::time_point start = Clock::now();
  const int rounds = a.quick ? 1 : a.rounds;
  const double round_s = a.quick ? 0.01 : a.round_s;
  std::mt19937_64 rng(a.seed);
  const std::vector<Instance> eleven = random_instances(11, 32, rng);
  const std::vector<Instance> eight = random_instances(8, 32, rng);
  for (std::size_t i = 0; i < eight.size(); ++i) {
    if (agent::role_assignment(eight[i].players, eight[i].roles) !=
        agent::brute_force_role_assignment(eight[i].players, eight[i].roles)) {
      throw std::runtime_error(
          fmt::format("the dynamic programme and the brute force differ on instance {}", i));
    }
  }

  const double n11 = per_call_us(agent::role_assignment, eleven, rounds, round_s);
  const double n8 = per_call_us(agent::role_assignment, eight, rounds, round_s);
  const double n8_brute = per_call_us(agent::brute_force_role_assignment, eight, rounds, round_s);
  const double ratio = n8 > 0.0 ? n8_brute / n8 : 0.0;
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();

  if (a.json) {
    const nlohmann::json j = {{"n11_us", n11},
                              {"n8_us", n8},
                              {"n8_bruteforce_us", n8_brute},
                              {"ratio_n8", ratio},
                              {"wall_s", wall}};
    fmt::print("{}\n", j.dump(2));
  } else {
    constexpr double kCycleUs = 20000.0;  // one decision cycle of rcssserver3d
    fmt::print("role assignment (paper 001 section 6.2), seed {}, {} round(s) of {:g} s, {} build\n", a.seed,
               rounds, round_s, kBuild);
    fmt::print("                              us per call   mappings evaluated   share of a 20 ms cycle\n");
    fmt::print("  dynamic programme, n = 11  {:11.1f}   {:>18}   {:20.2f}%\n", n11, "11264 (11 x 2^10)",
               100.0 * n11 / kCycleUs);
    fmt::print("  dynamic programme, n = 8   {:11.1f}   {:>18}   {:20.2f}%\n", n8, "1024 (8 x 2^7)",
               100.0 * n8 / kCycleUs);
    fmt::print("  brute force, n = 8         {:11.1f}   {:>18}   {:20.2f}%\n", n8_brute, "40320 (8!)",
               100.0 * n8_brute / kCycleUs);
    fmt::print("  brute force / dynamic programme at n = 8: {:.0f}x\n", ratio);
    fmt::print(
        "  paper: 1024 mappings for 8 players, computed inside the 20 ms decision cycle ({:.1f} s wall)\n",
        wall);
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

void register_bench_roles_command(CLI::App& bench) {
  auto a = std::make_shared<BenchRolesArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "roles", "time per call of the dynamic role assignment (n = 11, 8) and of the brute force (n = 8)");
  cmd->add_flag("--json", a->json,
                "print {\"n11_us\", \"n8_us\", \"n8_bruteforce_us\", \"ratio_n8\", \"wall_s\"}");
  cmd->add_flag("--quick", a->quick, "one round of 10 ms each: checks that it runs");
  cmd->add_option("--rounds", a->rounds, "rounds per measurement (the median is reported)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--round-s", a->round_s, "seconds of calls per round")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 100.0));
  cmd->add_option("--seed", a->seed, "seed of the random instances")->capture_default_str();
  cmd->callback([a] {
    try {
      finish(run_bench_roles(*a));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab bench roles: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
