#pragma once
// `kicklab bench sim`: the six timed scenarios of issue 2 ("Speed", "Reported figures") in one run, their
// ratios to real time and to rcssserver3d 0.7.3's measured speed (rcssserver3d.md 8.3), the targets
// with a pass flag each, and what machine it ran on. Machines are noisy: compare ratios from one run.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bench/scenarios/sim_scenario.hpp"

namespace kicklab::bench {

struct SimBenchOptions {
  bool quick = false;                   // a few cycles per scenario: a smoke test, not a measurement
  std::optional<std::uint64_t> cycles;  // timed cycles of every scenario, instead of `seconds` of each
  double seconds = 2.0;                 // wall time of each scenario's timed part (unless cycles or quick)
  std::uint64_t seed = 1;
  std::function<void(std::string_view)> progress;  // one line per scenario started; may be empty
};

struct SimBenchEntry {
  std::string key;    // one_nao_inprocess, nao22_tcp, fast_nao22_inprocess, ...
  std::string title;  // "1 Nao, in-process, exact"
  ScenarioConfig config;
  ScenarioResult result;
  double rcssserver3d_cps = 0.0;  // rcssserver3d 0.7.3 with the same number of agents moving all joints
};

struct SimBenchTarget {
  std::string key;  // a reported figure: one_nao_inprocess_cps, ode_share, ...
  double minimum = 0.0;
  double value = 0.0;
  // For rates: cycles per CPU second of the same run. On a machine shared with other work the wall rate
  // drops while this one holds; with the machine to itself the two agree (a single-threaded server).
  std::optional<double> cpu_value;
  bool pass() const { return value >= minimum; }
  bool cpu_pass() const { return cpu_value.value_or(value) >= minimum; }
};

struct MachineInfo {
  unsigned nproc = 0;
  std::string cpu;  // "model name" of /proc/cpuinfo, when readable
  std::string compiler;
  std::string build_type;
};

struct SimBenchReport {
  std::vector<SimBenchEntry> entries;
  std::vector<SimBenchTarget> targets;
  MachineInfo machine;
  bool quick = false;
  double ode_share = 0.0;                                  // of nao22_inprocess (exact physics)
  const SimBenchEntry& entry(std::string_view key) const;  // throws std::out_of_range
  bool all_targets_pass() const;
};

SimBenchReport run_sim_bench(const SimBenchOptions& options);
MachineInfo machine_info();

// One JSON object: the reported figures as top-level numbers (<key>_cps and ode_share), then ratios,
// targets, per-scenario details and the machine.
nlohmann::ordered_json to_json(const SimBenchReport& report);
// The same as a readable table.
std::string to_table(const SimBenchReport& report);

}  // namespace kicklab::bench
