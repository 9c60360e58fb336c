#include "bench/scenarios/tcp_agent_clients.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "protocol/framing.hpp"
#include "robot/model.hpp"

namespace kicklab::bench {

namespace {

int connect_loopback(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error(fmt::format("socket: {}", std::strerror(errno)));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(fmt::format("connect to 127.0.0.1:{}: {}", port, std::strerror(err)));
  }
  // One small message per cycle and socket: without this, Nagle's algorithm and delayed ACKs add latency.
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

// Writes all of `bytes`; false when the peer is gone.
bool send_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string framed(std::string_view payload) {
  std::string out;
  protocol::append_frame(out, payload);
  return out;
}

}  // namespace

TcpAgentClients::TcpAgentClients(std::uint16_t port, std::vector<server::ScriptedAgentConfig> configs)
    : configs_(std::move(configs)) {
  for (auto& c : configs_) {
    // scripted_reply drives exactly c.effectors: fill in the Nao's, as ScriptedAgent does.
    if (c.effectors.empty()) {
      for (const auto& j : robot::load_nao(c.robot_type).joints) c.effectors.push_back(j.effector);
    }
  }
  try {
    for (const auto& c : configs_) {
      fds_.push_back(connect_loopback(port));
      if (!send_all(fds_.back(), framed(server::scripted_scene(c)))) {
        throw std::runtime_error(fmt::format("sending the scene to 127.0.0.1:{} failed", port));
      }
    }
  } catch (...) {
    for (int fd : fds_) ::close(fd);
    throw;
  }
}

TcpAgentClients::~TcpAgentClients() {
  try {
    stop();
  } catch (const std::exception&) {
    // a failure was already reported by an explicit stop(), or nobody is asking any more
  }
  for (int fd : fds_) ::close(fd);
}

void TcpAgentClients::start() {
  thread_ = std::thread([this] { serve(); });
}

void TcpAgentClients::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  // Wakes the thread's poll(): a shut-down socket reads as end of stream.
  for (int fd : fds_) ::shutdown(fd, SHUT_RDWR);
  thread_.join();
  if (!error_.empty()) throw std::runtime_error(error_);
}

void TcpAgentClients::serve() {
  std::vector<pollfd> polls(fds_.size());
  for (std::size_t k = 0; k < fds_.size(); ++k) polls[k] = pollfd{fds_[k], POLLIN, 0};
  std::vector<protocol::FrameDecoder> decoders(fds_.size());
  std::vector<std::size_t> answered(fds_.size(), 0);
  std::string payload;
  std::string reply;
  std::vector<char> buffer(1 << 16);
  while (!stopping_) {
    const int ready = ::poll(polls.data(), polls.size(), -1);
    if (ready < 0) {
      if (errno == EINTR) continue;
      error_ = fmt::format("poll: {}", std::strerror(errno));
      return;
    }
    for (std::size_t k = 0; k < polls.size(); ++k) {
      if (polls[k].revents == 0) continue;
      const ssize_t n = ::recv(polls[k].fd, buffer.data(), buffer.size(), 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (!stopping_) error_ = fmt::format("agent socket {}: the server closed the connection", k + 1);
        return;
      }
      decoders[k].feed(buffer.data(), static_cast<std::size_t>(n));
      for (;;) {
        const auto status = decoders[k].next(payload);
        if (status == protocol::FrameDecoder::Status::NeedMore) break;
        if (status == protocol::FrameDecoder::Status::TooLong) {
          error_ = fmt::format("agent socket {}: frame length over 1 MiB from the server", k + 1);
          return;
        }
        perceptions_.fetch_add(1, std::memory_order_relaxed);
        reply.clear();
        protocol::append_frame(reply, server::scripted_reply(configs_[k], answered[k]++));
        if (!send_all(polls[k].fd, reply)) {
          if (!stopping_) error_ = fmt::format("agent socket {}: sending failed", k + 1);
          return;
        }
      }
    }
  }
}

}  // namespace kicklab::bench
