#pragma once
// Writes a replay (replay_format.hpp): each monitor message plus '\n' into a gzip stream. zlib's gzip
// header carries no time stamp (mtime 0), so the bytes depend only on the messages. Level 1 is the default:
// on a full game's stream it is several times faster than level 6 for a file about 1.4 times larger.
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace kicklab::match {

class ReplayWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ReplayWriter {
 public:
  // Creates (truncates) the file; its parent folder must exist. Throws ReplayWriteError naming the path.
  explicit ReplayWriter(const std::filesystem::path& path, int level = 1);
  ~ReplayWriter();  // closes (errors are lost: call close() to see them)
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;

  void write(std::string_view message);  // one monitor message, without its length prefix
  void close();                          // flushes; throws ReplayWriteError when the file could not be written
  std::size_t messages() const { return messages_; }
  std::size_t bytes_in() const { return bytes_in_; }  // uncompressed, with the newlines

 private:
  std::filesystem::path path_;
  void* file_ = nullptr;  // gzFile (zlib.h stays out of the header)
  std::size_t messages_ = 0;
  std::size_t bytes_in_ = 0;
  bool failed_ = false;
};

}  // namespace kicklab::match
