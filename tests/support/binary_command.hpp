#pragma once
// For tests that drive the kicklab binary through a shell: a path quoted for /bin/sh, the binary's quoted
// path, mpiexec (KICKLAB_MPIEXEC, set by the test target that runs under mpirun), a JSON file read back.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "shared_dir.hpp"

namespace kicklab::testing {

// In single quotes (the temporary and build paths tests use hold none).
inline std::string quoted(const std::string& s) { return "'" + s + "'"; }
inline std::string kicklab_binary() { return quoted((binary_dir() / "kicklab").string()); }

// mpiexec's path, or "" when the target was built without it.
inline std::string mpiexec() {
#ifdef KICKLAB_MPIEXEC
  return KICKLAB_MPIEXEC;
#else
  return "";
#endif
}

inline nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

}  // namespace kicklab::testing
