#include "protocol/framing.hpp"

#include <cstring>

namespace kicklab::protocol {

void append_frame(std::string& out, std::string_view payload) {
  const auto n = static_cast<std::uint32_t>(payload.size());
  const char prefix[4] = {static_cast<char>((n >> 24) & 0xFF), static_cast<char>((n >> 16) & 0xFF),
                          static_cast<char>((n >> 8) & 0xFF), static_cast<char>(n & 0xFF)};
  out.append(prefix, 4);
  out.append(payload);
}

std::uint32_t read_length_prefix(const unsigned char* four_bytes) {
  return (static_cast<std::uint32_t>(four_bytes[0]) << 24) |
         (static_cast<std::uint32_t>(four_bytes[1]) << 16) |
         (static_cast<std::uint32_t>(four_bytes[2]) << 8) | static_cast<std::uint32_t>(four_bytes[3]);
}

void FrameDecoder::feed(const char* data, std::size_t size) {
  if (bad_length_) return;  // the stream is dead: keep nothing
  // Compact before growing so a long-lived connection does not keep consumed bytes around.
  if (start_ > 0 && (start_ == buffer_.size() || start_ >= 4096)) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
  buffer_.append(data, size);
}

FrameDecoder::Status FrameDecoder::next(std::string& payload) {
  if (bad_length_) return Status::TooLong;
  const std::size_t avail = buffer_.size() - start_;
  if (avail < 4) return Status::NeedMore;
  const auto* p = reinterpret_cast<const unsigned char*>(buffer_.data() + start_);
  const std::uint32_t n = read_length_prefix(p);
  if (n > kMaxFrameLength) {
    bad_length_ = n;
    buffer_.clear();
    start_ = 0;
    return Status::TooLong;
  }
  if (avail - 4 < n) return Status::NeedMore;
  payload.assign(buffer_.data() + start_ + 4, n);
  start_ += 4 + static_cast<std::size_t>(n);
  if (start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  }
  return Status::Frame;
}

}  // namespace kicklab::protocol
