#pragma once
// The UDP side of debug drawings: a socket on the viewer server's io_context (RoboViz's port 32769 by
// default) whose datagrams are decoded (drawing_decoder.hpp) and handed on, one "draw {...}" text frame per
// command. A malformed datagram is dropped; the log gets one line naming its sender and what is wrong, at
// most one such line every few seconds (a sender in a loop must not flood the log), with the count dropped
// since the last line.
#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace kicklab::web {

class DrawingRelay {
 public:
  using Deliver = std::function<void(std::string frame)>;
  using Log = std::function<void(const std::string& line)>;

  // Binds bind:port (port 0: any free port). Throws std::system_error naming the address when it cannot.
  DrawingRelay(boost::asio::io_context& io, const std::string& bind, std::uint16_t port, Deliver deliver,
               Log log, std::chrono::steady_clock::duration log_every = std::chrono::seconds(5));
  std::uint16_t port() const { return port_; }
  void close();

 private:
  void receive();
  void on_datagram(std::string_view bytes);

  boost::asio::ip::udp::socket socket_;
  boost::asio::ip::udp::endpoint sender_;
  std::array<char, 65536> buffer_{};
  Deliver deliver_;
  Log log_;
  std::chrono::steady_clock::duration log_every_;
  std::optional<std::chrono::steady_clock::time_point> last_log_;
  std::size_t unlogged_ = 0;  // malformed datagrams dropped since the last log line
  std::uint16_t port_ = 0;
};

}  // namespace kicklab::web
