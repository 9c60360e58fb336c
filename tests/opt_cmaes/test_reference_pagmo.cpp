// Reference: kicklab's CmaEs against pagmo 2.18's cmaes on sphere, ellipsoid (condition 1e6) and
// Rosenbrock in 10 dimensions. Both must reach f < 1e-8 from every seed, and their mean evaluation counts
// over 8 seeds must be within a factor 1.5 of each other. On Rosenbrock, CMA-ES with the default
// population ends in the local minimum near (-1, 1, ..., 1) in some runs (pagmo with seed 1 does), so
// there up to 2 of 8 runs of each may miss, and the means are over the runs that reached the target.
//
// Same start for both: pagmo's first mean is the best individual of its population, so the population
// is lambda copies of the start point (those lambda evaluations are not counted); pagmo's sigma0 is
// relative to the box width and ours to the half-width, so pagmo gets sigma0 / 2. pagmo evolves one
// generation per call with memory = true (bit-identical to one long evolve), so the first evaluation
// below 1e-8 can be counted, and its tolerances are 0 so that it never stops by itself (a tolerance > 0
// ends evolve() at once on the flat start population).
#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "opt/cmaes/cmaes.hpp"
#include "test_functions.hpp"

namespace kicklab::opt {
namespace {

constexpr std::size_t kDimension = 10;
constexpr double kLower = -5.0;
constexpr double kUpper = 5.0;
constexpr double kTarget = 1e-8;
constexpr long kBudget = 60000;
constexpr double kSigma0 = 0.3;  // ours (half-width); pagmo's is kSigma0 / 2
constexpr int kSeeds = 8;

enum class Problem { Sphere, Ellipsoid, Rosenbrock };

double value(Problem p, const std::vector<double>& x) {
  switch (p) {
    case Problem::Sphere: return testing::sphere(x);
    case Problem::Ellipsoid: return testing::ellipsoid(x);
    case Problem::Rosenbrock: return testing::rosenbrock(x);
  }
  return 0.0;
}

// The start: away from the optimum (0 for sphere/ellipsoid, 1 for Rosenbrock).
double start(Problem p) { return p == Problem::Rosenbrock ? 0.0 : 3.0; }

struct Counter {
  long evaluations = 0;
  long first_hit = -1;
};

// A pagmo UDP that counts its evaluations and remembers the first below the target.
struct CountingProblem {
  Problem problem = Problem::Sphere;
  std::shared_ptr<Counter> counter = std::make_shared<Counter>();

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const double f = value(problem, x);
    ++counter->evaluations;
    if (counter->first_hit < 0 && f < kTarget) counter->first_hit = counter->evaluations;
    return {f};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(kDimension, kLower), pagmo::vector_double(kDimension, kUpper)};
  }
};

long pagmo_evaluations(Problem p, unsigned seed) {
  CountingProblem udp;
  udp.problem = p;
  std::shared_ptr<Counter> counter = udp.counter;
  pagmo::problem prob(udp);
  const int lambda = default_population(static_cast<int>(kDimension));
  pagmo::population pop(prob, 0u, seed);
  for (int i = 0; i < lambda; ++i) pop.push_back(pagmo::vector_double(kDimension, start(p)));
  const long initial = counter->evaluations;
  pagmo::cmaes algo(1, -1, -1, -1, -1, kSigma0 / 2.0, 0.0, 0.0, true, false, seed);
  while (counter->first_hit < 0 && counter->evaluations - initial < kBudget) pop = algo.evolve(pop);
  return counter->first_hit < 0 ? -1 : counter->first_hit - initial;
}

long kicklab_evaluations(Problem p, std::uint64_t seed) {
  CmaEsSettings settings;
  settings.sigma0 = kSigma0;
  CmaEs es(testing::box(kDimension, kLower, kUpper, start(p)), settings, 1, seed);
  return testing::minimize(es, [p](const std::vector<double>& x) { return value(p, x); }, kTarget, kBudget)
      .evaluations_to_target;
}

void compare(Problem p, const char* name, int allowed_misses) {
  double ours = 0.0;
  double theirs = 0.0;
  int our_hits = 0;
  int their_hits = 0;
  for (int s = 1; s <= kSeeds; ++s) {
    const long k = kicklab_evaluations(p, static_cast<std::uint64_t>(s));
    const long g = pagmo_evaluations(p, static_cast<unsigned>(s));
    std::cout << name << " seed " << s << ": kicklab " << k << ", pagmo " << g << " evaluations (-1: not reached)\n";
    if (k > 0) {
      ours += static_cast<double>(k);
      ++our_hits;
    }
    if (g > 0) {
      theirs += static_cast<double>(g);
      ++their_hits;
    }
  }
  EXPECT_GE(our_hits, kSeeds - allowed_misses) << name << ": kicklab reached " << kTarget << " from too few seeds";
  EXPECT_GE(their_hits, kSeeds - allowed_misses) << name << ": pagmo reached " << kTarget << " from too few seeds";
  ASSERT_GT(our_hits, 0);
  ASSERT_GT(their_hits, 0);
  ours /= our_hits;
  theirs /= their_hits;
  std::cout << name << " mean: kicklab " << ours << " (" << our_hits << " runs), pagmo " << theirs << " ("
            << their_hits << " runs), ratio " << ours / theirs << "\n";
  ::testing::Test::RecordProperty("kicklab_mean_evaluations", std::to_string(ours));
  ::testing::Test::RecordProperty("pagmo_mean_evaluations", std::to_string(theirs));
  EXPECT_LT(ours / theirs, 1.5) << name;
  EXPECT_GT(ours / theirs, 1.0 / 1.5) << name;
}

TEST(CmaEsReference, SphereTenDimensionsLikePagmo) { compare(Problem::Sphere, "sphere", 0); }
TEST(CmaEsReference, EllipsoidTenDimensionsLikePagmo) { compare(Problem::Ellipsoid, "ellipsoid", 0); }
TEST(CmaEsReference, RosenbrockTenDimensionsLikePagmo) { compare(Problem::Rosenbrock, "rosenbrock", 2); }

}  // namespace
}  // namespace kicklab::opt
