#include "web/drawing_relay.hpp"

#include <system_error>
#include <utility>

#include "web/drawing_decoder.hpp"

namespace kicklab::web {

namespace net = boost::asio;
using udp = net::ip::udp;

DrawingRelay::DrawingRelay(net::io_context& io, const std::string& bind, std::uint16_t port, Deliver deliver,
                           Log log, std::chrono::steady_clock::duration log_every)
    : socket_(io), deliver_(std::move(deliver)), log_(std::move(log)), log_every_(log_every) {
  boost::system::error_code ec;
  const auto address = net::ip::make_address(bind, ec);
  if (ec) {
    throw std::system_error(std::error_code(ec.value(), std::system_category()),
                            "drawings: '" + bind + "' is not an IP address");
  }
  const udp::endpoint endpoint(address, port);
  socket_.open(endpoint.protocol(), ec);
  if (!ec) socket_.bind(endpoint, ec);
  if (ec) {
    throw std::system_error(std::error_code(ec.value(), std::system_category()),
                            "drawings: cannot bind UDP " + bind + ":" + std::to_string(port));
  }
  port_ = socket_.local_endpoint().port();
  receive();
}

void DrawingRelay::close() {
  boost::system::error_code ec;
  socket_.close(ec);
}

void DrawingRelay::receive() {
  socket_.async_receive_from(net::buffer(buffer_), sender_,
                             [this](boost::system::error_code ec, std::size_t n) {
                               if (ec == net::error::operation_aborted || !socket_.is_open()) return;
                               if (!ec) on_datagram(std::string_view(buffer_.data(), n));
                               receive();
                             });
}

void DrawingRelay::on_datagram(std::string_view bytes) {
  const auto decoded = decode_drawing_datagram(bytes);
  if (decoded.error.empty()) {
    for (const auto& command : decoded.commands) deliver_(drawing_frame(command));
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (last_log_ && now - *last_log_ < log_every_) {
    ++unlogged_;
    return;
  }
  std::string line = "drawing from " + sender_.address().to_string() + ":" + std::to_string(sender_.port()) +
                     " dropped (" + std::to_string(bytes.size()) + " bytes): " + decoded.error;
  if (unlogged_ > 0) line += "; " + std::to_string(unlogged_) + " more malformed since the last such line";
  unlogged_ = 0;
  last_log_ = now;
  if (log_) log_(line);
}

}  // namespace kicklab::web
