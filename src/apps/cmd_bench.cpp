// `kicklab bench sim`: the simulator's speed (issue 2, "Speed"): cycles per second for 1 and 22 standing
// Naos, in-process and over TCP in sync mode, exact and fast physics, the share of time inside ODE, against
// real time, rcssserver3d's measured speed and the targets. `make bench` runs it with --json.
// `kicklab bench match`: the wall time of one full game (issue 3, "Speed"): 22 in-process robots of
// kicklab's own team, 2 x 300 s, one thread; with --jobs 2 also two such games at once (separate processes)
// to show whether a second core doubles the throughput.
// `kicklab bench agent`: the agent's figures (issue 5, "Reported figures"): the world model's localization
// and ball errors on a walk with vision noise (tasks/localization_run.hpp) and the get-up trials from the
// front and the back (tasks/getup_trials.hpp).
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "apps/commands.hpp"
#include "bench/scenarios/sim_bench.hpp"
#include "match/games.hpp"
#include "match/match.hpp"
#include "tasks/getup_trials.hpp"
#include "tasks/localization_run.hpp"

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

// The build type is a compile definition of the bench library only: kBuildKind (commands.hpp) says NDEBUG.
constexpr const char* kKicklabBuild = kBuildKind;

struct BenchMatchArgs {
  bool json = false;
  std::string physics = "exact";
  double half_time = 300.0;
  int jobs = 1;
  std::uint64_t seed = 1;
  std::string team = "stand";  // kicklab's own team (later issues add playing strategies)
};

// The targets for a full game: 240 s exact (2.5x real time), 60 s fast (10x).
double target_wall_s(const std::string& physics, double game_s) {
  return game_s / (physics == "fast" ? 10.0 : 2.5);
}

// CPU seconds of this process (the game is single-threaded) and of its waited-for children: on a machine
// shared with other work these say what the game costs when wall time says how long it took.
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  const auto sec = [](const timeval& v) {
    return static_cast<double>(v.tv_sec) + 1e-6 * static_cast<double>(v.tv_usec);
  };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

int run_bench_match(const BenchMatchArgs& a) {
  auto log = spdlog::stderr_color_mt("bench");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);
  const bool progress = isatty(STDERR_FILENO) != 0;

  match::MatchConfig c;
  c.left.strategy = a.team;
  c.right.strategy = a.team;
  c.seed = a.seed;
  c.physics = a.physics == "fast" ? sim::PhysicsMode::Fast : sim::PhysicsMode::Exact;
  c.rules.half_time = a.half_time;
  c.progress = progress;
  if (progress) std::fprintf(stderr, "one game, %s physics, 2 x %g s ...\n", a.physics.c_str(), a.half_time);
  const double cpu0 = process_cpu_s();
  const match::MatchResult r = match::play_match(c);
  const double cpu = process_cpu_s() - cpu0;
  const double ratio = r.wall_s > 0.0 ? r.game_time / r.wall_s : 0.0;

  nlohmann::json j;
  j["physics"] = a.physics;
  j["team"] = a.team;
  j["robots"] = 2 * c.left.players;
  j["half_time_s"] = a.half_time;
  j["game_time_s"] = r.game_time;
  j["cycles"] = r.cycles;
  j["completed"] = r.completed;
  j["game_wall_s"] = r.wall_s;
  j["realtime_ratio"] = ratio;
  j["cycles_per_second"] = r.wall_s > 0.0 ? static_cast<double>(r.cycles) / r.wall_s : 0.0;
  j["game_cpu_s"] = cpu;
  j["realtime_ratio_cpu"] = cpu > 0.0 ? r.game_time / cpu : 0.0;  // what an idle core would give
  j["target_wall_s"] = target_wall_s(a.physics, r.game_time);
  j["meets_target"] = r.wall_s <= target_wall_s(a.physics, r.game_time);
  j["build"] = kKicklabBuild;
  j["hardware_threads"] = std::thread::hardware_concurrency();

  if (a.jobs > 1) {
    // The same game `jobs` times at once, each a separate `kicklab match` process (as --games runs them).
    match::GamesConfig g;
    g.games = a.jobs;
    g.jobs = a.jobs;
    g.first_seed = a.seed;
    g.executable = std::filesystem::read_symlink("/proc/self/exe");
    g.match_args = {"--left",    a.team,    "--right",     a.team,
                    "--physics", a.physics, "--half-time", fmt::format("{}", a.half_time)};
    g.progress = false;
    if (progress) std::fprintf(stderr, "%d games at once ...\n", a.jobs);
    const double child_cpu0 = children_cpu_s();
    const match::GamesSummary s = match::run_games(g);
    const double child_cpu = children_cpu_s() - child_cpu0;
    j["jobs"] = a.jobs;
    j["parallel_games_failed"] = s.failed;
    j["parallel_wall_s"] = s.wall_s;
    // 1.0: the games on their own cores took no longer than one game alone; 2.0: no gain from the cores.
    j["parallel_to_single_ratio"] = r.wall_s > 0.0 ? s.wall_s / r.wall_s : 0.0;
    j["parallel_games_per_hour"] = s.wall_s > 0.0 ? 3600.0 * s.games / s.wall_s : 0.0;
    j["single_games_per_hour"] = r.wall_s > 0.0 ? 3600.0 / r.wall_s : 0.0;
    // CPU per game when games run side by side over CPU of the game alone: above 1 when they slow each
    // other down (shared caches, memory bandwidth) even on an otherwise idle machine.
    j["parallel_cpu_per_game_s"] = s.games > 0 ? child_cpu / s.games : 0.0;
    j["parallel_cpu_per_game_ratio"] = s.games > 0 && cpu > 0.0 ? child_cpu / s.games / cpu : 0.0;
  }

  if (a.json) {
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("match benchmark: {} robots ({}), {} physics, {:.0f} s of game time, {} build\n",
               j["robots"].get<int>(), a.team, a.physics, r.game_time, kKicklabBuild);
    fmt::print(
        "  one game:    {:8.1f} s wall  {:6.2f}x real time  (target <= {:.1f} s){}; {:.1f} s CPU ({:.2f}x)\n",
        r.wall_s, ratio, j["target_wall_s"].get<double>(), j["meets_target"].get<bool>() ? "" : "  MISSED",
        cpu, j["realtime_ratio_cpu"].get<double>());
    if (a.jobs > 1) {
      fmt::print("  {} at once:  {:8.1f} s wall  {:6.2f}x the single game's wall time\n", a.jobs,
                 j["parallel_wall_s"].get<double>(), j["parallel_to_single_ratio"].get<double>());
    }
  }
  std::fflush(stdout);
  return 0;
}

// ---- `kicklab bench agent` (issue 5, "Reported figures") ----

struct BenchAgentArgs {
  bool json = false;
  bool quick = false;
  int type = 0;
  std::uint64_t seed = 1;
  int trials = 20;        // get-up trials per side
  double seconds = 60.0;  // simulated seconds of the localization walk
};

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int run_bench_agent(const BenchAgentArgs& a) {
  auto log = spdlog::stderr_color_mt("bench");
  log->set_level(spdlog::level::warn);
  spdlog::set_default_logger(log);
  const bool progress = isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  const auto wall = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  tasks::LocalizationRunConfig lc;
  lc.robot_type = a.type;
  lc.seed = a.seed;
  lc.seconds = a.quick ? std::min(a.seconds, 10.0) : a.seconds;
  if (progress) std::fprintf(stderr, "localization: %.0f s walk with vision noise ...\n", lc.seconds);
  const tasks::LocalizationRunResult loc = tasks::run_localization(lc);

  const int trials = a.quick ? std::min(a.trials, 2) : a.trials;
  const auto getup = [&](tasks::FallSide side, const char* name) {
    tasks::GetupTrialsConfig gc;
    gc.robot_type = a.type;
    gc.side = side;
    gc.trials = trials;
    gc.seed = a.seed;
    if (progress) std::fprintf(stderr, "get-up from the %s: %d trials ...\n", name, trials);
    return tasks::run_getup_trials(gc);
  };
  const tasks::GetupTrialsResult front = getup(tasks::FallSide::Front, "front");
  const tasks::GetupTrialsResult back = getup(tasks::FallSide::Back, "back");
  std::vector<double> times = front.times;
  times.insert(times.end(), back.times.begin(), back.times.end());
  const auto fraction = [](const tasks::GetupTrialsResult& r) {
    return r.trials > 0 ? static_cast<double>(r.successes) / r.trials : 0.0;
  };

  nlohmann::json j;
  j["robot_type"] = a.type;
  j["seed"] = a.seed;
  j["quick"] = a.quick;
  j["localization_seconds"] = loc.seconds_simulated;
  j["localization_samples"] = loc.position_errors.size();
  j["localization_median_m"] = loc.position_median;
  j["localization_p95_m"] = loc.position_p95;
  j["heading_median_rad"] = loc.heading_median;
  j["ball_samples"] = loc.ball_errors.size();
  j["ball_median_m"] = loc.ball_median;
  j["getup_trials"] = trials;
  j["getup_front_success"] = fraction(front);
  j["getup_back_success"] = fraction(back);
  j["getup_front_median_s"] = front.median_time;
  j["getup_back_median_s"] = back.median_time;
  j["getup_front_self_collisions"] = front.self_collisions;
  j["getup_back_self_collisions"] = back.self_collisions;
  j["getup_median_s"] = median_of(times);
  // The targets: localization < 0.1 m median and < 0.3 m at the 95th percentile, ball < 0.1 m
  // median, get-up 20 of 20 from each side.
  j["meets_targets"] = loc.position_median < 0.1 && loc.position_p95 < 0.3 && loc.ball_median < 0.1 &&
                       front.successes == front.trials && back.successes == back.trials;
  j["wall_s"] = wall();
  j["build"] = kKicklabBuild;

  if (a.json) {
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("agent benchmark: Nao type {}, seed {}{}, {} build\n", a.type, a.seed, a.quick ? " (quick)" : "",
               kKicklabBuild);
    fmt::print("  localization ({:.0f} s walk, {} vision cycles): median {:.3f} m (target < 0.1), p95 {:.3f} m "
               "(< 0.3), heading median {:.1f} deg\n",
               loc.seconds_simulated, loc.position_errors.size(), loc.position_median, loc.position_p95,
               loc.heading_median * 180.0 / 3.141592653589793);
    fmt::print("  ball ({} sightings within 5 m): median {:.3f} m (target < 0.1)\n", loc.ball_errors.size(),
               loc.ball_median);
    fmt::print("  get-up: front {}/{}, back {}/{} (target 20/20 each), median {:.2f} s from lying to standing\n",
               front.successes, front.trials, back.successes, back.trials, j["getup_median_s"].get<double>());
    fmt::print("  {:.1f} s wall\n", wall());
  }
  std::fflush(stdout);
  return 0;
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

  auto m = std::make_shared<BenchMatchArgs>();
  CLI::App* match = bench->add_subcommand(
      "match",
      "wall time of a full 2 x 300 s game of 22 in-process robots, and of --jobs such games at once");
  match->add_flag("--json", m->json, "print one JSON object (game_wall_s, realtime_ratio, ...)");
  match->add_option("--physics", m->physics, "exact (as rcssserver3d) or fast")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "fast"}));
  match->add_option("--half-time", m->half_time, "length of a half in s (a short run: e.g. 30)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1e6));
  match->add_option("--jobs", m->jobs, "also play this many games at once and compare their wall time")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  match->add_option("--seed", m->seed, "seed of the game (noise)")->capture_default_str();
  match->add_option("--team", m->team, "built-in team playing both sides")->capture_default_str();
  match->callback([m] {
    try {
      finish(run_bench_match(*m));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab bench match: %s\n", e.what());
      finish(1);
    }
  });

  register_bench_walk_command(*bench);
  register_bench_opt_command(*bench);
  register_bench_kick_command(*bench);
  register_bench_roles_command(*bench);

  auto ag = std::make_shared<BenchAgentArgs>();
  CLI::App* agent = bench->add_subcommand(
      "agent", "the agent's figures: localization and ball error with vision noise, get-up success and time");
  agent->add_flag("--json", ag->json,
                  "print one JSON object (localization_median_m, localization_p95_m, ball_median_m, "
                  "getup_front_success, getup_back_success, getup_median_s, ...)");
  agent->add_flag("--quick", ag->quick, "a 10 s walk and 2 get-ups per side: checks that it runs");
  agent->add_option("--type", ag->type, "robot type")->capture_default_str()->check(CLI::Range(0, 4));
  agent->add_option("--seed", ag->seed, "seed of the simulations and the agent")->capture_default_str();
  agent->add_option("--trials", ag->trials, "get-up trials per side")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  agent->add_option("--seconds", ag->seconds, "simulated seconds of the localization walk")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e5));
  agent->callback([ag] {
    try {
      finish(run_bench_agent(*ag));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab bench agent: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
