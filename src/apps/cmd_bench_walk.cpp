// `kicklab bench walk`: the walk's figures (issue 6, "Speed" and "Reported figures"). For each robot type
// and parameter set, on the embedded simulator with vision noise: forward speed over 10 s from standstill,
// the best 10 s forward speed of a 20 s walk, backward, sideways (left) and turn (counter-clockwise) rates
// over 10 s, and how many of those runs and of a 20 s course of random commands fell. Ground truth from
// the simulator; the agent only walks.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "agent/motion/walk/walk_sets.hpp"
#include "apps/commands.hpp"
#include "tasks/walk_trials.hpp"

namespace kicklab::apps {

namespace {

// Seeded start variations (tasks::WalkRunConfig), as the walk tests use: seeds then differ in physics.
void vary_start(tasks::WalkRunConfig& c) {
  c.start_spread = 0.5;
  c.heading_spread_deg = 30.0;
  c.settle_spread = 0.3;
}

struct BenchWalkArgs {
  bool json = false;
  bool quick = false;
  std::vector<int> types{0, 1, 2, 3, 4};
  std::vector<std::string> sets;  // empty: every set in data/params/walk
  std::uint64_t seed = 1;
  std::vector<std::filesystem::path> walk_files;
};

struct WalkFigures {
  double forward_10s = 0.0, best_forward = 0.0, backward = 0.0, side = 0.0, turn_dps = 0.0;
  int runs = 0, falls = 0;
  int self_collisions = 0;                 // self-collision fouls over every run (each freezes joints 1 s)
  std::set<std::string> collision_pairs;   // the body pairs that collided in them
};

WalkFigures measure(const BenchWalkArgs& a, int type, const std::string& set) {
  const double window = a.quick ? 2.0 : 10.0;
  WalkFigures f;
  // One run of `segments` (counted, with its fall); `run` holds one command for `seconds`.
  const auto run_segments = [&](std::vector<tasks::WalkSegment> segments, double seconds) {
    tasks::WalkRunConfig c;
    c.robot_type = type;
    c.seed = a.seed;
    c.duration = seconds;
    c.walk_files = a.walk_files;
    vary_start(c);
    c.task = [segments] { return std::make_unique<tasks::ScriptedWalk>(segments); };
    tasks::WalkRunResult r = tasks::run_walk(c);
    ++f.runs;
    if (r.fell) ++f.falls;
    f.self_collisions += r.self_collisions;
    f.collision_pairs.insert(r.self_collision_pairs.begin(), r.self_collision_pairs.end());
    return r;
  };
  const auto run = [&](agent::WalkCommand command, double seconds) {
    command.set = set;
    return run_segments({{seconds, command}}, seconds);
  };
  const tasks::WalkRunResult fwd = run({1.0, 0.0, 0.0}, 2.0 * window);
  f.forward_10s = tasks::forward_distance(fwd, 0.0, window) / window;
  const double step = a.quick ? 0.5 : 1.0;
  for (double t = 0.0; t <= window + 1e-9; t += step) {
    f.best_forward = std::max(f.best_forward, tasks::forward_distance(fwd, t, t + window) / window);
  }
  f.backward = -tasks::forward_distance(run({-1.0, 0.0, 0.0}, window), 0.0, window) / window;
  f.side = tasks::side_distance(run({0.0, 1.0, 0.0}, window), 0.0, window) / window;
  f.turn_dps = tasks::turned(run({0.0, 0.0, 1.0}, window), 0.0, window) / window * 180.0 / std::numbers::pi;
  // A course of seeded random commands (each held 1-2 s, stops included): only its falls count.
  run_segments(tasks::random_walk_segments(a.seed, 2.0 * window, set), 2.0 * window);
  return f;
}

int run_bench_walk(const BenchWalkArgs& a) {
  auto log = spdlog::stderr_color_mt("bench");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);
  const bool progress = isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json results = nlohmann::json::array();
  for (const int type : a.types) {
    std::vector<std::string> sets = a.sets;
    if (sets.empty()) {
      for (const auto& [name, params] : agent::walk::load_walk_sets(type, {}, a.walk_files)) sets.push_back(name);
    }
    for (const std::string& set : sets) {
      if (progress) std::fprintf(stderr, "walk: type %d, set %s ...\n", type, set.c_str());
      const WalkFigures f = measure(a, type, set);
      results.push_back({{"type", type},
                         {"set", set},
                         {"forward_10s_mps", f.forward_10s},
                         {"best_forward_mps", f.best_forward},
                         {"backward_mps", f.backward},
                         {"side_mps", f.side},
                         {"turn_dps", f.turn_dps},
                         {"runs", f.runs},
                         {"falls", f.falls},
                         {"self_collisions", f.self_collisions},
                         {"self_collision_pairs", f.collision_pairs}});
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.json) {
    nlohmann::json j;
    j["results"] = results;
    j["seed"] = a.seed;
    j["quick"] = a.quick;
    j["wall_s"] = wall;
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("walk benchmark, seed {}{} (target for 'initial': forward >= 0.4 m/s, no fall)\n", a.seed,
               a.quick ? " (quick: 2 s windows)" : "");
    fmt::print("  {:>4} {:<12} {:>9} {:>9} {:>9} {:>7} {:>8} {:>6} {:>8}\n", "type", "set", "fwd10 m/s", "best m/s",
               "back m/s", "side", "turn d/s", "falls", "selfcoll");
    for (const auto& r : results) {
      fmt::print("  {:>4} {:<12} {:>9.3f} {:>9.3f} {:>9.3f} {:>7.3f} {:>8.1f} {:>3}/{} {:>8}\n", r["type"].get<int>(),
                 r["set"].get<std::string>(), r["forward_10s_mps"].get<double>(),
                 r["best_forward_mps"].get<double>(), r["backward_mps"].get<double>(),
                 r["side_mps"].get<double>(), r["turn_dps"].get<double>(), r["falls"].get<int>(),
                 r["runs"].get<int>(), r["self_collisions"].get<int>());
      for (const auto& pair : r["self_collision_pairs"]) fmt::print("         self-collision: {}\n", pair.get<std::string>());
    }
    fmt::print("  {:.1f} s wall\n", wall);
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

void register_bench_walk_command(CLI::App& bench) {
  auto a = std::make_shared<BenchWalkArgs>();
  CLI::App* walk = bench.add_subcommand(
      "walk", "the walk's figures per robot type and parameter set: forward, backward, side, turn, falls");
  walk->add_flag("--json", a->json,
                 "print {\"results\": [{type, set, forward_10s_mps, best_forward_mps, side_mps, turn_dps, falls, self_collisions, "
                 "...}]}");
  walk->add_flag("--quick", a->quick, "2 s windows instead of 10 s: checks that it runs");
  walk->add_option("--type", a->types, "robot types (repeatable)")->check(CLI::Range(0, 4));
  walk->add_option("--set", a->sets, "parameter sets (repeatable; default: every set)");
  walk->add_option("--seed", a->seed, "seed of the simulations and the agent")->capture_default_str();
  walk->add_option("--walk-params", a->walk_files, "extra walk parameter layer for every set (repeatable)")
      ->check(CLI::ExistingFile);
  walk->callback([a] {
    try {
      finish(run_bench_walk(*a));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab bench walk: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
