#pragma once
// Reads a recording of the shared fixtures, one message per line.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace kicklab::testing {

inline std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

}  // namespace kicklab::testing
