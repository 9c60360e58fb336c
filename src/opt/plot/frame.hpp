#pragma once
// The data-to-pixel mapping of one plot: a data range per axis, padded by 5% on each side (so no dot sits
// on the frame), with ticks at "nice" values (1, 2, 5 times a power of ten) inside it, mapped to the
// image minus margins for the tick labels and axis titles.
#include <vector>

namespace kicklab::opt {

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

// [lo, hi] padded by 5% of its span on each side (a single value gets a range around it).
Range nice_range(double lo, double hi);
// The nice tick values inside a range (about five to ten of them).
std::vector<double> nice_ticks(const Range& r);

struct Frame {
  int width = 0;
  int height = 0;
  // Margins in pixels: left and bottom hold the tick labels and axis titles, top the plot title.
  double left = 80.0;
  double right = 24.0;
  double top = 36.0;
  double bottom = 56.0;
  Range x;
  Range y;
  double px(double vx) const { return left + (vx - x.lo) / (x.hi - x.lo) * (width - left - right); }
  double py(double vy) const { return height - bottom - (vy - y.lo) / (y.hi - y.lo) * (height - top - bottom); }
};

}  // namespace kicklab::opt
