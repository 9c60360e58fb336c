#pragma once
// `kicklab replay FILE --serve`: plays a replay to monitors (RoboViz, rcssmonitor3d) on the monitor port,
// as rcssserver3d would have sent it live: every message framed with the 4-byte big-endian length, at the
// recorded pace (the game-time step between two frames, or 0.04 s when the clock stands still, divided by
// `speed`). Playback starts when the first monitor connects (so a viewer started after the command still
// sees the kick-off). A monitor that connects later first gets the last full state seen so far, with the
// current score, time and play mode in its predicates, so it can build the scene before the updates that
// follow. A monitor that goes away costs one log line; the others are served on.
#include <asio.hpp>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "match/replay_reader.hpp"
#include "protocol/monitor_decoder.hpp"

namespace kicklab::match {

struct ReplayServeOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 3200;     // 0: any free port (see ReplayServer::port())
  double speed = 1.0;            // > 0; 2 plays twice as fast as the game was played
  double idle_step = 0.04;       // wall time between frames whose game time does not advance (x 1/speed)
  double max_step = 1.0;         // a longer game-time jump (a trainer time change) is played as idle_step
  bool wait_for_monitor = true;  // hold the first frame until a monitor is connected
  std::function<void(std::string_view)> log;  // one line per connect / disconnect (nothing when empty)
};

struct ReplayServeStats {
  std::size_t frames = 0;    // messages played
  std::size_t monitors = 0;  // connections accepted over the run
  std::size_t sent = 0;      // frames queued to monitors, summed over monitors
};

class ReplayServer {
 public:
  // Opens the file and binds the port; throws ReplayError or std::system_error (port in use).
  ReplayServer(const std::filesystem::path& file, ReplayServeOptions options);
  ~ReplayServer();
  ReplayServer(const ReplayServer&) = delete;
  ReplayServer& operator=(const ReplayServer&) = delete;

  std::uint16_t port() const;
  // Plays the whole file and returns after the last frame has been written to every monitor (or after
  // stop()). Throws ReplayError on a damaged file (frames before the fault have been sent).
  ReplayServeStats run();
  void stop();  // from any thread

 private:
  struct Monitor;  // one connection: its socket and the frames queued for it
  void accept();
  void read(const std::shared_ptr<Monitor>& m);
  void send(const std::shared_ptr<Monitor>& m, std::string_view message);
  void write(const std::shared_ptr<Monitor>& m);
  void drop(const std::shared_ptr<Monitor>& m, const std::string& why);
  void start_playing();
  void play_next();
  std::string late_start_frame() const;
  void log(const std::string& line) const;
  void finish_if_flushed();

  std::filesystem::path file_;
  ReplayServeOptions options_;
  ReplayReader reader_;
  protocol::MonitorDecoder decoder_;
  asio::io_context io_;
  asio::ip::tcp::acceptor acceptor_;
  asio::steady_timer timer_;
  std::map<std::uint64_t, std::shared_ptr<Monitor>> monitors_;
  std::uint64_t next_monitor_ = 1;
  std::optional<std::string> next_message_;  // read, due at next_due_
  std::chrono::steady_clock::time_point next_due_{};
  std::optional<double> last_time_;  // game time of the frame last played
  std::string last_full_state_;      // the scene part of the last RSG, with its predicates cut off
  bool playing_ = false;
  bool done_ = false;
  std::atomic<bool> stop_{false};
  std::optional<ReplayError> error_;
  ReplayServeStats stats_;
};

}  // namespace kicklab::match
