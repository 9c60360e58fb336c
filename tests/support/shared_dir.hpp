#pragma once
// Where tests find the reference material outside the repository (../shared by default, set by the CMake
// cache variable KICKLAB_SHARED_DIR), and the repository's own folders.
#include <filesystem>
#include <optional>

#include <gtest/gtest.h>

namespace kicklab::testing {

// The shared folder (with spec/, fixtures/, papers/), or nullopt when it is absent.
std::optional<std::filesystem::path> shared_dir();
// Path of a file under the shared folder, or nullopt when the shared folder or the file is absent.
std::optional<std::filesystem::path> shared_file(const std::filesystem::path& relative);
std::filesystem::path source_dir();  // the repository root
std::filesystem::path binary_dir();  // the CMake build folder (holds the kicklab binary)

}  // namespace kicklab::testing

// Skips the current test, with a message, when a file of the shared folder is missing; otherwise declares
// `var` as its std::filesystem::path.
#define KICKLAB_SHARED_FILE_OR_SKIP(var, relative)                                                   \
  const auto var##_opt = ::kicklab::testing::shared_file(relative);                                  \
  if (!var##_opt) {                                                                                  \
    GTEST_SKIP() << "shared reference file '" << (relative) << "' not found (KICKLAB_SHARED_DIR); " \
                 << "skipping";                                                                      \
  }                                                                                                  \
  const std::filesystem::path var = *var##_opt
