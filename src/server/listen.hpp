#pragma once
// A listening TCP socket on bind:port (port 0 = a free port), as every kicklab server opens one: address
// reuse on, so a restarted server gets its port back at once. Throws asio's system_error on a bad address or a
// taken port.
#include <asio.hpp>
#include <cstdint>
#include <string>

namespace kicklab::server {

asio::ip::tcp::acceptor make_acceptor(asio::io_context& io, const std::string& bind, std::uint16_t port);

}  // namespace kicklab::server
