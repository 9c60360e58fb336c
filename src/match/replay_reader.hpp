#pragma once
// Reads a replay (replay_format.hpp): a gzip-compressed monitor log, or the same log uncompressed (zlib
// reads both), one message per '\n'-terminated line. Messages come out one at a time so that a full game
// (15000 frames, ~100 MB of text) never sits in memory.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace kicklab::match {

// A replay that cannot be read: the text names the file and, when known, the line.
class ReplayError : public std::runtime_error {
 public:
  ReplayError(const std::filesystem::path& file, std::size_t line, const std::string& what);
  std::size_t line() const { return line_; }  // 1-based; 0 when the fault is not at a line

 private:
  std::size_t line_;
};

class ReplayReader {
 public:
  // Throws ReplayError when the file cannot be opened.
  explicit ReplayReader(const std::filesystem::path& file);
  ~ReplayReader();
  ReplayReader(const ReplayReader&) = delete;
  ReplayReader& operator=(const ReplayReader&) = delete;

  // The next message without its '\n', or nullopt at the clean end of the file. Throws ReplayError on a
  // damaged file (a gzip stream cut short or corrupt, a last line without its '\n').
  std::optional<std::string> next();
  std::size_t line() const { return line_; }  // line number of the message last returned
  const std::filesystem::path& file() const { return file_; }

 private:
  bool fill();  // reads more decompressed bytes; false at the end of the stream

  std::filesystem::path file_;
  void* gz_ = nullptr;  // gzFile (kept out of the header so that users need not include zlib.h)
  std::string buffer_;
  std::size_t start_ = 0;
  std::size_t line_ = 0;
  bool eof_ = false;
};

}  // namespace kicklab::match
