#include "sexp/number.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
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
  const auto [ptr, ec] =
      std::from_chars(atom.data(), atom.data() + atom.size(), value, std::chars_format::general);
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

void append_fixed2(std::string& out, double value) {
  const bool negative = std::signbit(value);
  const double a = std::fabs(value);
  if (!(a < 1e13)) {  // huge, inf or nan: rare, leave it to printf itself
    char buf[400];
    const int n = std::snprintf(buf, sizeof buf, "%.2f", value);
    out.append(buf, static_cast<std::size_t>(n > 0 ? n : 0));
    return;
  }
  // n = 100 * a rounded half to even, computed exactly: q is 100a rounded to a double, err the exact
  // rounding error (fma), so 100a = q + err. The nearest integer is n0 or n0 + 1 (100a < 2^50 keeps q within
  // 1/16 of 100a), decided by the sign of 100a - (n0 + 0.5) = (q - (n0 + 0.5)) + err, where the first
  // difference is exact (Sterbenz) and the sign of a rounded sum is the sign of the exact sum.
  const double q = a * 100.0;
  std::uint64_t n = 0;
  if (q >= 0.25) {
    const double n0 = std::floor(q);
    const double err = std::fma(a, 100.0, -q);
    const double d = (q - (n0 + 0.5)) + err;
    n = static_cast<std::uint64_t>(n0);
    if (d > 0.0 || (d == 0.0 && (n & 1u))) ++n;
  }
  char buf[32];
  char* end = buf + sizeof buf;
  char* p = end;
  std::uint64_t frac = n % 100;
  std::uint64_t whole = n / 100;
  *--p = static_cast<char>('0' + frac % 10);
  *--p = static_cast<char>('0' + frac / 10);
  *--p = '.';
  do {
    *--p = static_cast<char>('0' + whole % 10);
    whole /= 10;
  } while (whole != 0);
  if (negative) *--p = '-';
  out.append(p, static_cast<std::size_t>(end - p));
}

}  // namespace kicklab::sexp
