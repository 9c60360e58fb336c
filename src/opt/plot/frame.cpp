#include "opt/plot/frame.hpp"

#include <cmath>

namespace kicklab::opt {

namespace {

// Aim for about this many intervals between ticks.
constexpr double kTargetIntervals = 6.0;
// Padding of a data range on each side, as a fraction of its span.
constexpr double kPadding = 0.05;

double nice_step(double span) {
  const double raw = span / kTargetIntervals;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  const double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

}  // namespace

Range nice_range(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double pad = std::max(0.5, 0.05 * std::abs(lo));
    lo -= pad;
    hi += pad;
  }
  const double pad = kPadding * (hi - lo);
  return {lo - pad, hi + pad};
}

std::vector<double> nice_ticks(const Range& r) {
  const double step = nice_step(r.hi - r.lo);
  std::vector<double> ticks;
  const long first = std::lround(std::ceil(r.lo / step - 1e-9));
  const long last = std::lround(std::floor(r.hi / step + 1e-9));
  for (long k = first; k <= last; ++k) {
    const double t = static_cast<double>(k) * step;
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

}  // namespace kicklab::opt
