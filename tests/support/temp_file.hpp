#pragma once
// A file with the given text in the test's temporary folder, removed when the object goes: for tests of
// loaders that must name the file and key of a bad input.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace kicklab::testing {

// A path in the test's temporary folder that no other test process uses: ctest runs every test case as its
// own process, in parallel, all with the same TempDir().
inline std::filesystem::path unique_temp_path(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / (std::to_string(::getpid()) + "-" + name);
}

class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(unique_temp_path(name)) {
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace kicklab::testing
