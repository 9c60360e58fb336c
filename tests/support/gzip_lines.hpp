#pragma once
// Writes lines to a gzip file, each followed by '\n': a replay file (match/replay_format.hpp) made by hand.
// The test binary must link zlib (kicklab_match does).
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <string>
#include <vector>

namespace kicklab::testing {

inline void write_gzip_lines(const std::filesystem::path& file, const std::vector<std::string>& lines) {
  gzFile gz = gzopen(file.c_str(), "wb");
  ASSERT_NE(gz, nullptr) << file;
  for (const auto& l : lines) {
    gzwrite(gz, l.data(), static_cast<unsigned>(l.size()));
    gzputc(gz, '\n');
  }
  gzclose(gz);
}

}  // namespace kicklab::testing
