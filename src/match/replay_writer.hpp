#pragma once
// Writes a replay (replay_format.hpp): each monitor message plus '\n' into a gzip stream. zlib's gzip
// header carries no time stamp (mtime 0), so the bytes depend only on the messages. Level 1 is the default:
// on 30 s of a stand-vs-wiggle game (62 MB of monitor text, every robot moving) level 1 took 0.74 s for
// 20.7 MB, level 6 3.4 s for 17.7 MB (level 9: 9.7 s, 17.4 MB); a whole game is ten times that, and the
// writer must not eat the time budget of a fast game.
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
  void close();  // flushes; throws ReplayWriteError when the file could not be written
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
