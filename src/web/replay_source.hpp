#pragma once
// The replay that `kicklab view` serves at /api/replay: read through once at start (so a damaged file is
// reported before anyone opens the page, naming file and line), then streamed again from the file for every
// request in pieces, so that a full game (~100 MB of text) never sits in memory.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "match/replay_reader.hpp"

namespace kicklab::web {

struct ReplayCheck {
  std::size_t messages = 0;
  std::uint64_t bytes = 0;  // the text served: every message with its '\n'
};

// Reads the whole replay; throws match::ReplayError (file and line) when it is damaged.
ReplayCheck check_replay(const std::filesystem::path& file);

// One pass over a checked replay, in pieces of about `piece_bytes` of '\n'-terminated messages.
class ReplayPieces {
 public:
  ReplayPieces(const std::filesystem::path& file, std::size_t piece_bytes);
  // The next piece, or nullopt at the end. Throws match::ReplayError (the file changed since the check).
  std::optional<std::string> next();

 private:
  std::unique_ptr<match::ReplayReader> reader_;
  std::size_t piece_bytes_;
  bool done_ = false;
};

}  // namespace kicklab::web
