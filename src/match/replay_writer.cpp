#include "match/replay_writer.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <cerrno>
#include <climits>
#include <cstring>

namespace kicklab::match {

namespace {
gzFile gz(void* f) { return static_cast<gzFile>(f); }
}  // namespace

ReplayWriter::ReplayWriter(const std::filesystem::path& path, int level) : path_(path) {
  if (level < 1 || level > 9)
    throw ReplayWriteError(fmt::format("replay {}: gzip level {} is not 1..9", path.string(), level));
  const std::string mode = fmt::format("wb{}", level);
  errno = 0;
  file_ = gzopen(path.c_str(), mode.c_str());
  if (file_ == nullptr) {
    throw ReplayWriteError(fmt::format("replay {}: cannot create ({})", path.string(),
                                       errno != 0 ? std::strerror(errno) : "out of memory"));
  }
  gzbuffer(gz(file_), 1u << 18);  // fewer, larger writes
}

ReplayWriter::~ReplayWriter() {
  if (file_ != nullptr) gzclose(gz(file_));
}

void ReplayWriter::write(std::string_view message) {
  if (file_ == nullptr || failed_) return;
  ++messages_;
  bytes_in_ += message.size() + 1;
  if (message.size() > static_cast<std::size_t>(INT_MAX) ||
      (!message.empty() && gzwrite(gz(file_), message.data(), static_cast<unsigned>(message.size())) == 0) ||
      gzputc(gz(file_), '\n') == -1) {
    failed_ = true;
  }
}

void ReplayWriter::close() {
  if (file_ == nullptr) return;
  int err = 0;
  const char* what = gzerror(gz(file_), &err);
  const std::string detail = failed_ ? std::string(what) : std::string();
  const int rc = gzclose(gz(file_));
  file_ = nullptr;
  if (failed_ || rc != Z_OK) {
    throw ReplayWriteError(fmt::format("replay {}: write failed ({})", path_.string(),
                                       !detail.empty() ? detail : fmt::format("gzclose {}", rc)));
  }
}

}  // namespace kicklab::match
