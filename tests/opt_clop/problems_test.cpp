// Coulom's test problems: the regret of CLOP's estimate falls with the number of samples.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "helpers.hpp"
#include "opt/clop/problems.hpp"

using namespace kicklab::opt;
using namespace kicklab::opt::clop::testing;

namespace {

// Mean over `seeds` runs of problem.regret(estimate) after each of `checkpoints` samples (one trial per
// candidate, win/loss outcomes, CLOP's defaults).
std::vector<double> mean_regret(const clop::TestProblem& problem, const std::vector<int>& checkpoints, int seeds) {
  std::vector<double> sum(checkpoints.size(), 0.0);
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
      sum[c] += problem.regret(clop.best_unit());
    }
  }
  for (double& s : sum) s /= seeds;
  return sum;
}

}  // namespace

TEST(ClopProblems, Log1DRegretFallsWithSamples) {
  const std::vector<int> n = {100, 1000, 3000};
  const std::vector<double> r = mean_regret(clop::log1d(), n, 10);
  std::printf("[clop Log1D, 10 seeds] mean regret N=100: %.5f  N=1000: %.5f  N=3000: %.5f\n", r[0], r[1], r[2]);
  EXPECT_LT(r[1], r[0]);
  EXPECT_LT(r[2], r[1]);
  EXPECT_LT(r[2], 1.0);
}

// Real outcomes: value = -rosenbrock(x, y) + gaussian noise on x in [-4, 4], y in [-6, 14] (CPRosenbrock's
// box); the estimate approaches the optimum (1, 1).
TEST(ClopProblems, NoisyRosenbrockRealEstimateApproachesOptimum) {
  const SearchSpace space({{"x", -4.0, 4.0, -2.0}, {"y", -6.0, 14.0, 8.0}});
  ClopSettings s;
  s.outcome = ClopSettings::Outcome::Real;
  const std::vector<int> n = {100, 1000, 3000};
  std::vector<double> dist(n.size(), 0.0);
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
      dist[c] += std::hypot(b[0] - 1.0, b[1] - 1.0) / kSeeds;
    }
  }
  std::printf("[clop Rosenbrock real, %d seeds, noise %.0f] mean distance to (1,1) N=100: %.3f  N=1000: %.3f  N=3000: %.3f\n",
              kSeeds, kNoise, dist[0], dist[1], dist[2]);
  EXPECT_LT(dist[1], dist[0]);
  EXPECT_LT(dist[2], dist[1]);
}
