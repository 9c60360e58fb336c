#include "protocol/side.hpp"

#include <gtest/gtest.h>

namespace kp = kicklab::protocol;

TEST(Side, AcceptsBothSpellingsAndNamesEachSide) {
  EXPECT_EQ(kp::parse_side("left"), kp::Side::Left);
  EXPECT_EQ(kp::parse_side("Left"), kp::Side::Left);
  EXPECT_EQ(kp::parse_side("right"), kp::Side::Right);
  EXPECT_EQ(kp::parse_side("Right"), kp::Side::Right);
  EXPECT_EQ(kp::parse_side("None"), kp::Side::None);
  EXPECT_FALSE(kp::parse_side("LEFT").has_value());
  EXPECT_FALSE(kp::parse_side("").has_value());
  EXPECT_EQ(kp::side_name(kp::Side::Right), "Right");
  EXPECT_EQ(kp::side_name_lower(kp::Side::Left), "left");
  EXPECT_EQ(kp::side_name(kp::Side::None), "None");
}
