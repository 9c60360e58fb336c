#include "web/replay_source.hpp"

namespace kicklab::web {

ReplayCheck check_replay(const std::filesystem::path& file) {
  match::ReplayReader reader(file);
  ReplayCheck check;
  while (const auto message = reader.next()) {
    ++check.messages;
    check.bytes += message->size() + 1;
  }
  return check;
}

ReplayPieces::ReplayPieces(const std::filesystem::path& file, std::size_t piece_bytes)
    : reader_(std::make_unique<match::ReplayReader>(file)), piece_bytes_(piece_bytes) {}

std::optional<std::string> ReplayPieces::next() {
  if (done_) return std::nullopt;
  std::string piece;
  while (piece.size() < piece_bytes_) {
    const auto message = reader_->next();
    if (!message) {
      done_ = true;
      break;
    }
    piece += *message;
    piece += '\n';
  }
  if (piece.empty()) return std::nullopt;
  return piece;
}

}  // namespace kicklab::web
