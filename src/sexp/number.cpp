#include "sexp/number.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace kicklab::sexp {

namespace {
std::string_view strip_plus(std::string_view atom) {
  // "+-1" must stay invalid: strip one '+' only when a digit or '.' follows.
  if (atom.size() >= 2 && atom[0] == '+' && atom[1] != '-' && atom[1] != '+') atom.remove_prefix(1);
  return atom;
}
}  // namespace

std::optional<double> to_double(std::string_view atom) {
  atom = strip_plus(atom);
  if (atom.empty()) return std::nullopt;
  // from_chars accepts "nan"/"inf"; a number here must start with a digit, '.', or '-' then digit/'.'.
  const char first = atom[0] == '-' && atom.size() > 1 ? atom[1] : atom[0];
  if (!((first >= '0' && first <= '9') || first == '.')) return std::nullopt;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(atom.data(), atom.data() + atom.size(), value,
                                         std::chars_format::general);
  if (ec != std::errc() || ptr != atom.data() + atom.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int> to_int(std::string_view atom) {
  atom = strip_plus(atom);
  if (atom.empty()) return std::nullopt;
  int value = 0;
  const auto [ptr, ec] = std::from_chars(atom.data(), atom.data() + atom.size(), value, 10);
  if (ec != std::errc() || ptr != atom.data() + atom.size()) return std::nullopt;
  return value;
}

}  // namespace kicklab::sexp
