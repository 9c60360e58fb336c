#include "sexp/number.hpp"

#include <cmath>

#include <gtest/gtest.h>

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
