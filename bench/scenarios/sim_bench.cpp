#include "bench/scenarios/sim_bench.hpp"

#include <fmt/format.h>
#include <sched.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <thread>

#ifndef KICKLAB_BUILD_TYPE
#define KICKLAB_BUILD_TYPE "unknown"
#endif

namespace kicklab::bench {

namespace {

// rcssserver3d 0.7.3 in sync mode with its real-time timer off, agents driving all 22 joints every cycle,
// measured on this kind of machine (rcssserver3d.md 8.3).
constexpr double kRcssOneAgentCps = 1990.0;
constexpr double kRcss22AgentsCps = 65.0;

struct Plan {
  const char* key;
  const char* title;
  int robots;
  Transport transport;
  sim::PhysicsMode physics;
};

// The order of the table. The 22-robot in-process exact run also gives ode_share.
constexpr Plan kPlans[] = {
    {"one_nao_inprocess", "1 Nao, in-process", 1, Transport::InProcess, sim::PhysicsMode::Exact},
    {"one_nao_tcp", "1 Nao, TCP sync", 1, Transport::Tcp, sim::PhysicsMode::Exact},
    {"nao22_inprocess", "22 Naos, in-process", 22, Transport::InProcess, sim::PhysicsMode::Exact},
    {"nao22_tcp", "22 Naos, TCP sync", 22, Transport::Tcp, sim::PhysicsMode::Exact},
    {"fast_one_nao_inprocess", "1 Nao, in-process, fast", 1, Transport::InProcess, sim::PhysicsMode::Fast},
    {"fast_nao22_inprocess", "22 Naos, in-process, fast", 22, Transport::InProcess, sim::PhysicsMode::Fast},
};

// Issue 2's targets (one core): exact 1 Nao >= 3000 cycles/s, 22 >= 150 with >= 85 % inside ODE's step;
// fast >= 10000 and >= 500.
struct TargetPlan {
  const char* key;
  double minimum;
};
constexpr TargetPlan kTargets[] = {
    {"one_nao_inprocess_cps", 3000.0},       {"nao22_inprocess_cps", 150.0},      {"ode_share", 0.85},
    {"fast_one_nao_inprocess_cps", 10000.0}, {"fast_nao22_inprocess_cps", 500.0},
};

// Quick runs: enough warm-up for every TCP agent to be accepted and beamed, a handful of timed cycles.
constexpr std::uint64_t kWarmup = 50;
constexpr std::uint64_t kQuickWarmup = 30;
constexpr std::uint64_t kQuickOneRobotCycles = 100;
constexpr std::uint64_t kQuick22RobotCycles = 10;

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) break;
    auto text = line.substr(colon + 1);
    text.erase(0, text.find_first_not_of(' '));
    return text;
  }
  return "unknown";
}

std::string compiler() {
#if defined(__clang__)
  return fmt::format("clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  return fmt::format("GCC {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#else
  return "unknown";
#endif
}

SimBenchTarget target(const SimBenchReport& r, const TargetPlan& plan) {
  SimBenchTarget t{plan.key, plan.minimum, 0.0, std::nullopt};
  if (t.key == "ode_share") {
    t.value = r.ode_share;
  } else {
    const std::string suffix = "_cps";
    const auto& result = r.entry(t.key.substr(0, t.key.size() - suffix.size())).result;
    t.value = result.cycles_per_second();
    t.cpu_value = result.cycles_per_cpu_second();
  }
  return t;
}

}  // namespace

const SimBenchEntry& SimBenchReport::entry(std::string_view key) const {
  for (const auto& e : entries)
    if (e.key == key) return e;
  throw std::out_of_range(fmt::format("bench: no scenario '{}'", key));
}

bool SimBenchReport::all_targets_pass() const {
  return std::all_of(targets.begin(), targets.end(), [](const SimBenchTarget& t) { return t.pass(); });
}

MachineInfo machine_info() {
  MachineInfo m;
  // What `nproc` prints: the CPUs this process may run on (a container or taskset may allow fewer).
  cpu_set_t set;
  CPU_ZERO(&set);
  m.nproc = sched_getaffinity(0, sizeof set, &set) == 0 ? static_cast<unsigned>(CPU_COUNT(&set))
                                                        : std::thread::hardware_concurrency();
  m.cpu = cpu_model();
  m.compiler = compiler();
  m.build_type = KICKLAB_BUILD_TYPE;
  return m;
}

SimBenchReport run_sim_bench(const SimBenchOptions& options) {
  SimBenchReport report;
  report.quick = options.quick;
  report.machine = machine_info();
  for (const Plan& p : kPlans) {
    SimBenchEntry e;
    e.key = p.key;
    e.title = p.title;
    e.rcssserver3d_cps = p.robots == 1 ? kRcssOneAgentCps : kRcss22AgentsCps;
    e.config.robots = p.robots;
    e.config.transport = p.transport;
    e.config.physics = p.physics;
    e.config.seed = options.seed;
    e.config.warmup_cycles = options.quick ? kQuickWarmup : kWarmup;
    if (options.cycles) {
      e.config.timed_cycles = *options.cycles;
    } else if (options.quick) {
      e.config.timed_cycles = p.robots == 1 ? kQuickOneRobotCycles : kQuick22RobotCycles;
    } else {
      e.config.timed_seconds = options.seconds;
    }
    if (options.progress) {
      options.progress(fmt::format("bench sim: {} ({} warm-up cycles, then {})", e.title,
                                   e.config.warmup_cycles,
                                   e.config.timed_seconds ? fmt::format("{:.1f} s", *e.config.timed_seconds)
                                                          : fmt::format("{} cycles", e.config.timed_cycles)));
    }
    e.result = run_scenario(e.config);
    report.entries.push_back(std::move(e));
  }
  report.ode_share = report.entry("nao22_inprocess").result.ode_share();
  for (const TargetPlan& t : kTargets) report.targets.push_back(target(report, t));
  return report;
}

nlohmann::ordered_json to_json(const SimBenchReport& report) {
  nlohmann::ordered_json j;
  for (const auto& e : report.entries) j[e.key + "_cps"] = e.result.cycles_per_second();
  j["ode_share"] = report.ode_share;

  auto& real_time = j["real_time_factor"];  // cycles/s over the 50 cycles/s of real time
  for (const auto& e : report.entries) real_time[e.key] = e.result.real_time_factor();
  auto& rcss = j["vs_rcssserver3d"];  // cycles/s over rcssserver3d's with as many agents moving all joints
  for (const auto& e : report.entries) rcss[e.key] = e.result.cycles_per_second() / e.rcssserver3d_cps;

  auto& targets = j["targets"];
  for (const auto& t : report.targets) {
    auto& o = targets[t.key];
    o = {{"minimum", t.minimum}, {"value", t.value}, {"pass", t.pass()}};
    if (t.cpu_value) {
      o["per_cpu_second"] = *t.cpu_value;
      o["pass_per_cpu_second"] = t.cpu_pass();
    }
  }
  j["all_targets_pass"] = report.all_targets_pass();

  auto& scenarios = j["scenarios"];
  for (const auto& e : report.entries) {
    const auto& r = e.result;
    scenarios[e.key] = {
        {"robots", e.config.robots},
        {"transport", transport_name(e.config.transport)},
        {"physics", physics_name(e.config.physics)},
        {"warmup_cycles", e.config.warmup_cycles},
        {"cycles", r.cycles},
        {"wall_seconds", r.wall_seconds},
        {"cpu_seconds", r.cpu_seconds},
        {"ode_seconds", r.ode_seconds},
        {"ode_share", r.ode_share()},
        {"cycles_per_second", r.cycles_per_second()},
        {"cycles_per_cpu_second", r.cycles_per_cpu_second()},
        {"rcssserver3d_cycles_per_second", e.rcssserver3d_cps},
        {"robots_standing", r.robots_standing},
    };
  }
  j["machine"] = {{"nproc", report.machine.nproc},
                  {"cpu", report.machine.cpu},
                  {"compiler", report.machine.compiler},
                  {"build_type", report.machine.build_type}};
  j["quick"] = report.quick;
  return j;
}

std::string to_table(const SimBenchReport& report) {
  std::string out;
  const auto& m = report.machine;
  out += fmt::format("kicklab bench sim: {} ({} cores), {}, {} build{}\n", m.cpu, m.nproc, m.compiler,
                     m.build_type, report.quick ? ", QUICK run (too short to measure)" : "");
  out += fmt::format("{:<27} {:>7} {:>7} {:>9} {:>10} {:>7} {:>7} {:>6} {:>9}\n", "scenario", "cycles",
                     "wall s", "cycles/s", "per CPU s", "x real", "x rcss", "ODE %", "standing");
  for (const auto& e : report.entries) {
    const auto& r = e.result;
    out += fmt::format("{:<27} {:>7} {:>7.3f} {:>9.0f} {:>10.0f} {:>7.1f} {:>7.2f} {:>6.1f} {:>6}/{}\n",
                       e.title, r.cycles, r.wall_seconds, r.cycles_per_second(), r.cycles_per_cpu_second(),
                       r.real_time_factor(), r.cycles_per_second() / e.rcssserver3d_cps,
                       100.0 * r.ode_share(), r.robots_standing, r.robots);
  }
  out += fmt::format(
      "x rcss: over rcssserver3d 0.7.3's {:.0f} (1 agent) and {:.0f} (22 agents) cycles/s, sync mode, "
      "all joints moving\n",
      kRcssOneAgentCps, kRcss22AgentsCps);
  out += "targets (issue 2, one core):\n";
  for (const auto& t : report.targets) {
    const bool share = t.key == "ode_share";
    out += fmt::format("  {:<28} {:>10} >= {:<8} {} {}\n", t.key,
                       share ? fmt::format("{:.3f}", t.value) : fmt::format("{:.0f}", t.value),
                       share ? fmt::format("{:.2f}", t.minimum) : fmt::format("{:.0f}", t.minimum),
                       t.pass() ? "pass" : "FAIL",
                       t.cpu_value ? fmt::format("(per CPU second: {:.0f}, {})", *t.cpu_value,
                                                 t.cpu_pass() ? "pass" : "FAIL")
                                   : std::string());
  }
  return out;
}

}  // namespace kicklab::bench
