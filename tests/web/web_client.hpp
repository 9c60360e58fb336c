#pragma once
// Small blocking HTTP and WebSocket clients (Boost.Beast) for the viewer server's tests. Every read gives
// up after a few seconds (SO_RCVTIMEO), so a server that fails to answer fails the test instead of hanging.
#include <sys/socket.h>
#include <sys/time.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstdint>
#include <string>

namespace kicklab::testing {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

inline void set_receive_timeout(tcp::socket& socket, int seconds) {
  timeval tv{};
  tv.tv_sec = seconds;
  ::setsockopt(socket.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
}

struct HttpReply {
  int status = 0;
  std::string content_type;
  std::string body;
};

// One GET of `target` (sent as is, so "/../x" reaches the server unchanged).
inline HttpReply http_get(std::uint16_t port, const std::string& target) {
  net::io_context io;
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  set_receive_timeout(socket, 10);
  http::request<http::empty_body> req{http::verb::get, target, 11};
  req.set(http::field::host, "127.0.0.1");
  req.keep_alive(false);
  http::write(socket, req);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(1u << 30);
  http::read(socket, buffer, parser);
  HttpReply reply;
  reply.status = static_cast<int>(parser.get().result_int());
  reply.content_type = std::string(parser.get()[http::field::content_type]);
  reply.body = parser.get().body();
  return reply;
}

// A page's WebSocket to /ws/live.
class LiveSocket {
 public:
  explicit LiveSocket(std::uint16_t port) : ws_(io_) {
    ws_.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    set_receive_timeout(ws_.next_layer(), 10);
    ws_.handshake("127.0.0.1:" + std::to_string(port), "/ws/live");
  }
  std::string read() {
    beast::flat_buffer buffer;
    ws_.read(buffer);
    return beast::buffers_to_string(buffer.data());
  }
  bool got_text() const { return ws_.got_text(); }
  // Gone without a WebSocket close: what a crashed browser tab looks like.
  void vanish() {
    beast::error_code ec;
    ws_.next_layer().close(ec);
  }
  // Connected, reading nothing: a page that cannot keep up.
  void shrink_receive_buffer() { ws_.next_layer().set_option(net::socket_base::receive_buffer_size(4096)); }

 private:
  net::io_context io_;
  websocket::stream<tcp::socket> ws_;
};

}  // namespace kicklab::testing
