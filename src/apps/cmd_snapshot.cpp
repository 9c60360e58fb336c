// `kicklab snapshot REPLAY --at SECONDS -o frame.png`: one frame of a replay rendered to PNG by the browser
// viewer in headless Chromium, so a change to a skill can be looked at without a desktop. A replay-mode
// ViewerServer on a free loopback port serves the page; viewer/tools/snapshot.mjs (playwright-core) opens
// it, seeks, waits for window.kicklab.ready and writes the PNG; the PNG is checked (signature, size) and
// the server stopped. Every missing piece (node, Chromium, the built page, the script) and a damaged
// replay is one clear error and exit code 1.
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "apps/commands.hpp"
#include "web/viewer_server.hpp"

#ifndef KICKLAB_VIEWER_DIR
#define KICKLAB_VIEWER_DIR "viewer"
#endif

extern char** environ;

namespace kicklab::apps {

namespace {

namespace fs = std::filesystem;

struct SnapshotArgs {
  std::string replay;
  double at = 0.0;
  std::string out;
  int width = 1280;
  int height = 720;
  std::string viewer_dir = KICKLAB_VIEWER_DIR;
  std::string script;  // default: the repository's viewer/tools/snapshot.mjs
  std::string node = "node";
  double timeout = 120.0;
};

struct SnapshotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// This file is src/apps/cmd_snapshot.cpp of the repository (CMake compiles it by its absolute path), so
// the repository's viewer/tools/snapshot.mjs is found without the build having to say where the sources are.
fs::path default_script() {
  return fs::path(__FILE__).parent_path().parent_path().parent_path() / "viewer" / "tools" / "snapshot.mjs";
}

bool executable_on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const auto colon = dirs.find(':', start);
    const auto dir = dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!dir.empty() && ::access((fs::path(dir) / name).c_str(), X_OK) == 0) return true;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return false;
}

// Width and height of a PNG file (its IHDR chunk); throws SnapshotError when it is not a PNG.
std::pair<std::uint32_t, std::uint32_t> png_size(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<unsigned char, 24> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() != static_cast<std::streamsize>(head.size()) ||
      std::memcmp(head.data(), signature, 8) != 0 || std::memcmp(head.data() + 12, "IHDR", 4) != 0) {
    throw SnapshotError(file.string() + " is not a PNG file");
  }
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t{head[at]} << 24) | (std::uint32_t{head[at + 1]} << 16) |
           (std::uint32_t{head[at + 2]} << 8) | std::uint32_t{head[at + 3]};
  };
  return {be32(16), be32(20)};
}

// Runs the snapshot script with the child's stdout on our stderr (our stdout is for the result line);
// returns its exit code, -1 when it was killed after the timeout.
int run_script(const SnapshotArgs& a, const fs::path& script, const std::string& url) {
  std::vector<std::string> args = {a.node,
                                   script.string(),
                                   url,
                                   fmt::format("{}", a.at),
                                   a.out,
                                   std::to_string(a.width),
                                   std::to_string(a.height)};
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, 2, 1);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, a.node.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw SnapshotError(fmt::format("cannot run {}: {}", a.node, std::strerror(rc)));
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_snapshot(const SnapshotArgs& a) {
  // The replay first: a damaged file is the error whatever else is missing.
  web::ViewerOptions o;
  o.port = 0;
  o.static_dir = a.viewer_dir;
  o.mode = web::ViewerMode::Replay;
  o.replay = a.replay;
  o.log = [](std::string_view line) { spdlog::debug("{}", line); };
  web::ViewerServer server(o);
  server.start();  // reads the whole replay before it listens
  if (server.replay_error()) throw SnapshotError(*server.replay_error());

  if (!executable_on_path(a.node)) {
    throw SnapshotError(a.node + " (Node.js) is not installed or not on PATH: run scripts/install-deps.sh");
  }
  const fs::path script = a.script.empty() ? default_script() : fs::path(a.script);
  if (!fs::exists(script)) throw SnapshotError("the snapshot script " + script.string() + " is missing");
  const char* chromium_env = std::getenv("CHROMIUM");
  const std::string chromium = chromium_env && *chromium_env ? chromium_env : "/usr/bin/chromium";
  if (::access(chromium.c_str(), X_OK) != 0) {
    throw SnapshotError("Chromium is not installed at " + chromium +
                        " (apt-get install chromium, or set CHROMIUM to its path)");
  }
  if (!fs::exists(fs::path(a.viewer_dir) / "index.html")) {
    throw SnapshotError("the viewer page is not built in " + a.viewer_dir +
                        ": run scripts/install-deps.sh, then build the 'viewer' target");
  }

  std::error_code ec;
  fs::remove(a.out, ec);  // a PNG left from an earlier run must not pass for this one
  const int rc = run_script(a, script, server.url());
  server.stop();
  if (rc != 0) {
    throw SnapshotError(rc < 0 ? fmt::format("{} did not finish within {} s", script.string(), a.timeout)
                               : fmt::format("{} failed (exit code {})", script.string(), rc));
  }
  if (!fs::exists(a.out)) throw SnapshotError(script.string() + " wrote no " + a.out);
  const auto [w, h] = png_size(a.out);
  if (w != static_cast<std::uint32_t>(a.width) || h != static_cast<std::uint32_t>(a.height)) {
    throw SnapshotError(fmt::format("{} is {}x{}, not the {}x{} asked for", a.out, w, h, a.width, a.height));
  }
  fmt::print("{}: {}x{} at {} s of {}\n", a.out, w, h, a.at, a.replay);
  return 0;
}

}  // namespace

void register_snapshot_command(CLI::App& app) {
  auto args = std::make_shared<SnapshotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "snapshot", "render one frame of a replay to PNG through the browser viewer in headless Chromium");
  cmd->add_option("replay", args->replay, "replay file (.log.gz as kicklab match writes)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--at", args->at, "game time of the frame, seconds")
      ->required()
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_option("-o,--output", args->out, "the PNG to write")->required();
  cmd->add_option("--width", args->width, "image width, pixels")
      ->capture_default_str()
      ->check(CLI::Range(16, 8192));
  cmd->add_option("--height", args->height, "image height, pixels")
      ->capture_default_str()
      ->check(CLI::Range(16, 8192));
  cmd->add_option("--viewer-dir", args->viewer_dir, "the built viewer page (npm run build in viewer/)")
      ->capture_default_str();
  cmd->add_option("--script", args->script,
                  "the page driver (default: the repository's viewer/tools/snapshot.mjs)");
  cmd->add_option("--node", args->node, "Node.js program")->capture_default_str();
  cmd->add_option("--timeout", args->timeout, "give up after this many seconds")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 3600.0));
  cmd->callback([args] {
    spdlog::set_default_logger(spdlog::stderr_color_mt("snapshot"));
    try {
      finish(run_snapshot(*args));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab snapshot: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
