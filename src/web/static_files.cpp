#include "web/static_files.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <system_error>
#include <utility>

namespace kicklab::web {

namespace fs = std::filesystem;

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// True when `inner` is `outer` or lies below it (both already canonical).
bool is_within(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin();
  auto i = inner.begin();
  for (; o != outer.end(); ++o, ++i) {
    if (i == inner.end() || *o != *i) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> decode_target_path(std::string_view target) {
  const auto end = target.find_first_of("?#");
  const std::string_view path = target.substr(0, end);
  std::string out;
  out.reserve(path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (path[k] != '%') {
      out.push_back(path[k]);
      continue;
    }
    if (k + 2 >= path.size()) return std::nullopt;  // a '%' without its two hex digits
    const int hi = hex_value(path[k + 1]);
    const int lo = hex_value(path[k + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out.push_back(static_cast<char>(hi * 16 + lo));
    k += 2;
  }
  return out;
}

std::optional<fs::path> resolve_static_path(const fs::path& root, std::string_view target) {
  const auto decoded = decode_target_path(target);
  if (!decoded || decoded->empty() || decoded->front() != '/') return std::nullopt;
  if (decoded->find('\\') != std::string::npos || decoded->find('\0') != std::string::npos)
    return std::nullopt;
  fs::path relative;
  std::size_t start = 1;
  while (start <= decoded->size()) {
    const auto slash = std::min(decoded->find('/', start), decoded->size());
    const std::string segment = decoded->substr(start, slash - start);
    start = slash + 1;
    if (segment.empty() || segment == ".") continue;
    if (segment == "..") return std::nullopt;
    relative /= segment;
  }
  fs::path file = root / relative;
  std::error_code ec;
  if (relative.empty() || fs::is_directory(file, ec)) file /= "index.html";
  // A symbolic link inside the folder must not lead out of it.
  const fs::path canonical_root = fs::weakly_canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path canonical_file = fs::weakly_canonical(file, ec);
  if (ec || !is_within(canonical_root, canonical_file)) return std::nullopt;
  return file;
}

std::string content_type_for(const fs::path& file) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 14> types{{
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".woff2", "font/woff2"},
      {".wasm", "application/wasm"},
  }};
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const auto& [e, type] : types) {
    if (e == ext) return std::string(type);
  }
  return "application/octet-stream";
}

}  // namespace kicklab::web
