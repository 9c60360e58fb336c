// The generator matters: in eight dimensions (the size of the paper's C3) the loop generating with CLOP
// finds a far longer stable kick than the same loop fed uniform samples, from the same expert.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "opt/evaluator.hpp"
#include "opt/evolution/evolution.hpp"
#include "uniform_generator.hpp"

namespace kicklab::opt {
namespace {

constexpr int kDims = 8;
constexpr int kTrials = 4;
constexpr int kSteps = 600;

struct Bowl8 {
  SearchSpace space;
  std::vector<double> top{0.4, -0.3, 0.2, 0.5, -0.4, 0.1, 0.3, -0.2};  // |top| = 0.95: near the edge
  Bowl8() : space(parameters()) {}
  static std::vector<Parameter> parameters() {
    std::vector<Parameter> ps;
    for (int i = 0; i < kDims; ++i) ps.push_back({"p" + std::to_string(i), -1.0, 1.0, -0.3 + 0.05 * i});
    return ps;
  }
  double distance(const std::vector<double>& x) const {
    double r2 = 0;
    for (int i = 0; i < kDims; ++i) r2 += (x[i] - top[i]) * (x[i] - top[i]);
    return 10.0 - 4.0 * r2;
  }
  double fall_probability(const std::vector<double>& x) const {
    double r2 = 0;
    for (double c : x) r2 += c * c;
    return 1.0 / (1.0 + std::exp(-(std::sqrt(r2) - 1.0) / 0.08));
  }
  TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < fall_probability(x)) return {0.0, false};
    return {distance(x) + std::normal_distribution<double>(0.0, 0.4)(rng), true};
  }
};

std::vector<double> run(Evolution& evo, const Bowl8& bowl, std::uint64_t seed) {
  for (int step = 0; step < kSteps; ++step) {
    const Candidate c = evo.ask().at(0);
    Evaluation e{c, {}};
    for (int t = 0; t < kTrials; ++t) e.outcomes.push_back(bowl.trial(c.x, trial_seed(seed, c.id, t)));
    evo.tell({e});
  }
  return evo.best();
}

TEST(EvolutionDim8, ClopGeneratesFarBetterThanUniformSamples) {
  const Bowl8 bowl;
  const std::uint64_t seed = 2;
  Evolution with_clop(bowl.space, {}, kTrials, seed);
  Evolution with_uniform(bowl.space, {}, kTrials,
                         std::make_unique<testing::UniformGenerator>(bowl.space, kTrials, 1, seed));
  const std::vector<double> clop_best = run(with_clop, bowl, seed);
  const std::vector<double> uniform_best = run(with_uniform, bowl, seed);
  const double expert = bowl.distance(bowl.space.initial());
  std::printf("expert %.3f; CLOP best %.3f (fall p %.3f, m' %.3f); uniform best %.3f (fall p %.3f)\n", expert,
              bowl.distance(clop_best), bowl.fall_probability(clop_best), with_clop.best_nu()->m,
              bowl.distance(uniform_best), bowl.fall_probability(uniform_best));
  EXPECT_GT(bowl.distance(clop_best), expert + 3.5);
  EXPECT_GT(bowl.distance(clop_best), bowl.distance(uniform_best) + 2.0);
  EXPECT_LT(bowl.fall_probability(clop_best), 0.25);
  EXPECT_GE(with_clop.best_nu()->s, 0.75);
}

}  // namespace
}  // namespace kicklab::opt
