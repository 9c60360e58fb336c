#include "shared_dir.hpp"

#include <cstdlib>

namespace kicklab::testing {

std::optional<std::filesystem::path> shared_dir() {
  // An environment variable wins, so a test binary can be pointed elsewhere without reconfiguring.
  const char* env = std::getenv("KICKLAB_SHARED_DIR");
  std::filesystem::path dir = env != nullptr ? std::filesystem::path(env) : std::filesystem::path(KICKLAB_SHARED_DIR);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

std::optional<std::filesystem::path> shared_file(const std::filesystem::path& relative) {
  auto dir = shared_dir();
  if (!dir) return std::nullopt;
  auto path = *dir / relative;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  return path;
}

std::filesystem::path source_dir() { return KICKLAB_SOURCE_DIR; }
std::filesystem::path binary_dir() { return KICKLAB_BINARY_DIR; }

}  // namespace kicklab::testing
