// `kicklab bench sim`: the simulator's speed (issue 2, "Speed"): cycles per second for 1 and 22 standing
// Naos, in-process and over TCP in sync mode, exact and fast physics, the share of time inside ODE, against
// real time, rcssserver3d's measured speed and the targets. `make bench` runs it with --json.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>

#include "apps/commands.hpp"
#include "bench/scenarios/sim_bench.hpp"

namespace kicklab::apps {

namespace {

struct BenchSimArgs {
  bool json = false;
  bool quick = false;
  std::uint64_t cycles = 0;  // 0: run each scenario for `seconds`
  double seconds = 2.0;
  std::uint64_t seed = 1;
};

int run_bench_sim(const BenchSimArgs& a) {
  // stdout carries only the result (one JSON object with --json): the server's log lines go to stderr, and
  // only warnings (a fault during a benchmark is worth seeing; connects and disconnects are not).
  auto log = spdlog::stderr_color_mt("bench");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);

  bench::SimBenchOptions o;
  o.quick = a.quick;
  if (a.cycles > 0) o.cycles = a.cycles;
  o.seconds = a.seconds;
  o.seed = a.seed;
  if (isatty(STDERR_FILENO)) {
    o.progress = [](std::string_view line) {
      std::fprintf(stderr, "%.*s\n", static_cast<int>(line.size()), line.data());
      std::fflush(stderr);
    };
  }
  const auto report = bench::run_sim_bench(o);
  if (a.json) {
    fmt::print("{}\n", bench::to_json(report).dump(2));
  } else {
    fmt::print("{}", bench::to_table(report));
  }
  std::fflush(stdout);
  return 0;  // a benchmark reports; missing a target is not a failure of the command
}

}  // namespace

void register_bench_command(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks printing ratios (not tests: machines are noisy)");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchSimArgs>();
  CLI::App* sim = bench->add_subcommand(
      "sim", "simulator speed: 1 and 22 standing Naos, in-process and TCP sync, exact and fast physics");
  sim->add_flag("--json", args->json, "print one JSON object (the figures of issue 2) instead of a table");
  sim->add_flag("--quick", args->quick, "a few cycles per scenario: checks that it runs, measures nothing");
  sim->add_option("--cycles", args->cycles, "timed cycles of every scenario (instead of --seconds of each)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000000000}).description("1 or more"));
  sim->add_option("--seconds", args->seconds, "wall time of each scenario's timed part, after its warm-up")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1e6));
  sim->add_option("--seed", args->seed, "seed of the simulations (beam and vision noise)")
      ->capture_default_str();
  sim->callback([args] {
    try {
      finish(run_bench_sim(*args));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab bench sim: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
