#include "opt/eval/frame_io.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace kicklab::opt::frame {

namespace {

constexpr std::size_t header_bytes = sizeof(std::uint32_t);

bool send_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t sent = ::send(fd, data, size, MSG_NOSIGNAL);
    if (sent < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += sent;
    size -= static_cast<std::size_t>(sent);
  }
  return true;
}

bool read_all(int fd, char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t got = ::read(fd, data, size);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    data += got;
    size -= static_cast<std::size_t>(got);
  }
  return true;
}

}  // namespace

bool send_frame(int fd, const std::string& message) {
  const auto size = static_cast<std::uint32_t>(message.size());
  std::string bytes(header_bytes, '\0');
  std::memcpy(bytes.data(), &size, header_bytes);
  bytes += message;
  return send_all(fd, bytes.data(), bytes.size());
}

std::optional<std::string> read_frame(int fd) {
  std::uint32_t size = 0;
  if (!read_all(fd, reinterpret_cast<char*>(&size), header_bytes)) return std::nullopt;
  std::string message(size, '\0');
  if (!read_all(fd, message.data(), size)) return std::nullopt;
  return message;
}

void split_frames(std::string& inbox, std::vector<std::string>& frames) {
  std::size_t at = 0;
  while (inbox.size() - at >= header_bytes) {
    std::uint32_t size = 0;
    std::memcpy(&size, inbox.data() + at, header_bytes);
    if (inbox.size() - at - header_bytes < size) break;
    frames.push_back(inbox.substr(at + header_bytes, size));
    at += header_bytes + size;
  }
  inbox.erase(0, at);
}

}  // namespace kicklab::opt::frame
