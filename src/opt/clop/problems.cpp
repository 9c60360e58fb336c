#include "opt/clop/problems.hpp"

#include <cmath>

namespace kicklab::opt::clop {

namespace {

double log1d_strength(const std::vector<double>& u) {
  const double v = 2.0 * u[0] + 1.0;
  return 2.0 * std::log(2.0 * v + 2.1) - 2.0 * v - 1.0;
}

// CPRosenbrock's constants: the cube maps to x in [-4, 4], y in [-6, 14], and the strength is scaled so
// that it spans a few logistic units over the region that matters.
constexpr double kRosenbrockXScale = 4.0;
constexpr double kRosenbrockYScale = 10.0;
constexpr double kRosenbrockYOffset = 4.0;
constexpr double kRosenbrockStrengthScale = 0.1;

double rosenbrock_strength(const std::vector<double>& u) {
  const double x = kRosenbrockXScale * u[0];
  const double y = kRosenbrockYScale * u[1] + kRosenbrockYOffset;
  const double f = (1.0 - x) * (1.0 - x) + (y - x * x) * (y - x * x);
  return 1.0 - kRosenbrockStrengthScale * f;
}

}  // namespace

const TestProblem& log1d() {
  static const TestProblem p{"Log1D", 1, &log1d_strength, {-0.525}};
  return p;
}

const TestProblem& rosenbrock() {
  static const TestProblem p{"Rosenbrock",
                             2,
                             &rosenbrock_strength,
                             {1.0 / kRosenbrockXScale, (1.0 - kRosenbrockYOffset) / kRosenbrockYScale}};
  return p;
}

}  // namespace kicklab::opt::clop
