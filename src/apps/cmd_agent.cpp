// `kicklab agent`: one kicklab player (agent/agent.hpp) over TCP against kicklab's server or a real
// rcssserver3d, with the same binary and no change: scene, init, then one reply with (syn) per perception
// (tcp_client.hpp: in real-time mode queued perceptions are dropped for the newest). It ends when the server
// closes the connection or on SIGINT/SIGTERM (scripts/kill.sh), printing a one-line summary either way.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "agent/agent.hpp"
#include "agent/tcp_client.hpp"
#include "agent/world/world_model.hpp"
#include "apps/commands.hpp"

namespace kicklab::apps {

namespace {

struct AgentArgs {
  std::string host = "127.0.0.1";
  int port = 3100;
  std::string team = "kicklab";
  int unum = 0;
  int type = 0;
  std::vector<std::string> params;
  std::uint64_t seed = 0;
  std::string data_dir;
  double connect_timeout = 0.0;
  bool no_syn = false;
  bool print_modules = false;
};

// Set from the signal handler (a lock-free atomic is async-signal-safe); the client polls it.
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
static_assert(std::atomic<bool>::is_always_lock_free);

int run_agent(const AgentArgs& a) {
  agent::AgentConfig c;
  c.team = a.team;
  c.unum = a.unum;
  c.robot_type = a.type;
  for (const auto& p : a.params) c.param_files.emplace_back(p);
  c.data_dir = a.data_dir;
  c.seed = a.seed;
  c.sync = !a.no_syn;
  agent::Agent player(c);
  if (a.print_modules) {
    fmt::print("{}", player.describe_modules());
    return 0;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  agent::ClientOptions o;
  o.connect_timeout_s = a.connect_timeout;
  const agent::ClientReport r =
      agent::run_tcp_agent(player, a.host, static_cast<std::uint16_t>(a.port), o, &g_stop);
  const bool ok = r.end == "server closed the connection" || r.end == "stopped";
  fmt::print(
      "kicklab agent {} #{} type {} on {}:{}: {} perceptions, {} skipped, {} lost cycles, {} malformed, "
      "server time {:.2f} s; {}\n",
      a.team, player.world().game().unum > 0 ? player.world().game().unum : a.unum, a.type, a.host, a.port,
      r.perceptions, r.skipped, player.lost_cycles(), player.faults(), player.world().game().server_time,
      r.end);
  std::fflush(stdout);
  return ok ? 0 : 1;
}

}  // namespace

void register_agent_command(CLI::App& app) {
  auto args = std::make_shared<AgentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "agent", "one kicklab player over TCP (kicklab server or rcssserver3d); ends when the server closes");
  cmd->add_option("--host", args->host, "server address")->capture_default_str();
  cmd->add_option("--port", args->port, "server agent port")->capture_default_str()->check(CLI::Range(1, 65535));
  cmd->add_option("--team", args->team, "team name sent in init")->capture_default_str();
  cmd->add_option("--unum", args->unum, "uniform number 1..11 (0: the server picks)")
      ->capture_default_str()
      ->check(CLI::Range(0, 11));
  cmd->add_option("--type", args->type, "heterogeneous Nao type (nao_hetero.rsg)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4));
  cmd->add_option("--params", args->params,
                  "parameter files overlaid on data/agent/defaults and the type's overlay, in order")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", args->seed, "seed of the world model's random choices")->capture_default_str();
  cmd->add_option("--data-dir", args->data_dir, "data folder (default: the source tree's data/)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--connect-timeout", args->connect_timeout,
                  "seconds to keep retrying the connection (the server may still be starting)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  cmd->add_flag("--no-syn", args->no_syn, "do not append (syn) (it is harmless in real-time mode)");
  cmd->add_flag("--print-modules", args->print_modules, "print the module pipeline and exit");
  cmd->callback([args] {
    try {
      finish(run_agent(*args));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab agent %s #%d: %s\n", args->team.c_str(), args->unum, e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
