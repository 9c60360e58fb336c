// SkillPlayer semantics (skill.hpp): targets start at the current angles, macros run once when their
// keyframe starts, keyframes of wait 0 pass in the same cycle, the skill ends after its last wait.
#include "agent/motion/skill_player.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "agent/core/parameters.hpp"
#include "agent/motion/skill.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

TEST(SkillPlayer, KeyframeTimingAndMacroSemantics) {
  const robot::RobotModel model = robot::load_nao(0);
  Parameters params;
  SkillLibrary lib(model, params);
  lib.load_text(R"(STARTSKILL s
STARTSTATE
  inctar lle3 10 end
  setscale lle3 2 end
  wait 0.1 end
ENDSTATE
STARTSTATE
  inctar lle3 5 end
ENDSTATE
STARTSTATE
  reset LEG_LEFT end
  settar rle4 -30 end
  wait 0.2 end
ENDSTATE
ENDSKILL
)",
                "p.skl");
  const Skill& s = lib.get("s");
  const std::size_t lle3 = model.joint_by_effector("lle3");
  const std::size_t rle4 = model.joint_by_effector("rle4");
  std::vector<double> angles(model.joints.size(), 0.0);
  angles[lle3] = 0.2;
  angles[rle4] = -0.1;
  JointRequest request;
  SkillPlayer player;
  EXPECT_TRUE(player.is_ready());
  player.start(s, angles, request);
  EXPECT_FALSE(player.is_ready());
  // Keyframe 0 ran at start: inctar adds to the current angle.
  EXPECT_NEAR(request.target[lle3], 0.2 + 10 * kRad, 1e-12);
  EXPECT_DOUBLE_EQ(request.scale[lle3], 2.0);
  EXPECT_DOUBLE_EQ(request.target[rle4], -0.1);  // untouched joints hold where they are
  for (bool a : request.active) EXPECT_TRUE(a);
  int cycles = 1;
  for (; cycles < 5; ++cycles) {
    EXPECT_TRUE(player.execute(0.02, request));
    EXPECT_EQ(player.keyframe(), 0u) << cycles;
  }
  // At 0.1 s keyframe 1 (wait 0) and keyframe 2 start in the same cycle.
  EXPECT_TRUE(player.execute(0.02, request));
  EXPECT_EQ(player.keyframe(), 2u);
  EXPECT_DOUBLE_EQ(request.target[lle3], 0.0);  // reset after the inctar of keyframe 1
  EXPECT_DOUBLE_EQ(request.scale[lle3], 1.0);
  EXPECT_NEAR(request.target[rle4], -30 * kRad, 1e-12);
  // 0.2 s more: 10 cycles; the skill is done on the 10th.
  for (int i = 1; i < 10; ++i) EXPECT_TRUE(player.execute(0.02, request)) << i;
  EXPECT_FALSE(player.execute(0.02, request));
  EXPECT_TRUE(player.is_ready());
  EXPECT_NEAR(player.elapsed(), s.duration(), 1e-9);
  EXPECT_NEAR(request.target[rle4], -30 * kRad, 1e-12);  // the last targets stay for the caller to hold
}

TEST(SkillPlayer, EmptySkillIsDoneAtOnceAndLostCyclesRunEveryKeyframe) {
  const robot::RobotModel model = robot::load_nao(0);
  Parameters params;
  SkillLibrary lib(model, params);
  lib.load_text(
      "STARTSKILL e\nENDSKILL\nSTARTSKILL k\nSTARTSTATE\nsettar he1 10 end\nwait 0.02 end\nENDSTATE\n"
      "STARTSTATE\nsettar he1 20 end\nwait 0.02 end\nENDSTATE\nSTARTSTATE\nsettar he2 5 end\nwait 0.02 end\n"
      "ENDSTATE\nENDSKILL\n",
      "e.skl");
  std::vector<double> angles(model.joints.size(), 0.0);
  JointRequest request;
  SkillPlayer player;
  player.start(lib.get("e"), angles, request);
  EXPECT_TRUE(player.is_ready());
  player.start(lib.get("k"), angles, request);
  // One long step (lost cycles) runs the macros of every keyframe it passes.
  EXPECT_TRUE(player.execute(0.05, request));
  EXPECT_EQ(player.keyframe(), 2u);
  EXPECT_NEAR(request.target[model.joint_by_effector("he1")], 20 * kRad, 1e-12);
  EXPECT_NEAR(request.target[model.joint_by_effector("he2")], 5 * kRad, 1e-12);
  EXPECT_FALSE(player.execute(0.02, request));
}

}  // namespace
}  // namespace kicklab::agent
