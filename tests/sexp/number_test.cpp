#include "sexp/number.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

namespace ks = kicklab::sexp;

TEST(SexpNumber, ParsesTheFormsSimSparkPeersSend) {
  EXPECT_DOUBLE_EQ(*ks::to_double("1.0"), 1.0);
  EXPECT_DOUBLE_EQ(*ks::to_double("-0.5"), -0.5);
  EXPECT_DOUBLE_EQ(*ks::to_double("6.35999"), 6.35999);
  EXPECT_DOUBLE_EQ(*ks::to_double("-8.74228e-08"), -8.74228e-08);
  EXPECT_DOUBLE_EQ(*ks::to_double("3"), 3.0);
  EXPECT_DOUBLE_EQ(*ks::to_double(".5"), 0.5);
  EXPECT_DOUBLE_EQ(*ks::to_double("+2.5"), 2.5);
  EXPECT_EQ(*ks::to_double("-0"), 0.0);
  EXPECT_TRUE(std::signbit(*ks::to_double("-0")));
}

TEST(SexpNumber, RejectsNonFiniteAndJunk) {
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1e999", "-1e999", "", "-", "+",
                          "+-1", "1.0x", " 1", "1 ", "0x1p3", "abc", "1..2", "e5"}) {
    EXPECT_FALSE(ks::to_double(bad).has_value()) << bad;
  }
}

TEST(SexpNumber, IntegersAreWholeDecimalNumbersThatFit) {
  EXPECT_EQ(*ks::to_int("11"), 11);
  EXPECT_EQ(*ks::to_int("-1"), -1);
  EXPECT_EQ(*ks::to_int("+4"), 4);
  EXPECT_EQ(*ks::to_int("2147483647"), 2147483647);
  for (const char* bad : {"1.0", "2147483648", "1e3", "", "x1", "1x", "--1"}) {
    EXPECT_FALSE(ks::to_int(bad).has_value()) << bad;
  }
}

namespace {
std::string printf2(double v) {
  char buf[400];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}
std::string fixed2(double v) {
  std::string s;
  ks::append_fixed2(s, v);
  return s;
}
}  // namespace

TEST(SexpNumber, Fixed2MatchesPrintfOnEdgeCases) {
  const double cases[] = {0.0,
                          -0.0,
                          0.001,
                          -0.001,
                          0.005,
                          -0.005,
                          0.125,
                          0.375,
                          -0.625,
                          1.005,
                          0.045,
                          2.675,
                          99.995,
                          999.995,
                          0.0049999999999999,
                          0.015,
                          1e12 + 0.125,
                          9.99e12,
                          1e13,
                          -1e13,
                          1e300,
                          5e-324,
                          0.245,
                          29.42,
                          103.49,
                          -60.08,
                          std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(),
                          std::nan("")};
  for (const double v : cases) EXPECT_EQ(fixed2(v), printf2(v)) << v;
  EXPECT_EQ(fixed2(-0.001), "-0.00");
  EXPECT_EQ(fixed2(0.125), "0.12");  // an exact tie rounds to even, as glibc does
}

TEST(SexpNumber, Fixed2MatchesPrintfOnMillionsOfValues) {
  std::mt19937_64 rng(20260214);
  std::uniform_real_distribution<double> wide(-2000.0, 2000.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  int mismatches = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    double v = wide(rng);
    if (i % 4 == 1) v = std::round(v * 1000.0) / 1000.0;  // values near a rounding boundary
    if (i % 4 == 2) v = std::round(v * 8.0) / 8.0;        // exact ties
    if (i % 4 == 3) v = std::ldexp(v, exponent(rng));
    if (fixed2(v) != printf2(v) && mismatches++ < 5)
      ADD_FAILURE() << v << ": " << fixed2(v) << " vs " << printf2(v);
  }
  EXPECT_EQ(mismatches, 0);
}
