#include <gtest/gtest.h>

#include "protocol/perception.hpp"

using namespace kicklab::protocol;

TEST(PerceptionStructure, NamesEveryItemInMessageOrder) {
  const auto p = parse_perception(
      "(time (now 1.16))(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))(hear Test 0.00 self hi)"
      "(GYR (n torso) (rt 0.00 0.00 0.00))(ACC (n torso) (a 0.00 0.00 9.81))(HJ (n hj1) (ax 0.00))"
      "(See (B (pol 1.00 0.00 0.00)))(HJ (n rlj5) (ax 1.00))(FRP (n rf) (c 0.00 0.00 0.00) (f 0.00 0.00 22.59))"
      "(HJ (n rlj6) (ax 0.00))(XYZ 1)");
  const std::vector<std::string> want = {"time",    "GS",     "hear",    "GYR",     "ACC", "HJ:hj1",
                                         "See",     "HJ:rlj5", "FRP:rf", "HJ:rlj6", "?"};
  EXPECT_EQ(perception_structure(p), want);
}
