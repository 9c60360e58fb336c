// Alg. 1 with its default generator (CLOP, real outcomes) on the synthetic noisy kick: the accepted best
// kicks farther than the expert's, stays stable, every label occurs, and the run is deterministic.
#include <gtest/gtest.h>

#include <cstdio>

#include "opt/clop/clop.hpp"
#include "synthetic_kick.hpp"

namespace kicklab::opt {
namespace {

using testing::LoopRecord;
using testing::SyntheticKick;

constexpr int kTrials = 4;     // k: s in {0, 1/4, ..., 1}; SUCCESS_RATE 0.75 allows one fall in four
constexpr int kSteps = 300;

LoopRecord run(std::uint64_t seed, Evolution** keep = nullptr) {
  static thread_local std::unique_ptr<Evolution> last;
  const SyntheticKick kick;
  last = std::make_unique<Evolution>(kick.space, EvolutionSettings{}, kTrials, seed);
  LoopRecord record;
  testing::run_loop(*last, kick, kSteps, seed, record);
  if (keep) *keep = last.get();
  return record;
}

TEST(EvolutionLoop, FindsAFartherStableKickThanTheExpert) {
  const SyntheticKick kick;
  Evolution* evo = nullptr;
  const LoopRecord record = run(7, &evo);
  ASSERT_EQ(record.verdicts.size(), static_cast<std::size_t>(kSteps));
  const nlohmann::json expert_nu = record.verdicts.front().info.at("nu");
  ASSERT_TRUE(evo->best_nu().has_value());
  const Nu best = *evo->best_nu();
  const std::vector<double> x = evo->best();
  std::printf("expert nu (s %.2f m %.3f sigma %.3f), true distance %.3f, fall p %.3f\n",
              expert_nu.at("s").get<double>(), expert_nu.at("m").get<double>(),
              expert_nu.at("sigma").get<double>(), kick.distance(kick.space.initial()),
              kick.fall_probability(kick.space.initial()));
  std::printf("best nu (s %.2f m %.3f sigma %.3f) at (%.4f, %.4f), true distance %.3f, fall p %.3f\n", best.s,
              best.m, best.sigma, x[0], x[1], kick.distance(x), kick.fall_probability(x));
  std::printf("labels over %d steps: BEST %d EQUAL %d WORST %d\n", kSteps, record.count("BEST"),
              record.count("EQUAL"), record.count("WORST"));
  // The measured best beats the expert's measure, and the true kick there does too (nu' is the max of
  // noisy measures, so the truth is what shows the loop found something).
  EXPECT_GT(best.m, expert_nu.at("m").get<double>() + 2.0);
  EXPECT_GT(kick.distance(x), kick.distance(kick.space.initial()) + 1.5);
  EXPECT_GE(best.s, 0.75);
  EXPECT_LT(kick.fall_probability(x), 0.35);
  EXPECT_GT(record.count("BEST"), 1);
  EXPECT_GT(record.count("EQUAL"), 0);
  EXPECT_GT(record.count("WORST"), 0);
  EXPECT_EQ(evo->evaluations(), kSteps);
  // H: CLOP learned every trial of every step after the expert's.
  const auto* clop = dynamic_cast<const Clop*>(&evo->generator());
  ASSERT_NE(clop, nullptr);
  EXPECT_EQ(clop->regression().trials(), static_cast<std::size_t>((kSteps - 1) * kTrials));
  EXPECT_EQ(clop->settings().outcome, ClopSettings::Outcome::Real);
}

TEST(EvolutionLoop, TheBestOnlyMovesOnBestAndEveryVerdictIsPickOutsLabel) {
  const LoopRecord record = run(11);
  const PickOutSettings settings;
  for (std::size_t i = 1; i < record.verdicts.size(); ++i) {
    const nlohmann::json& info = record.verdicts[i].info;
    const Nu nu{info.at("nu").at("s"), info.at("nu").at("m"), info.at("nu").at("sigma")};
    const nlohmann::json& a = info.at("against_nu");
    const Nu against{a.at("s"), a.at("m"), a.at("sigma")};
    EXPECT_EQ(info.at("label"), label_name(pick_out(nu, against, settings))) << "step " << i;
    EXPECT_EQ(a, record.verdicts[i - 1].info.at("best_nu")) << "step " << i;
    const bool best = info.at("label") == "BEST";
    EXPECT_EQ(info.at("best_nu"), best ? info.at("nu") : a) << "step " << i;
    EXPECT_EQ(record.verdicts[i].fitness, nu.m);
  }
}

// Over several seeds: the accepted best is truly farther and truly stable (the farthest kicks fall about one
// trial in four), and, as the paper's Figs. 4 and 5 show, sampling turns from unstable to stable with longer
// kicks between the first and the last 100 steps.
TEST(EvolutionLoop, EverySeedEndsStableAndSamplingMovesToStableLongerKicks) {
  const SyntheticKick kick;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Evolution* evo = nullptr;
    const LoopRecord record = run(seed, &evo);
    const std::vector<double> x = evo->best();
    double fall_first = 0, fall_last = 0, distance_first = 0, distance_last = 0;
    for (int i = 1; i <= 100; ++i) {
      fall_first += kick.fall_probability(record.xs[i]) / 100;
      distance_first += kick.distance(record.xs[i]) / 100;
    }
    for (int i = kSteps - 100; i < kSteps; ++i) {
      fall_last += kick.fall_probability(record.xs[i]) / 100;
      distance_last += kick.distance(record.xs[i]) / 100;
    }
    std::printf("seed %lu: best true distance %.3f fall p %.3f; samples' fall p %.3f -> %.3f, distance %.3f -> %.3f\n",
                static_cast<unsigned long>(seed), kick.distance(x), kick.fall_probability(x), fall_first, fall_last,
                distance_first, distance_last);
    EXPECT_GT(kick.distance(x), kick.distance(kick.space.initial()) + 2.0) << "seed " << seed;
    EXPECT_LT(kick.fall_probability(x), 0.25) << "seed " << seed;
    EXPECT_LT(fall_last, 0.6 * fall_first) << "seed " << seed;
    EXPECT_GT(distance_last, distance_first + 0.25) << "seed " << seed;
  }
}

TEST(EvolutionLoop, Deterministic) {
  const LoopRecord a = run(5);
  const LoopRecord b = run(5);
  const LoopRecord c = run(6);
  ASSERT_EQ(a.xs.size(), b.xs.size());
  EXPECT_EQ(a.xs, b.xs);  // bit for bit
  for (std::size_t i = 0; i < a.verdicts.size(); ++i) EXPECT_EQ(a.verdicts[i].info, b.verdicts[i].info);
  EXPECT_NE(a.xs, c.xs);
  // The first step is the expert's point whatever the seed; CLOP's own first candidate is the same point.
  EXPECT_EQ(a.xs[0], testing::kick_space().initial());
  EXPECT_EQ(c.xs[0], testing::kick_space().initial());
  EXPECT_EQ(a.xs[1], testing::kick_space().initial());
}

}  // namespace
}  // namespace kicklab::opt
