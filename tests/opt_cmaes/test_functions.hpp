#pragma once
// Test functions (minimized) and a driver that runs kicklab's CmaEs on them through ask/tell, telling -f.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "opt/cmaes/cmaes.hpp"

namespace kicklab::opt::testing {

using Function = std::function<double(const std::vector<double>&)>;

inline double sphere(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return s;
}

// Condition 1e6: axis scales 10^(6 i/(n-1)).
inline double ellipsoid(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) s += std::pow(1e6, static_cast<double>(i) / (n - 1.0)) * x[i] * x[i];
  return s;
}

inline double rosenbrock(const std::vector<double>& x) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i] * x[i] - x[i + 1];
    const double b = x[i] - 1.0;
    s += 100.0 * a * a + b * b;
  }
  return s;
}

inline double rastrigin(const std::vector<double>& x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (double v : x) s += v * v - 10.0 * std::cos(2.0 * std::numbers::pi * v);
  return s;
}

inline SearchSpace box(std::size_t n, double lo, double hi, double start) {
  std::vector<Parameter> p;
  for (std::size_t i = 0; i < n; ++i) p.push_back({"x" + std::to_string(i), lo, hi, start});
  return SearchSpace(p);
}

inline std::vector<Evaluation> evaluate(const std::vector<Candidate>& batch, const Function& f) {
  std::vector<Evaluation> out;
  for (const Candidate& c : batch) {
    Evaluation e;
    e.candidate = c;
    e.outcomes.assign(static_cast<std::size_t>(c.trials), TrialOutcome{-f(c.x), true});
    out.push_back(std::move(e));
  }
  return out;
}

struct RunResult {
  long evaluations_to_target = -1;  // 1-based count of the first candidate with f < target; -1: never
  long evaluations = 0;
  double best_f = std::numeric_limits<double>::infinity();
};

// Runs until f < target (if target > 0), the optimizer is done or max_evaluations candidates.
inline RunResult minimize(CmaEs& es, const Function& f, double target, long max_evaluations) {
  RunResult r;
  while (!es.done() && r.evaluations < max_evaluations) {
    const std::vector<Candidate> batch = es.ask();
    if (batch.empty()) break;
    const std::vector<Evaluation> results = evaluate(batch, f);
    for (const Evaluation& e : results) {
      ++r.evaluations;
      const double v = -e.outcomes.front().value;
      r.best_f = std::min(r.best_f, v);
      if (r.evaluations_to_target < 0 && v < target) r.evaluations_to_target = r.evaluations;
    }
    es.tell(results);
    if (r.evaluations_to_target >= 0) break;
  }
  return r;
}

}  // namespace kicklab::opt::testing
