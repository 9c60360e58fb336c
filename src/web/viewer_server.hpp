#pragma once
// The browser viewer's server: the built page (viewer/, three.js) as static files, /api/info, and either
// the live monitor stream over a WebSocket (`kicklab server --http PORT`) or a replay file as text
// (`kicklab view REPLAY`).
//
//   GET /, /assets/...   files of the static folder ("/" is index.html); ".." or a path leading outside
//                        the folder gives 404
//   GET /api/info        {"mode": "live" | "replay", "name": "<replay file name or server label>"}
//   GET /api/replay      replay mode: every monitor message of the file, '\n'-terminated, as text/plain;
//                        HTTP 422 {"error": "<file:line: what>"} when the file is damaged
//   WS  /ws/live         live mode: each monitor message as one text frame, the first one a full state;
//                        with a drawing port, also every debug drawing an agent sent there (RoboViz's UDP
//                        protocol, drawing_decoder.hpp) as a text frame "draw {json}"
//   GET /api/history     run mode: history.jsonl of the run folder past ?from=BYTES, whole lines
//                        (run_source.hpp); 200 with an empty body when nothing new, 416 when from is past the
//                        end (the file was replaced), 400 when from is not a number
//
// It runs on its own thread and io_context (Boost.Beast over boost::asio, out of this header). publish()
// comes from the simulation thread and never blocks it: a message is handed to the server's thread, which
// queues it per client; a client whose queue grows past the limit (slow, or gone without closing) is
// dropped with one log line.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace kicklab::web {

enum class ViewerMode { Live, Replay, Run };

struct ViewerOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 0;            // 0: any free port (see ViewerServer::port())
  std::filesystem::path static_dir;  // the built page (index.html and its assets)
  ViewerMode mode = ViewerMode::Live;
  std::filesystem::path replay;                 // replay mode: the file served at /api/replay
  std::string name = "kicklab server";          // live mode: the label in /api/info
  std::filesystem::path run_folder;             // run mode: the optimization run's folder
  std::optional<std::uint16_t> draw_port;       // live mode: relay RoboViz drawings from this UDP port (0: any)
  std::size_t max_queued_bytes = 32u << 20;     // per WebSocket client; past it the client is dropped
  std::size_t replay_piece_bytes = 256u << 10;  // /api/replay is written in pieces of about this size
  std::function<void(std::string_view)> log;    // one line per client dropped, warnings (nothing when empty)
};

class ViewerServer {
 public:
  explicit ViewerServer(ViewerOptions options);
  ~ViewerServer();  // stop()s
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  // Replay mode: checks the whole file first (a damaged one is not an exception: see replay_error()).
  // Binds the port and starts the server's thread. Throws std::system_error when the port cannot be bound.
  void start();
  std::uint16_t port() const;  // the bound port (after start())
  std::string url() const;     // "http://127.0.0.1:PORT/" (the bind address, loopback for 0.0.0.0)
  std::uint16_t draw_port() const;  // the bound UDP port of the drawing relay (0 when there is none)
  // Replay mode: the damaged file's error (names file and line), served as the 422 of /api/replay.
  const std::optional<std::string>& replay_error() const { return replay_error_; }

  // Live mode, from any thread: one monitor message. The last full state is kept and sent first to every
  // page that connects later; a page connecting before any full state waits for the next one.
  void publish(const std::string& monitor_message, bool full_state);
  // True once after a page connected: the simulation should send a fresh full state (the kept one may be
  // older than the updates that follow it).
  bool take_full_state_request() { return full_state_request_.exchange(false); }
  std::size_t live_clients() const { return live_clients_.load(); }

  // Closes every connection and joins the server's thread; idempotent.
  void stop();

 private:
  struct Impl;  // Beast and boost::asio live in viewer_server.cpp only
  ViewerOptions options_;
  std::optional<std::string> replay_error_;
  std::atomic<bool> full_state_request_{false};
  std::atomic<std::size_t> live_clients_{0};
  std::unique_ptr<Impl> impl_;
};

}  // namespace kicklab::web
