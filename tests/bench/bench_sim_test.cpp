// Smoke tests of `kicklab bench sim`: it runs every scenario and reports every figure with a sane value.
// No speed is asserted (the machine is shared and noisy); what is asserted could still fail: a missing key,
// a zero or negative rate, an ODE share outside (0, 1], cycles not counted as asked, robots that fell.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/scenarios/sim_scenario.hpp"
#include "run_command.hpp"
#include "shared_dir.hpp"

namespace kicklab::bench {
namespace {

using kicklab::testing::run_command;

std::string kicklab_binary() { return (kicklab::testing::binary_dir() / "kicklab").string(); }

TEST(BenchSimJson, QuickRunPrintsOneObjectWithEveryFigure) {
  const auto r = run_command(kicklab_binary() + " bench sim --json --quick");
  ASSERT_EQ(r.status, 0) << r.out;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << "stdout is not exactly one JSON object:\n" << r.out;
  ASSERT_TRUE(j.is_object());

  for (const char* key : {"one_nao_inprocess_cps", "one_nao_tcp_cps", "nao22_inprocess_cps", "nao22_tcp_cps",
                          "fast_one_nao_inprocess_cps", "fast_nao22_inprocess_cps", "ode_share"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    ASSERT_TRUE(j[key].is_number()) << key;
    EXPECT_GT(j[key].get<double>(), 0.0) << key;
  }
  EXPECT_LE(j["ode_share"].get<double>(), 1.0);

  // Each scenario ran the quick run's cycles, with every robot in the world and still standing.
  ASSERT_TRUE(j["scenarios"].is_object());
  EXPECT_EQ(j["scenarios"].size(), 6u);
  for (const auto& [name, s] : j["scenarios"].items()) {
    const int robots = s["robots"].get<int>();
    EXPECT_TRUE(robots == 1 || robots == 22) << name;
    EXPECT_EQ(s["cycles"].get<int>(), robots == 1 ? 100 : 10) << name;
    EXPECT_EQ(s["robots_standing"].get<int>(), robots) << name;
    EXPECT_GT(s["wall_seconds"].get<double>(), 0.0) << name;
    EXPECT_GT(s["ode_seconds"].get<double>(), 0.0) << name;
    EXPECT_LT(s["ode_seconds"].get<double>(), s["wall_seconds"].get<double>()) << name;
    // The derived ratios agree with the rate they are derived from.
    const double cps = j[name + "_cps"].get<double>();
    EXPECT_NEAR(j["real_time_factor"][name].get<double>(), cps / 50.0, 1e-9 * cps) << name;
    EXPECT_NEAR(j["vs_rcssserver3d"][name].get<double>(), cps / (robots == 1 ? 1990.0 : 65.0), 1e-9 * cps)
        << name;
  }

  // The five targets of issue 2, each with its value and a pass flag that matches it.
  ASSERT_TRUE(j["targets"].is_object());
  EXPECT_EQ(j["targets"].size(), 5u);
  bool all = true;
  for (const auto& [name, t] : j["targets"].items()) {
    ASSERT_TRUE(j.contains(name)) << name;
    EXPECT_DOUBLE_EQ(t["value"].get<double>(), j[name].get<double>()) << name;
    EXPECT_EQ(t["pass"].get<bool>(), t["value"].get<double>() >= t["minimum"].get<double>()) << name;
    all = all && t["pass"].get<bool>();
    if (name != "ode_share") {  // rates also against CPU time, which a shared machine does not dilute
      ASSERT_TRUE(t.contains("per_cpu_second")) << name;
      EXPECT_GT(t["per_cpu_second"].get<double>(), 0.0) << name;
      EXPECT_EQ(t["pass_per_cpu_second"].get<bool>(),
                t["per_cpu_second"].get<double>() >= t["minimum"].get<double>())
          << name;
    }
  }
  EXPECT_EQ(j["all_targets_pass"].get<bool>(), all);
  EXPECT_GE(j["machine"]["nproc"].get<int>(), 1);
  EXPECT_TRUE(j["quick"].get<bool>());
}

TEST(BenchSimTable, WithoutJsonPrintsATableOfTheScenarios) {
  const auto r = run_command(kicklab_binary() + " bench sim --quick --cycles 5");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* title :
       {"1 Nao, in-process", "1 Nao, TCP sync", "22 Naos, in-process", "22 Naos, TCP sync",
        "1 Nao, in-process, fast", "22 Naos, in-process, fast", "ode_share"}) {
    EXPECT_NE(r.out.find(title), std::string::npos) << title << " missing from:\n" << r.out;
  }
  EXPECT_EQ(r.out.find('{'), std::string::npos) << "a table, not JSON:\n" << r.out;
}

// The TCP path in this process: the client thread answers every perception, the server counts exactly the
// timed cycles, and ODE's share is a part of the wall time.
TEST(SimScenario, TcpRunTimesExactlyTheAskedCyclesWithTheRobotStanding) {
  ScenarioConfig c;
  c.robots = 1;
  c.transport = Transport::Tcp;
  c.warmup_cycles = 30;
  c.timed_cycles = 40;
  const auto r = run_scenario(c);
  EXPECT_EQ(r.cycles, 40u);
  EXPECT_EQ(r.robots, 1);
  EXPECT_EQ(r.robots_standing, 1);
  EXPECT_GT(r.ode_seconds, 0.0);
  EXPECT_LT(r.ode_seconds, r.wall_seconds);
  EXPECT_DOUBLE_EQ(r.cycle_seconds, 0.02);
  EXPECT_GT(r.cpu_seconds, 0.0);
}

TEST(SimScenario, RejectsMoreRobotsThanAGameHas) {
  ScenarioConfig c;
  c.robots = 23;
  EXPECT_THROW(run_scenario(c), std::invalid_argument);
}

}  // namespace
}  // namespace kicklab::bench
