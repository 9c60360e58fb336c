// Alg. 2 of Jouandeau & Hugel branch by branch, with hand-made nus and the strict "< 0" boundaries, and the
// nu of a list of trial outcomes.
#include "opt/evolution/pick_out.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kicklab::opt {
namespace {

// nu' with numbers exact in binary, so every boundary below is an exact 0.
const Nu kBest{1.0, 8.0, 2.0};  // s' = 1, m' = 8, sigma' = 2: alpha sigma' = 6, beta sigma' = 2

TEST(PickOut, Line1LowSuccessRateIsWorstWhateverTheDistance) {
  EXPECT_EQ(pick_out({0.5, 100.0, 0.0}, kBest), Label::Worst);
  EXPECT_EQ(pick_out({0.74, 100.0, 0.0}, kBest), Label::Worst);
  // s = SUCCESS_RATE exactly is not "< 0.75": one fall in four may still be picked (the paper).
  EXPECT_EQ(pick_out({0.75, 100.0, 0.0}, kBest), Label::Best);
}

TEST(PickOut, Line2FarBelowTheBestIsWorst) {
  EXPECT_EQ(pick_out({1.0, 1.5, 0.5}, kBest), Label::Worst);  // 1.5 - 8 + 6 = -0.5
  // m - m' + alpha sigma' = 0 exactly is not < 0: line 3 decides (2 - 8 + 2 = -4 < 0).
  EXPECT_EQ(pick_out({1.0, 2.0, 0.5}, kBest), Label::Equal);
}

TEST(PickOut, Line3WithinTheNoiseBelowIsEqual) {
  EXPECT_EQ(pick_out({1.0, 5.0, 0.5}, kBest), Label::Equal);   // 5 - 8 + 2 = -1
  EXPECT_EQ(pick_out({1.0, 5.99, 0.1}, kBest), Label::Equal);  // even very steady
  // m - m' + beta sigma' = 0 exactly: line 4 decides; steadier (1 < 0.7 * 2) -> BEST one sigma' below m'.
  EXPECT_EQ(pick_out({1.0, 6.0, 1.0}, kBest), Label::Best);
  // ... and as spread as the best -> line 5: 6 - 8 < 0 -> EQUAL.
  EXPECT_EQ(pick_out({1.0, 6.0, 2.0}, kBest), Label::Equal);
}

TEST(PickOut, Line4SteadierNearTheBestIsBest) {
  EXPECT_EQ(pick_out({1.0, 7.0, 1.0}, kBest), Label::Best);   // below m' but sigma = 1 < 1.4
  EXPECT_EQ(pick_out({1.0, 7.0, 1.39}, kBest), Label::Best);
  // sigma = gamma sigma' exactly (0.7 * 2 is exact: doubling) is not < 0: line 5 (7 < 8) -> EQUAL.
  EXPECT_EQ(pick_out({1.0, 7.0, 1.4}, kBest), Label::Equal);
}

TEST(PickOut, Line5AsSpreadAndBelowIsEqual) {
  EXPECT_EQ(pick_out({1.0, 7.5, 1.5}, kBest), Label::Equal);
  EXPECT_EQ(pick_out({1.0, 7.999, 3.0}, kBest), Label::Equal);
  // m = m' exactly is not < 0: line 6 -> BEST.
  EXPECT_EQ(pick_out({1.0, 8.0, 3.0}, kBest), Label::Best);
}

TEST(PickOut, Line6AtLeastAsFarIsBestEvenIfMoreSpread) {
  EXPECT_EQ(pick_out({1.0, 9.0, 5.0}, kBest), Label::Best);
  EXPECT_EQ(pick_out({0.75, 8.5, 2.5}, kBest), Label::Best);
}

TEST(PickOut, ExpertWithoutSpreadAcceptsOnlyAtLeastAsFar) {
  const Nu expert{1.0, 5.0, 0.0};  // sigma' = 0: every margin vanishes
  EXPECT_EQ(pick_out({1.0, 4.999, 0.0}, expert), Label::Worst);
  EXPECT_EQ(pick_out({1.0, 5.0, 0.0}, expert), Label::Best);
  EXPECT_EQ(pick_out({1.0, 5.0, 9.0}, expert), Label::Best);
}

TEST(PickOut, SettingsAreUsed) {
  PickOutSettings loose;
  loose.success_rate = 0.5;
  EXPECT_EQ(pick_out({0.5, 100.0, 0.0}, kBest, loose), Label::Best);
  PickOutSettings narrow;
  narrow.alpha = 1.0;  // 5 - 8 + 2 = -1 < 0 -> WORST instead of EQUAL
  EXPECT_EQ(pick_out({1.0, 5.0, 0.5}, kBest, narrow), Label::Worst);
  PickOutSettings wide;
  wide.beta = 2.0;  // 5 - 8 + 4 >= 0, then 0.5 < 1.4 -> BEST instead of EQUAL
  EXPECT_EQ(pick_out({1.0, 5.0, 0.5}, kBest, wide), Label::Best);
  PickOutSettings strict;
  strict.gamma = 0.25;  // 1 < 0.5 is false -> line 5: 7 < 8 -> EQUAL instead of BEST
  EXPECT_EQ(pick_out({1.0, 7.0, 1.0}, kBest, strict), Label::Equal);
}

TEST(PickOut, DefaultsAreThePapers) {
  const PickOutSettings s;
  EXPECT_EQ(s.alpha, 3.0);
  EXPECT_EQ(s.beta, 1.0);
  EXPECT_EQ(s.gamma, 0.7);
  EXPECT_EQ(s.success_rate, 0.75);
}

TEST(PickOut, LabelNamesRoundTrip) {
  EXPECT_EQ(label_name(Label::Best), "BEST");
  EXPECT_EQ(label_name(Label::Equal), "EQUAL");
  EXPECT_EQ(label_name(Label::Worst), "WORST");
  for (Label l : {Label::Best, Label::Equal, Label::Worst}) EXPECT_EQ(label_from_name(label_name(l)), l);
  EXPECT_THROW(label_from_name("best"), OptError);
}

TEST(NuFrom, MeanAndSampleDeviationOverSuccessfulTrialsOnly) {
  const Nu nu = nu_from({{1.0, true}, {2.0, true}, {100.0, false}, {3.0, true}, {4.0, true}});
  EXPECT_DOUBLE_EQ(nu.s, 0.8);
  EXPECT_DOUBLE_EQ(nu.m, 2.5);
  // sum of squared deviations 2.25 + 0.25 + 0.25 + 2.25 = 5 over n - 1 = 3
  EXPECT_DOUBLE_EQ(nu.sigma, std::sqrt(5.0 / 3.0));
}

TEST(NuFrom, NoOrOneSuccess) {
  const Nu none = nu_from({{5.0, false}, {6.0, false}});
  EXPECT_EQ(none.s, 0.0);
  EXPECT_EQ(none.m, 0.0);
  EXPECT_EQ(none.sigma, 0.0);
  EXPECT_EQ(pick_out(none, {0.0, 0.0, 0.0}), Label::Worst);  // s = 0 < success_rate, whatever m
  const Nu one = nu_from({{5.0, false}, {6.0, true}, {7.0, false}, {8.0, false}});
  EXPECT_EQ(one.s, 0.25);
  EXPECT_EQ(one.m, 6.0);
  EXPECT_EQ(one.sigma, 0.0);
  EXPECT_THROW(nu_from({}), OptError);
}

}  // namespace
}  // namespace kicklab::opt
