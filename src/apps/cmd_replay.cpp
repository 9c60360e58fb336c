// `kicklab replay FILE`: what happened in a replay (score, goals, play modes over time), as text or
// --json; with --serve, the replay played again on the monitor port for a viewer (RoboViz,
// rcssmonitor3d) at the recorded pace.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "apps/commands.hpp"
#include "match/replay_server.hpp"
#include "match/replay_summary.hpp"

namespace kicklab::apps {

namespace {

struct ReplayArgs {
  std::string file;
  bool json = false;
  bool serve = false;
  std::uint16_t port = 3200;
  std::string bind = "127.0.0.1";
  double speed = 1.0;
};

int run_replay(const ReplayArgs& a) {
  if (!a.serve) {
    const auto summary = match::summarize_replay(a.file);
    if (a.json) {
      fmt::print("{}\n", match::to_json(summary).dump(2));
    } else {
      fmt::print("{}", match::to_text(summary));
    }
    std::fflush(stdout);
    return 0;
  }
  match::ReplayServeOptions o;
  o.bind = a.bind;
  o.port = a.port;
  o.speed = a.speed;
  o.log = [](std::string_view line) { spdlog::info("{}", line); };
  match::ReplayServer server(a.file, o);
  // The port line is what a script (or a test with --port 0) waits for.
  std::fprintf(stderr, "replaying %s to monitors on %s:%u at %gx (starts when a monitor connects)\n",
               a.file.c_str(), a.bind.c_str(), static_cast<unsigned>(server.port()), a.speed);
  std::fflush(stderr);
  const auto stats = server.run();
  std::fprintf(stderr, "replay done: %zu frames to %zu monitor(s)\n", stats.frames, stats.monitors);
  return 0;
}

}  // namespace

void register_replay_command(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "summary of a replay (score, goals, play modes); --serve plays it to monitors");
  cmd->add_option("file", args->file, "replay file (.log.gz as kicklab match writes, or an uncompressed log)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", args->json, "print the summary as one JSON object");
  cmd->add_flag("--serve", args->serve, "serve the stream on the monitor port instead of summarizing");
  cmd->add_option("--port", args->port, "monitor port to listen on with --serve (0: any free port)")
      ->capture_default_str();
  cmd->add_option("--bind", args->bind, "address to listen on with --serve")->capture_default_str();
  cmd->add_option("--speed", args->speed, "playback speed with --serve (2: twice as fast as played)")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1e6));
  cmd->callback([args] {
    auto log = spdlog::stderr_color_mt("replay");
    spdlog::set_default_logger(log);
    try {
      finish(run_replay(*args));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab replay: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
