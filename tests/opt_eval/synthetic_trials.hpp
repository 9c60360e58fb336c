#pragma once
// Synthetic trials for the evaluator tests (gtest and the MPI test program): a deterministic function of
// (x, seed) with awkward doubles, and fault injection chosen by the trial's seed (the only thing a worker
// knows of which trial it runs): kill the worker, hang it, or throw. A kill or hang happens on the first
// attempt only: the trial that does it first creates a marker file (O_EXCL), so the retry runs normally.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "opt/evaluator.hpp"

namespace kicklab::testing {

struct Faults {
  std::filesystem::path dir;              // markers and the timeline go here
  std::optional<std::uint64_t> kill_seed;  // SIGKILL the worker (first attempt)
  std::optional<std::uint64_t> hang_seed;  // sleep hang_s (first attempt)
  double hang_s = 30.0;
  std::optional<std::uint64_t> throw_seed;  // always throws
  double sleep_s = 0.0;                     // every trial sleeps this long (overlap, stop tests)
  bool timeline = false;                    // every trial writes <dir>/<seed>.time: start end pid (ns)
};

inline bool first_time(const std::filesystem::path& marker) {
  const int fd = ::open(marker.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0600);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

inline std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Values with every bit significant (sin, an exponent from the seed), success false for one seed in four.
inline opt::TrialOutcome synthetic_value(const std::vector<double>& x, std::uint64_t seed) {
  double value = std::sin(static_cast<double>(seed % 100003) * 1e-3);
  for (std::size_t i = 0; i < x.size(); ++i) value += x[i] * x[i] / static_cast<double>(i + 3);
  value *= std::ldexp(1.0, static_cast<int>(seed % 7) - 3);
  return {value, seed % 4 != 0};
}

inline opt::TrialFunction synthetic_trial(Faults faults = {}) {
  return [faults](const std::vector<double>& x, std::uint64_t seed) {
    const std::int64_t start = now_ns();
    if (faults.kill_seed && seed == *faults.kill_seed && first_time(faults.dir / "killed")) std::raise(SIGKILL);
    if (faults.hang_seed && seed == *faults.hang_seed && first_time(faults.dir / "hung"))
      std::this_thread::sleep_for(std::chrono::duration<double>(faults.hang_s));
    if (faults.throw_seed && seed == *faults.throw_seed) throw std::runtime_error("synthetic failure");
    if (faults.sleep_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(faults.sleep_s));
    if (faults.timeline)
      std::ofstream(faults.dir / (std::to_string(seed) + ".time")) << start << ' ' << now_ns() << ' ' << ::getpid();
    return synthetic_value(x, seed);
  };
}

inline std::vector<opt::Candidate> synthetic_candidates(int count, int trials) {
  std::vector<opt::Candidate> candidates;
  for (int c = 0; c < count; ++c)
    candidates.push_back({static_cast<std::uint64_t>(c + 1), {0.1 * c - 0.3, 1.0 / (c + 3.0), -2.5 + c}, trials});
  return candidates;
}

}  // namespace kicklab::testing
