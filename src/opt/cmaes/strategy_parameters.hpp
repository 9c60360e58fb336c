#pragma once
// CMA-ES strategy parameters: Hansen's defaults ("The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772,
// 2016, Table 1) for positive recombination weights only (no active CMA). c_mu is the 2016 form with the
// +1/4 term and the min(1 - c_1, .) cap; pagmo 2.18 and libcmaes use the older form without the +1/4
// (0.02015 instead of 0.02355 for n = 10), which learns the covariance slightly more slowly.
#include <vector>

namespace kicklab::opt {

struct StrategyParameters {
  int n = 0;        // dimension
  int lambda = 0;   // population size
  int mu = 0;       // parents: floor(lambda / 2)
  std::vector<double> weights;  // mu positive weights, ln((lambda+1)/2) - ln i, normalized to sum 1
  double mueff = 0.0;           // variance-effective selection mass (sum w)^2 / sum w^2
  double c_sigma = 0.0;         // step-size path learning rate
  double d_sigma = 0.0;         // step-size damping
  double c_c = 0.0;             // covariance path learning rate
  double c_1 = 0.0;             // rank-one learning rate
  double c_mu = 0.0;            // rank-mu learning rate
  double chi_n = 0.0;           // E||N(0, I)||, approximated as sqrt(n) (1 - 1/(4n) + 1/(21 n^2))
};

// Hansen's default population size 4 + floor(3 ln n).
int default_population(int n);

// The defaults for dimension n and population lambda (>= 2); throws OptError otherwise.
StrategyParameters hansen_parameters(int n, int lambda);

}  // namespace kicklab::opt
