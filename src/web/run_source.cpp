#include "web/run_source.hpp"

#include <charconv>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace kicklab::web {

HistorySlice read_history(const std::filesystem::path& folder, std::uint64_t from) {
  const auto file = folder / kHistoryFile;
  HistorySlice slice;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return slice;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  in.seekg(0, std::ios::end);
  slice.size = static_cast<std::uint64_t>(in.tellg());
  if (from > slice.size) {
    slice.past_end = true;
    return slice;
  }
  in.seekg(static_cast<std::streamoff>(from));
  slice.text.resize(static_cast<std::size_t>(slice.size - from));
  in.read(slice.text.data(), static_cast<std::streamsize>(slice.text.size()));
  slice.text.resize(static_cast<std::size_t>(in.gcount()));
  const auto last = slice.text.rfind('\n');
  slice.text.resize(last == std::string::npos ? 0 : last + 1);
  return slice;
}

std::optional<std::uint64_t> history_offset(std::string_view target) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return 0;
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    const auto amp = query.find('&');
    const auto part = query.substr(0, amp);
    if (part.substr(0, 5) == "from=") {
      const auto digits = part.substr(5);
      std::uint64_t value = 0;
      const auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
      if (digits.empty() || err != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
      return value;
    }
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return 0;
}

}  // namespace kicklab::web
