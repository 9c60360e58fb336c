// IPOP restarts (Auger & Hansen 2005) on the multimodal Rastrigin function in 5 dimensions: each restart
// doubles the population, and over a set of seeds the restarts find better optima than one run.
#include <gtest/gtest.h>

#include <iostream>

#include "opt/cmaes/cmaes.hpp"
#include "test_functions.hpp"

namespace kicklab::opt {
namespace {

constexpr std::size_t kDimension = 5;
constexpr int kRestarts = 5;  // populations 8, 16, 32, 64, 128, 256
constexpr long kBudget = 40000;
constexpr int kSeeds = 8;

struct IpopRun {
  double best_f = 0.0;
  std::vector<int> populations;  // the batch size of each restart, in order
  long evaluations = 0;
};

IpopRun run(int restarts, std::uint64_t seed) {
  CmaEsSettings settings;
  settings.restarts = restarts;
  settings.max_evaluations = kBudget;
  CmaEs es(testing::box(kDimension, -5.12, 5.12, 3.0), settings, 1, seed);
  IpopRun r;
  int last_restart = -1;
  while (!es.done()) {
    const std::vector<Candidate> batch = es.ask();
    const std::vector<Verdict> verdicts = es.tell(testing::evaluate(batch, testing::rastrigin));
    const int restart = verdicts.front().info.at("restart").get<int>();
    if (restart != last_restart && static_cast<long>(batch.size()) < kBudget - r.evaluations) {
      r.populations.push_back(static_cast<int>(batch.size()));
      last_restart = restart;
    }
    r.evaluations += static_cast<long>(batch.size());
  }
  r.best_f = 0.0 - es.best_fitness();  // 0 - x: no "-0" in the output
  return r;
}

TEST(CmaEsIpop, RestartsDoubleThePopulationAndFindBetterOptimaOnRastrigin) {
  double single_sum = 0.0;
  double ipop_sum = 0.0;
  int ipop_global = 0;  // runs that found the global basin (f < 1)
  int single_global = 0;
  for (int s = 1; s <= kSeeds; ++s) {
    const IpopRun single = run(0, static_cast<std::uint64_t>(s));
    const IpopRun ipop = run(kRestarts, static_cast<std::uint64_t>(s));
    std::cout << "seed " << s << ": one run f = " << single.best_f << " (" << single.evaluations
              << " evaluations), IPOP f = " << ipop.best_f << " (" << ipop.evaluations << ", populations";
    for (int p : ipop.populations) std::cout << " " << p;
    std::cout << ")\n";
    EXPECT_EQ(single.populations, std::vector<int>{8});
    ASSERT_GE(ipop.populations.size(), 2u) << "seed " << s;
    for (std::size_t i = 0; i < ipop.populations.size(); ++i) EXPECT_EQ(ipop.populations[i], 8 << i);
    EXPECT_LE(ipop.best_f, single.best_f) << "seed " << s;
    single_sum += single.best_f;
    ipop_sum += ipop.best_f;
    single_global += single.best_f < 1.0 ? 1 : 0;
    ipop_global += ipop.best_f < 1.0 ? 1 : 0;
  }
  std::cout << "mean best f: one run " << single_sum / kSeeds << ", IPOP " << ipop_sum / kSeeds << "; global "
            << single_global << " vs " << ipop_global << " of " << kSeeds << "\n";
  EXPECT_LT(ipop_sum, 0.5 * single_sum);
  EXPECT_GT(ipop_global, single_global);
}

}  // namespace
}  // namespace kicklab::opt
