#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>

namespace kicklab::protocol {

// A message that cannot be understood: `offset` is the byte in the message where the fault was found.
class ParseError : public std::runtime_error {
 public:
  ParseError(std::size_t offset, const std::string& what)
      : std::runtime_error("at byte " + std::to_string(offset) + ": " + what), offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

}  // namespace kicklab::protocol
