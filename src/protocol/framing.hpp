#pragma once
// rcssserver3d's framing on both ports: a 4-byte unsigned big-endian payload length, then the payload.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace kicklab::protocol {

inline constexpr std::size_t kMaxFrameLength = 1u << 20;  // 1 MiB: longer prefixes are a fault

void append_frame(std::string& out, std::string_view payload);
std::uint32_t read_length_prefix(const unsigned char* four_bytes);

// Incremental decoder for a byte stream: feed bytes, take complete frames.
class FrameDecoder {
 public:
  enum class Status { Frame, NeedMore, TooLong };
  void feed(const char* data, std::size_t size);
  // Takes the next frame into `payload` if complete. TooLong when a prefix exceeds kMaxFrameLength (the
  // stream cannot be resynchronised after that: the connection should be dropped).
  Status next(std::string& payload);
  std::size_t buffered() const { return buffer_.size() - start_; }
  std::optional<std::uint32_t> bad_length() const { return bad_length_; }

 private:
  std::string buffer_;
  std::size_t start_ = 0;
  std::optional<std::uint32_t> bad_length_;
};

}  // namespace kicklab::protocol
