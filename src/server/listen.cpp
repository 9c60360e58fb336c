#include "server/listen.hpp"

namespace kicklab::server {

asio::ip::tcp::acceptor make_acceptor(asio::io_context& io, const std::string& bind, std::uint16_t port) {
  const asio::ip::tcp::endpoint ep(asio::ip::make_address(bind), port);
  asio::ip::tcp::acceptor a(io);
  a.open(ep.protocol());
  a.set_option(asio::ip::tcp::acceptor::reuse_address(true));
  a.bind(ep);
  a.listen();
  return a;
}

}  // namespace kicklab::server
