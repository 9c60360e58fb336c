// `kicklab view REPLAY | RUN_FOLDER`: serves a replay, or an optimization run's folder (its history.jsonl,
// read again at every poll of the page while the run goes on), to the browser viewer. The URL is the first
// line of stdout (what a script or a test with --http 0 waits for); the server runs until SIGINT/SIGTERM. A
// damaged replay is reported on stderr at once and on the page (HTTP 422 at /api/replay), and the command
// then exits 1.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "apps/commands.hpp"
#include "web/viewer_server.hpp"

#ifndef KICKLAB_VIEWER_DIR
#define KICKLAB_VIEWER_DIR "viewer"
#endif

namespace kicklab::apps {

namespace {

struct ViewArgs {
  std::string target;
  int http = 8080;
  std::string bind = "127.0.0.1";
  std::string viewer_dir = KICKLAB_VIEWER_DIR;
};

// Set by SIGINT/SIGTERM and polled by the waiting loop.
volatile std::sig_atomic_t g_view_signal = 0;
void on_view_signal(int) { g_view_signal = 1; }

int run_view(const ViewArgs& a) {
  web::ViewerOptions o;
  o.bind = a.bind;
  o.port = static_cast<std::uint16_t>(a.http);
  o.static_dir = a.viewer_dir;
  if (std::filesystem::is_directory(a.target)) {
    o.mode = web::ViewerMode::Run;
    o.run_folder = a.target;
  } else {
    o.mode = web::ViewerMode::Replay;
    o.replay = a.target;
  }
  o.log = [](std::string_view line) { spdlog::info("{}", line); };
  // Before the URL goes out: whoever reads it may stop us at once.
  std::signal(SIGINT, on_view_signal);
  std::signal(SIGTERM, on_view_signal);
  web::ViewerServer server(o);
  server.start();
  fmt::print("{}\n", server.url());
  std::fflush(stdout);
  if (server.replay_error()) {
    std::fprintf(stderr, "kicklab view: %s\n", server.replay_error()->c_str());
    std::fflush(stderr);
  }
  while (g_view_signal == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server.stop();
  return server.replay_error() ? 1 : 0;
}

}  // namespace

void register_view_command(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "serve a replay or an optimization run's folder to the browser viewer; prints the URL "
      "(http://ADDR:PORT/) on the first line");
  cmd->add_option("replay", args->target,
                  "replay file (.log.gz as kicklab match writes, or an uncompressed log), or a run folder "
                  "holding history.jsonl")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--http", args->http, "HTTP port of the viewer (0 = any free port)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--bind", args->bind, "address to listen on (0.0.0.0 for every interface)")
      ->capture_default_str();
  cmd->add_option("--viewer-dir", args->viewer_dir, "the built viewer page (npm run build in viewer/)")
      ->capture_default_str();
  cmd->callback([args] {
    spdlog::set_default_logger(spdlog::stderr_color_mt("view"));
    try {
      finish(run_view(*args));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab view: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
