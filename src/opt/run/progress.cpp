#include "opt/run/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace kicklab::opt {

namespace {

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

}  // namespace

std::string progress_line(const ProgressState& s) {
  const double rate = s.session_s > 0.0 ? static_cast<double>(s.session_evaluations) / s.session_s : 0.0;
  // The ETA is the nearer of the two limits: evaluations left at the current rate, and budget left.
  double eta = std::numeric_limits<double>::infinity();
  if (s.max_evaluations > 0 && rate > 0.0) {
    eta = static_cast<double>(std::max(0L, s.max_evaluations - s.evaluations)) / rate;
  }
  if (s.budget_s > 0.0) eta = std::min(eta, std::max(0.0, s.budget_s - s.elapsed_s));
  std::string line = s.label.empty() ? std::string() : s.label + "  ";
  line += s.max_evaluations > 0 ? fmt::format("eval {}/{}", s.evaluations, s.max_evaluations)
                                           : fmt::format("eval {}", s.evaluations);
  line += fmt::format("  {:.2f}/s", rate);
  if (std::isfinite(eta)) line += "  ETA " + duration(eta);
  line += "  elapsed " + duration(s.elapsed_s);
  if (s.has_best) line += fmt::format("  best {:.6g}", s.best_fitness);
  return line;
}

ProgressLine::ProgressLine(bool wanted) : active_(wanted && ::isatty(STDERR_FILENO) != 0) {}

void ProgressLine::update(const ProgressState& s) {
  if (!active_) return;
  // \33[K clears what a longer previous line left to the right.
  std::fprintf(stderr, "\r%s\33[K", progress_line(s).c_str());
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::finish() {
  if (!shown_) return;
  std::fputc('\n', stderr);
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace kicklab::opt
