#include "agent/tcp_client.hpp"

#include <fmt/format.h>
#include <poll.h>

#include <array>
#include <cerrno>
#include <asio.hpp>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "protocol/framing.hpp"

namespace kicklab::agent {

namespace {

using Clock = std::chrono::steady_clock;

// How often a blocked read looks at the stop flag, and how soon a refused connection is tried again.
constexpr int kStopPollMs = 100;
constexpr auto kRetryDelay = std::chrono::milliseconds(100);
constexpr std::size_t kReadChunk = 16384;

bool is_close(const asio::error_code& ec) {
  return ec == asio::error::eof || ec == asio::error::connection_reset || ec == asio::error::broken_pipe ||
         ec == asio::error::connection_aborted;
}

void connect(asio::ip::tcp::socket& socket, asio::io_context& io, const std::string& host, std::uint16_t port,
             double timeout_s) {
  asio::ip::tcp::resolver resolver(io);
  asio::error_code ec;
  const auto endpoints = resolver.resolve(host, std::to_string(port), ec);
  if (ec) throw std::runtime_error(fmt::format("cannot resolve {}:{}: {}", host, port, ec.message()));
  const auto give_up = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    asio::connect(socket, endpoints, ec);
    if (!ec) break;
    if (Clock::now() >= give_up)
      throw std::runtime_error(fmt::format("cannot connect to {}:{}: {}", host, port, ec.message()));
    std::this_thread::sleep_for(kRetryDelay);
  }
  socket.set_option(asio::ip::tcp::no_delay(true));
}

// Sends one framed message; false when the server has gone.
bool send(asio::ip::tcp::socket& socket, std::string& frame, std::string_view payload) {
  frame.clear();
  protocol::append_frame(frame, payload);
  asio::error_code ec;
  asio::write(socket, asio::buffer(frame), ec);
  if (ec && !is_close(ec)) throw asio::system_error(ec);
  return !ec;
}

}  // namespace

ClientReport run_tcp_agent(Agent& agent, const std::string& host, std::uint16_t port,
                           const std::atomic<bool>* stop) {
  return run_tcp_agent(agent, host, port, ClientOptions{}, stop);
}

ClientReport run_tcp_agent(Agent& agent, const std::string& host, std::uint16_t port,
                           const ClientOptions& options, const std::atomic<bool>* stop) {
  asio::io_context io;
  asio::ip::tcp::socket socket(io);
  connect(socket, io, host, port, options.connect_timeout_s);

  ClientReport report;
  std::string frame;
  if (!send(socket, frame, agent.connect())) {
    report.end = "server closed the connection";
    return report;
  }
  protocol::FrameDecoder decoder;
  std::array<char, kReadChunk> chunk{};
  std::string payload, newest;
  for (;;) {
    if (stop != nullptr && stop->load()) {
      report.end = "stopped";
      return report;
    }
    pollfd pfd{socket.native_handle(), POLLIN, 0};
    const int ready = ::poll(&pfd, 1, kStopPollMs);
    if (ready < 0 && errno == EINTR) continue;  // a signal: look at `stop` again
    if (ready <= 0) continue;
    // Everything the server has sent so far: the first read has data (poll said so), the rest only what is
    // already buffered, so a perception is never waited for here.
    asio::error_code ec;
    do {
      const std::size_t n = socket.read_some(asio::buffer(chunk), ec);
      if (ec) break;
      decoder.feed(chunk.data(), n);
    } while (socket.available(ec) > 0 && !ec);
    if (ec) {
      if (is_close(ec)) {
        report.end = "server closed the connection";
        return report;
      }
      report.end = fmt::format("read error: {}", ec.message());
      return report;
    }
    std::uint64_t got = 0;
    for (;;) {
      const auto status = decoder.next(payload);
      if (status == protocol::FrameDecoder::Status::NeedMore) break;
      if (status == protocol::FrameDecoder::Status::TooLong) {
        report.end = fmt::format("the server sent a frame of {} bytes (over {}): framing lost",
                                 decoder.bad_length().value_or(0), protocol::kMaxFrameLength);
        return report;
      }
      newest.swap(payload);
      ++got;
    }
    if (got == 0) continue;
    report.skipped += got - 1;
    ++report.perceptions;
    const std::string reply = agent.act(newest);
    if (options.on_cycle) options.on_cycle(newest, reply);
    if (!send(socket, frame, reply)) {
      report.end = "server closed the connection";
      return report;
    }
  }
}

}  // namespace kicklab::agent
