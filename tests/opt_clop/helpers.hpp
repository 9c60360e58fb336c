#pragma once
// Shared by the CLOP tests: a search space equal to the unit cube and seeded outcome draws.
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "opt/clop/clop.hpp"
#include "opt/clop/regression.hpp"
#include "opt/space.hpp"

namespace kicklab::opt::clop::testing {

inline SearchSpace unit_space(std::size_t d, double initial = 0.0) {
  std::vector<Parameter> ps;
  for (std::size_t i = 0; i < d; ++i) ps.push_back({"p" + std::to_string(i), -1.0, 1.0, initial});
  return SearchSpace(ps);
}

inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

inline double gaussian(std::mt19937_64& rng) {
  // Box-Muller from our own uniforms (std::normal_distribution's algorithm is the library's choice).
  const double a = 1.0 - uniform01(rng), b = uniform01(rng);
  return std::sqrt(-2.0 * std::log(a)) * std::cos(2.0 * M_PI * b);
}

inline double win_loss(double strength, std::mt19937_64& rng) {
  return uniform01(rng) < logistic(strength) ? 1.0 : 0.0;
}

// One ask/tell round where every trial's value is f(x, rng).
template <class F>
void round(Optimizer& opt, F&& f, std::mt19937_64& rng) {
  std::vector<Evaluation> evals;
  for (Candidate& c : opt.ask()) {
    Evaluation e;
    for (int t = 0; t < c.trials; ++t) e.outcomes.push_back({f(c.x, rng), true});
    e.candidate = std::move(c);
    evals.push_back(std::move(e));
  }
  opt.tell(evals);
}

}  // namespace kicklab::opt::clop::testing
