#pragma once
// Coulom's artificial test problems (CLOP 0.0.9, src/artificial/), reusable by tests and benchmarks. A
// problem is a strength function on the unit cube [-1, 1]^d: with win/loss outcomes a trial at u is a win
// with probability s(strength(u)) (logistic), with real outcomes its value is strength(u) plus noise.
// regret(u) = strength(optimum) - strength(u) >= 0.
#include <cstddef>
#include <string>
#include <vector>

namespace kicklab::opt::clop {

struct TestProblem {
  std::string name;
  std::size_t dimensions = 1;
  double (*strength)(const std::vector<double>& u) = nullptr;
  std::vector<double> optimum;  // in the unit cube

  double regret(const std::vector<double>& u) const { return strength(optimum) - strength(u); }
};

// Log1D: strength 2 ln(2v + 2.1) - 2v - 1 with v = 2u + 1; optimum u = -0.525 (v = -0.05).
const TestProblem& log1d();
// Rosenbrock (CPRosenbrock): x = 4 u0, y = 10 u1 + 4, strength 1 - 0.1 ((1 - x)^2 + (y - x^2)^2);
// optimum x = y = 1, i.e. u = (0.25, -0.3).
const TestProblem& rosenbrock();

}  // namespace kicklab::opt::clop
