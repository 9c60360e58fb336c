#pragma once
// An optimization run's folder as `kicklab view RUN_FOLDER` serves it: GET /api/history?from=BYTES gives
// what history.jsonl (one JSON object per evaluation, appended while the run goes on) holds past byte
// BYTES. Only whole lines are given (up to the last '\n'), so a line the optimizer is half-way through
// writing comes with the next poll, and the page's next offset is simply from + the body's length.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace kicklab::web {

inline constexpr const char* kHistoryFile = "history.jsonl";

struct HistorySlice {
  std::string text;        // the whole lines appended past `from` (empty when nothing new)
  std::uint64_t size = 0;  // the file's size now (0 while the run has not written it yet)
  bool past_end = false;   // from > size: the file was replaced or truncated; the page should restart at 0
};

// Reads history.jsonl of `folder` from byte `from`. A missing file is an empty history (a run that has not
// started its first evaluation). Throws std::runtime_error naming the file when it cannot be read.
HistorySlice read_history(const std::filesystem::path& folder, std::uint64_t from);

// The `from` of a request target's query ("/api/history?from=120" -> 120; no from -> 0); nullopt when it
// is not a non-negative integer.
std::optional<std::uint64_t> history_offset(std::string_view target);

}  // namespace kicklab::web
