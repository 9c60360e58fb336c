#include "match/replay_reader.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstring>

namespace kicklab::match {

namespace {

std::string where(const std::filesystem::path& file, std::size_t line) {
  return line > 0 ? file.string() + ":" + std::to_string(line) : file.string();
}

constexpr std::size_t kChunk = 1u << 16;

}  // namespace

ReplayError::ReplayError(const std::filesystem::path& file, std::size_t line, const std::string& what)
    : std::runtime_error("replay " + where(file, line) + ": " + what), line_(line) {}

ReplayReader::ReplayReader(const std::filesystem::path& file) : file_(file) {
  gzFile gz = gzopen(file.c_str(), "rb");
  if (gz == nullptr) {
    throw ReplayError(file, 0, std::string("cannot open: ") + std::strerror(errno != 0 ? errno : ENOENT));
  }
  gzbuffer(gz, kChunk);
  gz_ = gz;
}

ReplayReader::~ReplayReader() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

bool ReplayReader::fill() {
  if (eof_) return false;
  if (start_ > 0) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
  const std::size_t old = buffer_.size();
  buffer_.resize(old + kChunk);
  auto gz = static_cast<gzFile>(gz_);
  const int n = gzread(gz, buffer_.data() + old, static_cast<unsigned>(kChunk));
  if (n < 0) {
    int code = 0;
    const char* msg = gzerror(gz, &code);
    buffer_.resize(old);
    // The line that was being read when the stream broke.
    throw ReplayError(
        file_, line_ + 1,
        std::string("damaged gzip stream (") + (msg != nullptr ? msg : "?") + "); the file may be truncated");
  }
  buffer_.resize(old + static_cast<std::size_t>(n));
  if (n == 0) {
    eof_ = true;
    return false;
  }
  return true;
}

std::optional<std::string> ReplayReader::next() {
  std::size_t searched = start_;
  for (;;) {
    const std::size_t nl = buffer_.find('\n', searched);
    if (nl != std::string::npos) {
      std::string message = buffer_.substr(start_, nl - start_);
      start_ = nl + 1;
      ++line_;
      return message;
    }
    searched = buffer_.size() - start_;  // offset relative to start_ after fill() compacts
    if (!fill()) {
      if (start_ < buffer_.size()) {
        throw ReplayError(file_, line_ + 1, "last line has no '\\n' (the file is truncated)");
      }
      return std::nullopt;
    }
    searched += start_;
  }
}

}  // namespace kicklab::match
