#pragma once
// Helpers for the server tests: an in-process agent whose replies the test scripts and which records what
// it was sent, a blocking TCP client that speaks the framing, and a log sink that counts log lines.
#include <poll.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <asio.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/framing.hpp"
#include "protocol/perception.hpp"
#include "server/inprocess_agent.hpp"
#include "server/scripted_agent.hpp"

namespace kicklab::server::test {

// Replies with `script(index, perception)` or, by default, the scripted stand agent's messages.
class RecordingAgent : public InProcessAgent {
 public:
  using Script = std::function<std::string(std::size_t, std::string_view)>;
  explicit RecordingAgent(ScriptedAgentConfig config = {}, Script script = {})
      : config_(script ? std::move(config) : with_effectors(std::move(config))), script_(std::move(script)) {}
  std::string connect() override { return scene_.value_or(scripted_scene(config_)); }
  std::string act(std::string_view perception) override {
    perceptions.emplace_back(perception);
    const std::size_t i = perceptions.size() - 1;
    if (script_) {
      std::string r = script_(i, perception);
      replies.push_back(r);
      return r;
    }
    replies.push_back(scripted_reply(config_, i));
    return replies.back();
  }
  void set_scene(std::string scene) { scene_ = std::move(scene); }

  std::vector<std::string> perceptions;
  std::vector<std::string> replies;

 private:
  ScriptedAgentConfig config_;
  Script script_;
  std::optional<std::string> scene_;
};

// A blocking client with a read timeout.
class TcpClient {
 public:
  explicit TcpClient(std::uint16_t port) : socket_(io_) {
    socket_.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    socket_.set_option(asio::ip::tcp::no_delay(true));
  }
  void send(std::string_view payload) {
    std::string out;
    protocol::append_frame(out, payload);
    send_raw(out);
  }
  void send_raw(std::string_view bytes) {
    asio::error_code ec;
    asio::write(socket_, asio::buffer(bytes.data(), bytes.size()), ec);
  }
  // The next frame, or nullopt on timeout or when the server closed the connection (closed() tells which).
  std::optional<std::string> receive(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    std::string payload;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (decoder_.next(payload) == protocol::FrameDecoder::Status::Frame) return payload;
      if (closed_) return std::nullopt;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::steady_clock::duration::zero()) return std::nullopt;
      if (!wait_readable(std::chrono::duration_cast<std::chrono::milliseconds>(left))) return std::nullopt;
      char buf[65536];
      asio::error_code ec;
      const std::size_t n = socket_.read_some(asio::buffer(buf), ec);
      if (ec) {
        closed_ = true;
        continue;
      }
      decoder_.feed(buf, n);
    }
  }
  bool closed() const { return closed_; }
  std::uint16_t local_port() const { return socket_.local_endpoint().port(); }
  std::string name() const { return "127.0.0.1:" + std::to_string(local_port()); }
  // Waits until the server closes the connection (reading and discarding frames); false on timeout.
  bool wait_closed(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!closed_ && std::chrono::steady_clock::now() < deadline) {
      receive(
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
    }
    return closed_;
  }
  void close() {
    asio::error_code ec;
    socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
    socket_.close(ec);
  }

 private:
  bool wait_readable(std::chrono::milliseconds timeout) {
    pollfd p{socket_.native_handle(), POLLIN, 0};
    return ::poll(&p, 1, static_cast<int>(std::max<long long>(1, timeout.count()))) > 0;
  }
  asio::io_context io_;
  asio::ip::tcp::socket socket_;
  protocol::FrameDecoder decoder_;
  bool closed_ = false;
};

// Captures every log line while alive.
class LogCapture {
 public:
  LogCapture()
      : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(10000)),
        previous_(spdlog::default_logger()) {
    auto logger = std::make_shared<spdlog::logger>("test", sink_);
    logger->set_level(spdlog::level::info);
    spdlog::set_default_logger(logger);
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  std::vector<std::string> lines() const { return sink_->last_formatted(); }
  // Lines that contain every one of the given words.
  std::size_t count(std::initializer_list<std::string_view> words) const {
    std::size_t n = 0;
    for (const auto& l : lines()) {
      bool all = true;
      for (auto w : words) all = all && l.find(w) != std::string::npos;
      n += all ? 1 : 0;
    }
    return n;
  }

 private:
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

inline double perception_time(std::string_view message) {
  return protocol::parse_perception(message).time.value_or(-1.0);
}

}  // namespace kicklab::server::test
