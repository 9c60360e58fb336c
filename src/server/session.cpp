#include "server/session.hpp"

#include <fmt/format.h>

namespace kicklab::server {

std::string_view close_reason_text(CloseReason r) {
  switch (r) {
    case CloseReason::PeerClosed:
      return "closed the connection";
    case CloseReason::PeerClosedMidMessage:
      return "closed the connection in the middle of a message";
    case CloseReason::FrameTooLong:
      return "sent a length prefix over 1 MiB";
    case CloseReason::ReadError:
      return "read error";
    case CloseReason::WriteError:
      return "write error";
    case CloseReason::OutputOverflow:
      return "does not read its messages";
    case CloseReason::ByServer:
      return "closed by the server";
  }
  return "closed";
}

Session::Session(asio::ip::tcp::socket socket, std::string peer)
    : socket_(std::move(socket)), peer_(std::move(peer)) {
  asio::error_code ec;
  socket_.set_option(asio::ip::tcp::no_delay(true), ec);  // one small message per cycle: no Nagle delay
}

void Session::start(Handlers handlers) {
  handlers_ = std::move(handlers);
  read();
}

void Session::read() {
  auto self = shared_from_this();
  socket_.async_read_some(asio::buffer(read_buffer_),
                          [this, self](const asio::error_code& ec, std::size_t n) {
                            if (!open_) return;
                            if (ec) {
                              if (ec == asio::error::eof || ec == asio::error::connection_reset) {
                                if (decoder_.buffered() > 0) {
                                  fail(CloseReason::PeerClosedMidMessage,
                                       fmt::format("{} bytes of an unfinished frame", decoder_.buffered()));
                                } else {
                                  fail(CloseReason::PeerClosed, "");
                                }
                              } else if (ec != asio::error::operation_aborted) {
                                fail(CloseReason::ReadError, ec.message());
                              }
                              return;
                            }
                            decoder_.feed(read_buffer_.data(), n);
                            for (;;) {
                              const auto status = decoder_.next(payload_);
                              if (status == protocol::FrameDecoder::Status::NeedMore) break;
                              if (status == protocol::FrameDecoder::Status::TooLong) {
                                fail(CloseReason::FrameTooLong,
                                     fmt::format("length prefix {} > {}", decoder_.bad_length().value_or(0),
                                                 protocol::kMaxFrameLength));
                                return;
                              }
                              ++frames_;
                              last_frame_at_ = Clock::now();
                              if (handlers_.frame) handlers_.frame(payload_);
                              if (!open_) return;  // the owner closed it while handling the frame
                            }
                            read();
                          });
}

void Session::send(std::string_view payload) {
  if (!open_) return;
  protocol::append_frame(pending_, payload);
  if (pending_.size() > kMaxPendingOutput) {
    // Closed from the event loop, not here: send() runs inside the simulation's cycle, which must not see
    // its agents disappear under it.
    const std::string detail = fmt::format("{} bytes queued", pending_.size());
    pending_.clear();
    asio::post(socket_.get_executor(),
               [self = shared_from_this(), detail] { self->fail(CloseReason::OutputOverflow, detail); });
    return;
  }
  if (!write_in_flight_) write();
}

void Session::write() {
  if (pending_.empty() || !open_) return;
  writing_.swap(pending_);
  pending_.clear();
  write_in_flight_ = true;
  auto self = shared_from_this();
  asio::async_write(socket_, asio::buffer(writing_), [this, self](const asio::error_code& ec, std::size_t) {
    write_in_flight_ = false;
    if (!open_) return;
    if (ec) {
      if (ec != asio::error::operation_aborted) fail(CloseReason::WriteError, ec.message());
      return;
    }
    writing_.clear();
    write();
  });
}

void Session::fail(CloseReason reason, const std::string& detail) {
  if (!open_) return;
  open_ = false;
  // The owner logs first, then the socket closes: whoever sees the connection end can already read why.
  // A copy: the handler may drop the owner's last reference to this session.
  auto self = shared_from_this();
  auto closed = handlers_.closed;
  if (closed) closed(reason, detail);
  asio::error_code ignored;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
}

void Session::close() {
  if (!open_) return;
  open_ = false;
  asio::error_code ignored;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
}

}  // namespace kicklab::server
