// `kicklab server`: the rcssserver3d-compatible simulator on ports 3100 (agents) and 3200 (monitors and
// trainers), optionally hosting scripted in-process agents (`--inprocess stand --duration 10` is `make run`).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "apps/commands.hpp"
#include "protocol/side.hpp"
#include "referee/play_mode.hpp"
#include "server/scripted_agent.hpp"
#include "server/server.hpp"
#include "web/viewer_server.hpp"

#ifndef KICKLAB_VIEWER_DIR
#define KICKLAB_VIEWER_DIR "viewer"
#endif

namespace kicklab::apps {

namespace {

// "2s", "500ms", "1.5" (seconds).
std::chrono::milliseconds parse_duration(const std::string& text, const char* flag) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw CLI::ValidationError(flag, fmt::format("'{}' is not a duration (e.g. 2s, 500ms)", text));
  }
  const std::string unit = text.substr(used);
  double ms = 0.0;
  if (unit.empty() || unit == "s") {
    ms = value * 1000.0;
  } else if (unit == "ms") {
    ms = value;
  } else {
    throw CLI::ValidationError(flag, fmt::format("'{}': unit must be s or ms", text));
  }
  if (!(ms > 0.0)) throw CLI::ValidationError(flag, fmt::format("'{}' must be positive", text));
  return std::chrono::milliseconds(static_cast<long long>(std::llround(ms)));
}

struct ServerArgs {
  bool sync = false;
  int port = 3100;
  int monitor_port = 3200;
  std::uint64_t seed = 0;
  bool no_noise = false;
  std::string bind = "127.0.0.1";
  std::string physics = "exact";
  std::string skip_timeout = "2s";
  std::string drop_timeout = "10s";
  std::string inprocess;
  double duration = 0.0;
  bool no_listen = false;
  std::optional<int> http;  // the browser viewer's port, when given
  int draw_port = 32769;    // with --http: RoboViz drawings relayed to the page from this UDP port
  std::string viewer_dir = KICKLAB_VIEWER_DIR;
};

// Set by SIGINT/SIGTERM; the server polls it through a timer-free check between cycles.
volatile std::sig_atomic_t g_signal = 0;
void on_signal(int) { g_signal = 1; }

struct RobotSnapshot {
  double height = 0.0;
  double tilt_deg = 0.0;
};

RobotSnapshot snapshot(const server::Simulation& sim, sim::RobotId id) {
  const auto pose = sim.world().torso_pose(id);
  const Eigen::Vector3d up = pose.linear().col(2);
  RobotSnapshot s;
  s.height = pose.translation().z();
  s.tilt_deg = std::acos(std::clamp(up.z(), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
  return s;
}

int run_server(const ServerArgs& a) {
  server::ServerOptions o;
  o.sync = a.sync;
  o.bind = a.bind;
  o.agent_port = static_cast<std::uint16_t>(a.port);
  o.monitor_port = static_cast<std::uint16_t>(a.monitor_port);
  o.listen = !a.no_listen;
  o.sync_skip_timeout = parse_duration(a.skip_timeout, "--sync-skip-timeout");
  o.sync_drop_timeout = parse_duration(a.drop_timeout, "--sync-drop-timeout");
  o.simulation.seed = a.seed;
  o.simulation.noise = !a.no_noise;
  o.simulation.physics = a.physics == "fast" ? sim::PhysicsMode::Fast : sim::PhysicsMode::Exact;

  std::vector<server::ScriptedAgentConfig> agents;
  if (!a.inprocess.empty()) agents = server::parse_inprocess_list(a.inprocess);

  // Before any port is printed: whoever reads it may stop us at once.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::unique_ptr<server::Server> srv;
  try {
    srv = std::make_unique<server::Server>(o);
  } catch (const std::system_error& e) {
    if (agents.empty() || !o.listen) throw;
    // In-process runs (make run) do not need the ports: go on without them rather than fail.
    spdlog::warn("cannot listen on {}:{}/{} ({}); running the in-process agents without sockets", o.bind,
                 o.agent_port, o.monitor_port, e.what());
    o.listen = false;
    srv = std::make_unique<server::Server>(o);
  }
  if (o.listen) {
    fmt::print("kicklab server: agents on {}:{}, monitors on {}:{}, {} mode, seed {}\n", o.bind,
               srv->agent_port(), o.bind, srv->monitor_port(), o.sync ? "sync" : "real-time", a.seed);
    std::fflush(stdout);
  }
  // The browser viewer: every monitor frame of the simulation, beside the TCP monitors.
  std::unique_ptr<web::ViewerServer> viewer;
  if (a.http) {
    web::ViewerOptions v;
    v.bind = a.bind;
    v.port = static_cast<std::uint16_t>(*a.http);
    v.static_dir = a.viewer_dir;
    v.mode = web::ViewerMode::Live;
    v.draw_port = static_cast<std::uint16_t>(a.draw_port);
    v.name = fmt::format("kicklab server (seed {})", a.seed);
    v.log = [](std::string_view line) { spdlog::info("viewer: {}", line); };
    viewer = std::make_unique<web::ViewerServer>(v);
    viewer->start();
    fmt::print("kicklab server: viewer at {}\n", viewer->url());
    if (viewer->draw_port() != 0) {
      fmt::print("kicklab server: drawings on {}:{} (UDP, RoboViz's protocol)\n", a.bind, viewer->draw_port());
    }
    std::fflush(stdout);
    srv->set_monitor_observer([&viewer, &srv](const std::string& message, bool full_state) {
      viewer->publish(message, full_state);
      // A page that just connected gets the kept full state, then a fresh one with the next frame.
      if (viewer->take_full_state_request()) srv->simulation().request_full_state();
    });
  }
  std::vector<server::AgentId> ids;
  for (const auto& c : agents)
    ids.push_back(srv->add_inprocess_agent(std::make_unique<server::ScriptedAgent>(c)));

  const auto stop_on_signal = [](const server::Simulation&) { return g_signal != 0; };

  if (a.duration <= 0.0) {
    const auto stats = srv->run(server::RunLimits{std::nullopt, std::nullopt, stop_on_signal});
    fmt::print("kicklab server: stopped after {} cycles ({:.1f} s wall)\n", stats.cycles, stats.wall_seconds);
    return 0;
  }

  const double cycle = srv->simulation().spec().physics.cycle;
  const auto total = static_cast<std::uint64_t>(std::llround(a.duration / cycle));
  // A few cycles for scene, init and beam, then the heights "after the beam".
  const std::uint64_t settle = std::min<std::uint64_t>(total, 5);
  auto stats = srv->run(server::RunLimits{settle, std::nullopt, stop_on_signal});
  std::vector<std::optional<RobotSnapshot>> start(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto info = srv->simulation().agent(ids[k]);
    if (info && info->robot) start[k] = snapshot(srv->simulation(), *info->robot);
  }
  const auto rest = srv->run(server::RunLimits{total - stats.cycles, std::nullopt, stop_on_signal});
  stats.cycles += rest.cycles;
  stats.wall_seconds += rest.wall_seconds;
  stats.ode_seconds += rest.ode_seconds;

  const auto& sim = srv->simulation();
  fmt::print("kicklab server: {} in-process agent(s), {} mode, {} physics, seed {}{}\n", ids.size(),
             o.sync ? "sync" : "real-time", a.physics, a.seed, o.simulation.noise ? "" : ", no noise");
  fmt::print(
      "ran {} cycles ({:.2f} simulated s) in {:.3f} s wall: {:.0f} cycles/s ({:.1f}x real time), "
      "{:.0f}% of the wall time inside ODE\n",
      stats.cycles, static_cast<double>(stats.cycles) * cycle, stats.wall_seconds, stats.cycles_per_second(),
      stats.cycles_per_second() * cycle,
      stats.wall_seconds > 0 ? 100.0 * stats.ode_seconds / stats.wall_seconds : 0.0);
  int fallen = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto info = sim.agent(ids[k]);
    if (!info || !info->robot) {
      fmt::print("agent {}: no robot\n", k + 1);
      ++fallen;
      continue;
    }
    const auto end = snapshot(sim, *info->robot);
    // Standing: torso centre well above the 0.25 m "not standing" line of the referee, and nearly upright.
    const bool up = end.height > 0.3 && end.tilt_deg < 30.0;
    if (!up) ++fallen;
    fmt::print(
        "agent {} ({} {} #{}, type {}): torso height {:.3f} m after the beam, {:.3f} m at the end, tilt "
        "{:.1f} deg: {}\n",
        k + 1, info->team, protocol::side_name_lower(info->side), info->unum, info->robot_type,
        start[k] ? start[k]->height : 0.0, end.height, end.tilt_deg, up ? "stayed up" : "FELL");
  }
  fmt::print("play mode {}, game time {:.2f} s, server time {:.2f} s, score {}:{}\n",
             referee::play_mode_name(sim.game_state().play_mode()), sim.game_state().time(),
             sim.server_time(), sim.game_state().score(protocol::Side::Left),
             sim.game_state().score(protocol::Side::Right));
  return fallen == 0 ? 0 : 1;
}

}  // namespace

void register_server_command(CLI::App& app) {
  auto args = std::make_shared<ServerArgs>();
  CLI::App* cmd = app.add_subcommand(
      "server",
      "rcssserver3d-compatible simulator: agents on --port, monitors and trainers on --monitor-port");
  cmd->add_flag("--sync", args->sync,
                "sync mode: a cycle runs once every agent with a robot has sent (syn); no real-time timer");
  cmd->add_option("--port", args->port, "agent port (0 = any free port, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--monitor-port", args->monitor_port, "monitor/trainer port (0 = any free port, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--seed", args->seed, "seed of every random choice (beam and vision noise)")
      ->capture_default_str();
  cmd->add_flag("--no-noise", args->no_noise, "switch off vision and beam noise");
  cmd->add_option("--bind", args->bind,
                  "address to listen on (rcssserver3d listens on all; 0.0.0.0 for that)")
      ->capture_default_str();
  cmd->add_option("--physics", args->physics, "exact (as rcssserver3d: its Nao, dWorldStep) or fast (merged hinge chains, about 4x faster)")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "fast"}));
  cmd->add_option("--sync-skip-timeout", args->skip_timeout,
                  "sync mode: cycles go on without an agent silent this long (e.g. 2s, 500ms)")
      ->capture_default_str();
  cmd->add_option("--sync-drop-timeout", args->drop_timeout, "sync mode: drop an agent silent this long")
      ->capture_default_str();
  cmd->add_option("--inprocess", args->inprocess,
                  "host scripted agents in the server: comma-separated stand[:N] or wiggle[:N], at most 22");
  cmd->add_option("--duration", args->duration,
                  "stop after this many simulated seconds and print what happened (0 = run until killed)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_flag("--no-listen", args->no_listen, "open no sockets (in-process agents only)");
  cmd->add_option("--http", args->http,
                  "serve the browser viewer on this HTTP port and stream the game to it (0 = any free port)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--viewer-dir", args->viewer_dir, "the built viewer page (npm run build in viewer/)")
      ->capture_default_str();
  cmd->add_option("--draw-port", args->draw_port,
                  "with --http: UDP port of RoboViz's drawing protocol, relayed to the page "
                  "(0 = any free port)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->callback([args] {
    try {
      finish(run_server(*args));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      spdlog::error("kicklab server: {}", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
