// Coulom's test problems: the regret of CLOP's estimate falls with the number of samples.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "helpers.hpp"
#include "opt/clop/problems.hpp"

using namespace kicklab::opt;
using namespace kicklab::opt::clop::testing;

namespace {

struct Regrets {
  std::vector<double> sample_mean;     // CMESampleMean (the default estimator)
  std::vector<double> regression_max;  // CMERegressionMAPMax (the sample mean where it is not valid)
};

// Mean over `seeds` runs of problem.regret(estimate) after each of `checkpoints` samples (one trial per
// candidate, win/loss outcomes, CLOP's defaults).
Regrets mean_regret(const clop::TestProblem& problem, const std::vector<int>& checkpoints, int seeds) {
  Regrets r{std::vector<double>(checkpoints.size(), 0.0), std::vector<double>(checkpoints.size(), 0.0)};
  for (int seed = 0; seed < seeds; ++seed) {
    Clop clop(unit_space(problem.dimensions), ClopSettings{}, 1, 1000 + static_cast<std::uint64_t>(seed));
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    auto f = [&](const std::vector<double>& x, std::mt19937_64& g) { return win_loss(problem.strength(x), g); };
    int n = 0;
    for (std::size_t c = 0; c < checkpoints.size(); ++c) {
      while (n < checkpoints[c]) {
        round(clop, f, rng);
        ++n;
      }
      r.sample_mean[c] += problem.regret(clop.sample_mean_unit()) / seeds;
      r.regression_max[c] += problem.regret(clop.regression_max_unit().value_or(clop.sample_mean_unit())) / seeds;
    }
  }
  return r;
}

}  // namespace

// Measured (10 seeds, these exact seeds): sample mean 0.115 / 0.025 / 0.0078 at N = 100 / 1000 / 3000;
// over 30 seeds the N = 3000 mean is 0.010 with a per-run spread of 0.016 (so 0.005 for a mean of 10,
// the estimates sit mostly right of -0.525: Log1D is steeper on the left and the weighted mean of the
// confident region leans away from it). The threshold 0.02 is ~2.5 standard errors above the 30-seed
// mean and below the N = 1000 level, so it needs the gain of the last 2000 samples; sampling without
// localization (uniform, mean 0) would leave a regret of 0.66.
TEST(ClopProblems, Log1DRegretFallsWithSamples) {
  const std::vector<int> n = {100, 1000, 3000};
  const Regrets r = mean_regret(clop::log1d(), n, 10);
  std::printf("[clop Log1D, 10 seeds] mean regret, sample mean: N=100 %.5f  N=1000 %.5f  N=3000 %.5f\n",
              r.sample_mean[0], r.sample_mean[1], r.sample_mean[2]);
  std::printf("[clop Log1D, 10 seeds] mean regret, regression max: N=100 %.5f  N=1000 %.5f  N=3000 %.5f\n",
              r.regression_max[0], r.regression_max[1], r.regression_max[2]);
  EXPECT_LT(r.sample_mean[1], r.sample_mean[0]);
  EXPECT_LT(r.sample_mean[2], r.sample_mean[1]);
  EXPECT_LT(r.sample_mean[2], 0.02);
  // The regression maximum (measured 0.101 / 0.023 / 0.0055) falls too.
  EXPECT_LT(r.regression_max[1], r.regression_max[0]);
  EXPECT_LT(r.regression_max[2], r.regression_max[1]);
}

// Real outcomes: value = -rosenbrock(x, y) + gaussian noise on x in [-4, 4], y in [-6, 14] (CPRosenbrock's
// box) and noise of standard deviation 10 (about Coulom's logistic noise: his strength is 1 - f/10 with
// logistic noise of sd 1.8); the estimate approaches the optimum (1, 1). Measured (5 seeds): sample mean
// 3.12 / 0.54 / 0.28 at N = 100 / 1000 / 3000, regression max 3.75 / 1.05 / 0.28; the start (-2, 8) is 7.6
// away. The threshold 0.6 at N = 3000 is about twice the measured distance.
TEST(ClopProblems, NoisyRosenbrockRealEstimateApproachesOptimum) {
  const SearchSpace space({{"x", -4.0, 4.0, -2.0}, {"y", -6.0, 14.0, 8.0}});
  ClopSettings s;
  s.outcome = ClopSettings::Outcome::Real;
  const std::vector<int> n = {100, 1000, 3000};
  std::vector<double> dist(n.size(), 0.0), dist_max(n.size(), 0.0);
  constexpr int kSeeds = 5;
  constexpr double kNoise = 10.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    Clop clop(space, s, 1, 77 + static_cast<std::uint64_t>(seed));
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed) + 500);
    auto f = [&](const std::vector<double>& p, std::mt19937_64& g) {
      const double x = p[0], y = p[1];
      return -((1.0 - x) * (1.0 - x) + (y - x * x) * (y - x * x)) + kNoise * gaussian(g);
    };
    int k = 0;
    for (std::size_t c = 0; c < n.size(); ++c) {
      while (k < n[c]) {
        round(clop, f, rng);
        ++k;
      }
      const std::vector<double> b = clop.best();
      const std::vector<double> m = space.from_unit(clop.regression_max_unit().value_or(clop.sample_mean_unit()));
      dist[c] += std::hypot(b[0] - 1.0, b[1] - 1.0) / kSeeds;
      dist_max[c] += std::hypot(m[0] - 1.0, m[1] - 1.0) / kSeeds;
    }
  }
  std::printf("[clop Rosenbrock real, %d seeds, noise %.0f] mean distance to (1,1) N=100: %.3f  N=1000: %.3f  N=3000: %.3f\n",
              kSeeds, kNoise, dist[0], dist[1], dist[2]);
  std::printf("[clop Rosenbrock real] regression max: N=100: %.3f  N=1000: %.3f  N=3000: %.3f\n", dist_max[0],
              dist_max[1], dist_max[2]);
  EXPECT_LT(dist[1], dist[0]);
  EXPECT_LT(dist[2], dist[1]);
  EXPECT_LT(dist[2], 0.6);
  EXPECT_LT(dist_max[2], dist_max[1]);
}
