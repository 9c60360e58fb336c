#pragma once
// One TCP connection on the agent or the monitor port. It only moves bytes: it reads, cuts the stream into
// frames (4-byte big-endian length, protocol/framing.hpp) and hands each payload to its owner; it frames
// and writes what it is given. It never interprets a payload. Faults of the stream itself (a length over
// 1 MiB, a peer that closes mid-frame, a peer that stops reading) close it with a reason the owner logs.
#include <array>
#include <asio.hpp>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "protocol/framing.hpp"

namespace kicklab::server {

enum class CloseReason {
  PeerClosed,            // clean end of stream between frames
  PeerClosedMidMessage,  // end of stream inside a frame
  FrameTooLong,          // a length prefix over kMaxFrameLength
  ReadError,
  WriteError,
  OutputOverflow,  // the peer does not read what it is sent
  ByServer,        // close() was called
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  using Clock = std::chrono::steady_clock;
  struct Handlers {
    std::function<void(const std::string& payload)> frame;
    std::function<void(CloseReason reason, const std::string& detail)> closed;  // once, not after close()
  };
  static constexpr std::size_t kMaxPendingOutput = 16u << 20;  // 16 MiB queued for a peer that does not read

  Session(asio::ip::tcp::socket socket, std::string peer);
  void start(Handlers handlers);
  void send(std::string_view payload);
  void close();  // closes quietly: the closed handler is not called

  const std::string& peer() const { return peer_; }
  bool open() const { return open_; }
  Clock::time_point connected_at() const { return connected_at_; }
  Clock::time_point last_frame_at() const { return last_frame_at_; }
  std::uint64_t frames_received() const { return frames_; }

 private:
  void read();
  void write();
  void fail(CloseReason reason, const std::string& detail);

  asio::ip::tcp::socket socket_;
  std::string peer_;
  Handlers handlers_;
  protocol::FrameDecoder decoder_;
  std::array<char, 65536> read_buffer_{};
  std::string writing_;  // the buffer an async_write owns
  std::string pending_;  // frames queued while a write is in flight
  bool write_in_flight_ = false;
  bool open_ = true;
  std::string payload_;
  Clock::time_point connected_at_ = Clock::now();
  Clock::time_point last_frame_at_ = connected_at_;
  std::uint64_t frames_ = 0;
};

std::string_view close_reason_text(CloseReason r);

}  // namespace kicklab::server
