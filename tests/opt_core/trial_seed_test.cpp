// trial_seed (src/opt/evaluator.cpp) and mean_value (src/opt/optimizer.cpp).
#include <gtest/gtest.h>

#include <set>

#include "opt/evaluator.hpp"

namespace kicklab::opt {
namespace {

TEST(TrialSeed, KnownValues) {
  // Computed independently (a Python splitmix64 of the three, as evaluator.hpp defines it); splitmix64's
  // first output from state 0 is the published 0xe220a8397b1dcdaf, which the chain below starts from.
  EXPECT_EQ(trial_seed(0, 0, 0), 0x238275bc38fcbe91ULL);
  EXPECT_EQ(trial_seed(1, 0, 0), 0xb18a02f46d8d86c3ULL);
  EXPECT_EQ(trial_seed(1, 0, 1), 0x6c5795e14b3b7e33ULL);
  EXPECT_EQ(trial_seed(42, 7, 3), 0xf55e4254d4655539ULL);
}

TEST(TrialSeed, DistinctOverAGrid) {
  std::set<std::uint64_t> seen;
  int n = 0;
  for (std::uint64_t run : {0ULL, 1ULL, 2ULL, 12345ULL}) {
    for (std::uint64_t id = 0; id < 250; ++id) {
      for (int t = 0; t < 10; ++t, ++n) seen.insert(trial_seed(run, id, t));
    }
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(n));
  // Swapping candidate and trial must not give the same seed (the three are mixed in stages).
  EXPECT_NE(trial_seed(1, 2, 3), trial_seed(1, 3, 2));
  EXPECT_NE(trial_seed(1, 2, 3), trial_seed(2, 1, 3));
  EXPECT_EQ(trial_seed(9, 8, 7), trial_seed(9, 8, 7));
}

TEST(MeanValue, MeanOfValuesWhateverTheSuccess) {
  EXPECT_EQ(mean_value({{1.0, true}, {2.0, true}, {6.0, false}}), 3.0);
  EXPECT_EQ(mean_value({{-4.5, true}}), -4.5);
  EXPECT_THROW(mean_value({}), OptError);
}

}  // namespace
}  // namespace kicklab::opt
