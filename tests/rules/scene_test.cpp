// The rules harness itself: players come up where they beamed, and a trainer move puts them where asked.
#include "scene.hpp"

namespace kicklab::rules_test {
namespace {

TEST(RulesScene, PlayersBeamAndMoveAsTold) {
  Scene s({{Side::Left, 1, 0, -10.0, 0.0}, {Side::Right, 2, 0, -5.0, 3.0}});
  EXPECT_EQ(s.mode(), PlayMode::BeforeKickOff);
  EXPECT_NEAR(s.torso(Side::Left, 1).x(), -10.0, 0.05);
  EXPECT_NEAR(s.torso(Side::Right, 2).x(), 5.0, 0.05);   // the right team's beam is mirrored
  EXPECT_NEAR(s.torso(Side::Right, 2).y(), -3.0, 0.05);
  s.move(Side::Left, 1, -7.0, 2.0);
  s.run(0.5);
  EXPECT_NEAR(s.torso(Side::Left, 1).x(), -7.0, 0.05);
  EXPECT_NEAR(s.torso(Side::Left, 1).y(), 2.0, 0.05);
  EXPECT_GT(s.torso(Side::Left, 1).z(), 0.3);  // still standing
}

}  // namespace
}  // namespace kicklab::rules_test
