#include "opt/cmaes/strategy_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "opt/space.hpp"

namespace kicklab::opt {

namespace {

// Hansen's alpha_cov: the scale of both covariance learning rates (tutorial, Table 1).
constexpr double kAlphaCov = 2.0;

}  // namespace

int default_population(int n) {
  if (n < 1) throw OptError("cmaes: dimension must be >= 1");
  return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n))));
}

StrategyParameters hansen_parameters(int n, int lambda) {
  if (n < 1) throw OptError("cmaes: dimension must be >= 1");
  if (lambda < 2) throw OptError("cmaes: population must be >= 2, got " + std::to_string(lambda));
  StrategyParameters p;
  p.n = n;
  p.lambda = lambda;
  p.mu = lambda / 2;
  const double nd = static_cast<double>(n);

  double sum = 0.0;
  for (int i = 1; i <= p.mu; ++i) {
    p.weights.push_back(std::log((lambda + 1.0) / 2.0) - std::log(static_cast<double>(i)));
    sum += p.weights.back();
  }
  double sum_sq = 0.0;
  for (double& w : p.weights) {
    w /= sum;
    sum_sq += w * w;
  }
  p.mueff = 1.0 / sum_sq;  // the weights sum to 1

  p.c_sigma = (p.mueff + 2.0) / (nd + p.mueff + 5.0);
  p.d_sigma = 1.0 + 2.0 * std::max(0.0, std::sqrt((p.mueff - 1.0) / (nd + 1.0)) - 1.0) + p.c_sigma;
  p.c_c = (4.0 + p.mueff / nd) / (nd + 4.0 + 2.0 * p.mueff / nd);
  p.c_1 = kAlphaCov / ((nd + 1.3) * (nd + 1.3) + p.mueff);
  p.c_mu = std::min(1.0 - p.c_1, kAlphaCov * (0.25 + p.mueff + 1.0 / p.mueff - 2.0) /
                                     ((nd + 2.0) * (nd + 2.0) + kAlphaCov * p.mueff / 2.0));
  p.chi_n = std::sqrt(nd) * (1.0 - 1.0 / (4.0 * nd) + 1.0 / (21.0 * nd * nd));
  return p;
}

}  // namespace kicklab::opt
