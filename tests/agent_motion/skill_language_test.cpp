// The skill language (agent/motion/skill.hpp): arithmetic, parameters, macros, mirroring and every error
// kind, each error naming file:line:col and the token.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "agent/core/parameters.hpp"
#include "agent/motion/skill.hpp"
#include "agent/motion/skill_parser.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

class SkillLanguage : public ::testing::Test {
 protected:
  SkillLanguage() : model_(robot::load_nao(0)), library_(model_, params_) {
    params_.declare("kick_p1", 5.0);
    params_.declare("kick.scale", 2.5);
    params_.declare("zero", 0.0);
  }
  // The SkillError message of loading `text` as "t.skl", or "" when it loads.
  std::string error_of(const std::string& text) {
    SkillLibrary lib(model_, params_);
    try {
      lib.load_text(text, "t.skl");
    } catch (const SkillError& e) {
      return e.what();
    }
    return "";
  }
  double eval(const std::string& expr) { return skill_detail::evaluate_expression(expr, params_); }

  robot::RobotModel model_;
  Parameters params_;
  SkillLibrary library_;
};

TEST_F(SkillLanguage, ArithmeticPrecedenceAndParameters) {
  EXPECT_DOUBLE_EQ(eval("1 + 2 * 3"), 7.0);
  EXPECT_DOUBLE_EQ(eval("(1 + 2) * 3"), 9.0);
  EXPECT_DOUBLE_EQ(eval("10 - 4 - 3"), 3.0);  // left associative
  EXPECT_DOUBLE_EQ(eval("8 / 4 / 2"), 1.0);
  EXPECT_DOUBLE_EQ(eval("-2 * -3"), 6.0);
  EXPECT_DOUBLE_EQ(eval("-(1+2)*2"), -6.0);
  EXPECT_DOUBLE_EQ(eval("2-3*4/2+1"), -3.0);
  EXPECT_DOUBLE_EQ(eval("--4"), 4.0);
  EXPECT_DOUBLE_EQ(eval("+4 - +1"), 3.0);
  EXPECT_DOUBLE_EQ(eval("1.5e1 + .5"), 15.5);
  EXPECT_DOUBLE_EQ(eval("($kick_p1)"), 5.0);
  EXPECT_DOUBLE_EQ(eval("50 + $kick_p1 * 2"), 60.0);
  EXPECT_DOUBLE_EQ(eval("3 + $kick.scale"), 5.5);
}

TEST_F(SkillLanguage, MacrosExpandToJointOps) {
  library_.load_text(R"(# comment
STARTSKILL test
STARTSTATE
  reset LEG_LEFT end
  settar lle3 ( 50 + $kick_p1 ) lle4 -95 end   # trailing comment
  inctar EFF_LL3 19 EFF_RL4 -40 end
  setscale lle3 3 lle4 ( 3 + $kick.scale ) end
  wait 0.3 end
ENDSTATE
STARTSTATE
ENDSTATE
STARTSTATE
  wait ( 0.2*2 ) end
ENDSTATE
ENDSKILL
)",
                     "t.skl");
  const Skill& s = library_.get("test");
  EXPECT_EQ(s.where, "t.skl:2");
  ASSERT_EQ(s.keyframes.size(), 3u);
  EXPECT_EQ(s.keyframes[0].where, "t.skl:3");
  EXPECT_DOUBLE_EQ(s.keyframes[0].wait, 0.3);
  EXPECT_DOUBLE_EQ(s.keyframes[1].wait, 0.0);
  EXPECT_DOUBLE_EQ(s.keyframes[2].wait, 0.4);
  EXPECT_NEAR(s.duration(), 0.7, 1e-12);
  const auto& ops = s.keyframes[0].ops;
  // reset LEG_LEFT: lle1..lle6 on type 0 (no toe)
  ASSERT_EQ(ops.size(), 6u + 2u + 2u + 2u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(ops[i].kind, SkillOp::Kind::Reset);
    EXPECT_EQ(model_.joints[ops[i].joint].effector, "lle" + std::to_string(i + 1));
  }
  EXPECT_EQ(ops[6].kind, SkillOp::Kind::SetTarget);
  EXPECT_EQ(ops[6].joint, model_.joint_by_effector("lle3"));
  EXPECT_NEAR(ops[6].value, 55.0 * kRad, 1e-12);
  EXPECT_NEAR(ops[7].value, -95.0 * kRad, 1e-12);
  EXPECT_EQ(ops[8].kind, SkillOp::Kind::IncTarget);
  EXPECT_EQ(ops[8].joint, model_.joint_by_effector("lle3"));
  EXPECT_EQ(ops[9].joint, model_.joint_by_effector("rle4"));
  EXPECT_NEAR(ops[9].value, -40.0 * kRad, 1e-12);
  EXPECT_EQ(ops[10].kind, SkillOp::Kind::SetScale);
  EXPECT_DOUBLE_EQ(ops[10].value, 3.0);
  EXPECT_DOUBLE_EQ(ops[11].value, 5.5);
}

TEST_F(SkillLanguage, UtStyleFileWithEffNames) {
  Parameters p;
  for (int i = 1; i <= 6; ++i) p.declare("kick_p" + std::to_string(i), i);
  for (int i = 1; i <= 3; ++i) p.declare("kick_scale" + std::to_string(i), 0.1 * i);
  SkillLibrary lib(model_, p);
  lib.load_text(R"(STARTSKILL SKILL_KICK_LEFT_LEG
# State 0
STARTSTATE
settar EFF_LL1 0 EFF_LL2 0 EFF_LL3 18.0 EFF_LL4 -30.0 EFF_LL5 18.0 EFF_LL6 0 end
settar EFF_RL1 0 EFF_RL2 0 EFF_RL3 18.0 EFF_RL4 -30.0 EFF_RL5 18.0 EFF_RL6 0 end
settar EFF_H1 0 EFF_H2 -10 EFF_LA1 -90 EFF_RA4 30 end
wait 0.3 end
ENDSTATE
# State 14
STARTSTATE
settar EFF_LL3 ( 50 + $kick_p1 ) EFF_LL4 ( -95 + $kick_p2 ) EFF_LL5 ( -15 + $kick_p3 ) end
wait 0.5 end
ENDSTATE
# State 15
STARTSTATE
setscale EFF_LL3 ( 3 + $kick_scale1 ) EFF_LL4 ( 3 + $kick_scale2 ) EFF_LL5 ( 3 + $kick_scale3 ) end
settar EFF_LL3 ( 90 + $kick_p4 ) EFF_LL4 ( 0 + $kick_p5 ) EFF_LL5 ( -15 + $kick_p6 ) end
wait 0.5 end
ENDSTATE
ENDSKILL
REFLECTSKILL SKILL_KICK_LEFT_LEG SKILL_KICK_RIGHT_LEG
)",
                "kick.skl");
  EXPECT_EQ(lib.names(), (std::vector<std::string>{"SKILL_KICK_LEFT_LEG", "SKILL_KICK_RIGHT_LEG"}));
  const Skill& left = lib.get("SKILL_KICK_LEFT_LEG");
  ASSERT_EQ(left.keyframes.size(), 3u);
  EXPECT_NEAR(left.duration(), 1.3, 1e-12);
  const auto& k0 = left.keyframes[0].ops;
  ASSERT_EQ(k0.size(), 16u);
  EXPECT_EQ(k0[12].joint, model_.joint_by_effector("he1"));
  EXPECT_EQ(k0[13].joint, model_.joint_by_effector("he2"));
  EXPECT_EQ(k0[14].joint, model_.joint_by_effector("lae1"));
  EXPECT_EQ(k0[15].joint, model_.joint_by_effector("rae4"));
  const auto& k1 = left.keyframes[1].ops;
  EXPECT_NEAR(k1[0].value, 51.0 * kRad, 1e-12);
  EXPECT_NEAR(k1[1].value, -93.0 * kRad, 1e-12);
  const auto& k2 = left.keyframes[2].ops;
  EXPECT_DOUBLE_EQ(k2[1].value, 3.2);
  EXPECT_NEAR(k2[3].value, 94.0 * kRad, 1e-12);
  // The mirror: the same keyframes on the other side.
  const Skill& right = lib.get("SKILL_KICK_RIGHT_LEG");
  EXPECT_EQ(right.where, "kick.skl:21");
  const auto& r2 = right.keyframes[2].ops;
  EXPECT_EQ(r2[0].joint, model_.joint_by_effector("rle3"));
  EXPECT_DOUBLE_EQ(r2[1].value, 3.2);  // scales keep their sign
  EXPECT_EQ(r2[3].joint, model_.joint_by_effector("rle3"));
  EXPECT_NEAR(r2[3].value, 94.0 * kRad, 1e-12);  // pitch axes are their own mirror images
  const auto& r0 = right.keyframes[0].ops;
  EXPECT_EQ(r0[12].joint, model_.joint_by_effector("he1"));
  EXPECT_EQ(r0[14].joint, model_.joint_by_effector("rae1"));
  EXPECT_EQ(r0[15].joint, model_.joint_by_effector("lae4"));
  EXPECT_NEAR(r0[15].value, -30.0 * kRad, 1e-12);  // elbow yaw flips
  EXPECT_NEAR(r0[13].value, -10.0 * kRad, 1e-12);  // head pitch stays
}

TEST(SkillMirror, JointsAndSignsFromTheModelAxesOfEveryType) {
  for (int type = 0; type <= 4; ++type) {
    SCOPED_TRACE(type);
    const robot::RobotModel m = robot::load_nao(type);
    auto check = [&](const char* from, const char* to, double sign) {
      const MirroredJoint mj = mirror_joint(m, m.joint_by_effector(from));
      EXPECT_EQ(m.joints[mj.joint].effector, to) << from;
      EXPECT_EQ(mj.sign, sign) << from;
    };
    check("lle1", "rle1", 1);
    check("lle2", "rle2", -1);
    check("rle2", "lle2", -1);
    check("lle3", "rle3", 1);
    check("lle4", "rle4", 1);
    check("lle5", "rle5", 1);
    check("lle6", "rle6", -1);
    check("lae1", "rae1", 1);
    check("lae2", "rae2", -1);
    check("lae3", "rae3", -1);
    check("lae4", "rae4", -1);
    check("he1", "he1", -1);
    check("he2", "he2", 1);
    if (type == 4) check("lle7", "rle7", 1);
    // Mirrored limits agree with the signs: lle2's range [-25, 45] deg is rle2's [-45, 25] negated.
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      const MirroredJoint mj = mirror_joint(m, j);
      const auto& a = m.joints[j];
      const auto& b = m.joints[mj.joint];
      const double lo = mj.sign > 0 ? a.min_angle : -a.max_angle;
      const double hi = mj.sign > 0 ? a.max_angle : -a.min_angle;
      EXPECT_NEAR(lo, b.min_angle, 1e-9) << a.effector;
      EXPECT_NEAR(hi, b.max_angle, 1e-9) << a.effector;
    }
  }
}

TEST_F(SkillLanguage, ReflectedResetSwapsLimbs) {
  library_.load_text(
      "STARTSKILL a\nSTARTSTATE\nreset ARM_LEFT HEAD end settar lle2 10 end\nENDSTATE\nENDSKILL\n"
      "REFLECTSKILL a b\nREFLECTSKILL b c\n",
      "t.skl");
  const auto& ops = library_.get("b").keyframes[0].ops;
  ASSERT_EQ(ops.size(), 4u + 2u + 1u);
  EXPECT_EQ(model_.joints[ops[0].joint].effector, "rae1");
  EXPECT_EQ(model_.joints[ops[4].joint].effector, "he1");
  EXPECT_EQ(model_.joints[ops[6].joint].effector, "rle2");
  EXPECT_NEAR(ops[6].value, -10.0 * kRad, 1e-12);
  // The mirror of the mirror is the original.
  const auto& back = library_.get("c").keyframes[0].ops;
  EXPECT_EQ(model_.joints[back[6].joint].effector, "lle2");
  EXPECT_NEAR(back[6].value, 10.0 * kRad, 1e-12);
}

TEST_F(SkillLanguage, ErrorsNameFileLineColumnAndToken) {
  const std::string head = "STARTSKILL s\nSTARTSTATE\n";
  const std::string tail = "ENDSTATE\nENDSKILL\n";
  EXPECT_EQ(error_of(head + "  settar EFF_LL9 10 end\n" + tail), "t.skl:3:10: unknown joint 'EFF_LL9'");
  EXPECT_EQ(error_of(head + "  settar lle3 ( 50 + $kick_p9 ) end\n" + tail),
            "t.skl:3:22: unknown parameter '$kick_p9'");
  EXPECT_EQ(error_of(head + "  settar lle7 10 end\n" + tail),
            "t.skl:3:10: joint 'lle7' is not on robot type 0 (nao_type0)");
  EXPECT_EQ(error_of(head + "  wait 0.3\n" + tail),
            "t.skl:4:1: expected 'end' after wait's value but found 'ENDSTATE'");
  EXPECT_EQ(error_of(head + "  settar lle3 10 20 end\n" + tail),
            "t.skl:3:18: expected a joint or 'end' in settar but found '20'");
  EXPECT_EQ(error_of(head + "  settar lle3 end\n" + tail),
            "t.skl:3:15: expected a number, a $parameter or '(' but found 'end'");
  EXPECT_EQ(error_of(head + "  settar lle3 ( 1 + 2 end\n" + tail),
            "t.skl:3:23: expected ')' but found 'end'");
  EXPECT_EQ(error_of(head + "  settar lle3 10 % end\n" + tail), "t.skl:3:18: unexpected character '%'");
  EXPECT_EQ(error_of(head + "  settar lle3 1.2.3 end\n" + tail), "t.skl:3:15: malformed number '1.2.3'");
  EXPECT_EQ(error_of(head + "  settar lle3 12abc end\n" + tail), "t.skl:3:15: malformed number '12abc'");
  EXPECT_EQ(error_of(head + "  settar lle3 $ end\n" + tail), "t.skl:3:15: '$' without a parameter name");
  EXPECT_EQ(error_of(head + "  settar lle3 ( 1 / $zero ) end\n" + tail), "t.skl:3:19: division by zero");
  EXPECT_EQ(error_of(head + "  settar lle3 10 - 5 end\n" + tail),
            "t.skl:3:18: expected a joint or 'end' in settar but found '-'");
  EXPECT_EQ(error_of(head + "  wait -1 end\n" + tail), "t.skl:3:8: wait -1 s: a wait must not be negative");
  EXPECT_EQ(error_of(head + "  wait 1 end wait 2 end\n" + tail), "t.skl:3:14: a second wait in one keyframe");
  EXPECT_EQ(
      error_of(head + "  reset ARM end\n" + tail),
      "t.skl:3:9: expected a limb (HEAD, ARM_LEFT, ARM_RIGHT, LEG_LEFT, LEG_RIGHT) or 'end' but found 'ARM'");
  EXPECT_EQ(error_of(head + "  reset end\n" + tail), "t.skl:3:3: reset without a limb");
  EXPECT_EQ(error_of(head + "  settar end\n" + tail), "t.skl:3:3: settar without a joint");
  EXPECT_EQ(error_of(head + "  setfoot ARM_LEFT 0 0 0 0 0 0 end\n" + tail),
            "t.skl:3:11: expected LEG_LEFT or LEG_RIGHT after setfoot but found 'ARM_LEFT'");
  EXPECT_EQ(error_of(head + "  setfoot LEG_LEFT 0 0 0 0 0 end\n" + tail),
            "t.skl:3:30: expected a number, a $parameter or '(' but found 'end'");
  EXPECT_EQ(error_of(head + "  stabilize LEG_LEFT 0 0\n" + tail),
            "t.skl:3:3: unsupported macro 'stabilize' (settar, inctar, setscale, reset, setfoot, STARTCURVE, wait)");
  EXPECT_EQ(
      error_of(head + "  move lle3 1 end\n" + tail),
      "t.skl:3:3: expected a macro (settar, inctar, setscale, reset, setfoot, STARTCURVE, wait) or ENDSTATE but "
      "found 'move'");
  EXPECT_EQ(error_of(head + "  wait 1 end\nENDSTATE\n"),
            "t.skl:5:1: expected STARTSTATE or ENDSKILL in skill 's' but found the end of the file");
  EXPECT_EQ(error_of("STARTSTATE\n"),
            "t.skl:1:1: expected STARTSKILL or REFLECTSKILL but found 'STARTSTATE'");
  EXPECT_EQ(error_of("STARTSKILL\n"),
            "t.skl:2:1: expected a skill name after STARTSKILL but found the end of the file");
  EXPECT_EQ(error_of("STARTSKILL a\nENDSKILL\n\nSTARTSKILL a\nENDSKILL\n"),
            "t.skl:4: skill 'a' defined twice (first at t.skl:1)");
  EXPECT_EQ(error_of("STARTSKILL a\nENDSKILL\nREFLECTSKILL a a\n"),
            "t.skl:3: skill 'a' defined twice (first at t.skl:1)");
  EXPECT_EQ(error_of("STARTSKILL a\nENDSKILL\nREFLECTSKILL  b c\n"),
            "t.skl:3:15: REFLECTSKILL of unknown skill 'b'");
  EXPECT_EQ(error_of("REFLECTSKILL a\n"),
            "t.skl:2:1: expected the mirrored skill's name after REFLECTSKILL but found the end of the file");
}

TEST_F(SkillLanguage, SkillDefinedTwiceAcrossFilesAndUnknownSkill) {
  library_.load_text("STARTSKILL a\nENDSKILL\n", "one.skl");
  EXPECT_THROW(
      {
        try {
          library_.load_text("\nSTARTSKILL a\nENDSKILL\n", "two.skl");
        } catch (const SkillError& e) {
          EXPECT_STREQ(e.what(), "two.skl:2: skill 'a' defined twice (first at one.skl:1)");
          throw;
        }
      },
      SkillError);
  EXPECT_TRUE(library_.has("a"));
  EXPECT_FALSE(library_.has("b"));
  try {
    library_.get("b");
    FAIL() << "no error";
  } catch (const SkillError& e) {
    EXPECT_STREQ(e.what(), "unknown skill 'b' (known: a)");
  }
  try {
    library_.load_file("/nonexistent/x.skl");
    FAIL() << "no error";
  } catch (const SkillError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.skl: cannot read the skill file");
  }
}

TEST(SkillFiles, StandLoadsForEveryTypeWithItsParameters) {
  for (int type = 0; type <= 4; ++type) {
    SCOPED_TRACE(type);
    const robot::RobotModel m = robot::load_nao(type);
    const Parameters p = load_agent_parameters(type);
    SkillLibrary lib(m, p);
    lib.load_file(skills_dir() / "stand.skl");
    const Skill& s = lib.get("stand");
    ASSERT_EQ(s.keyframes.size(), 1u);
    double knee = 0.0;
    for (const auto& op : s.keyframes[0].ops) {
      if (op.kind == SkillOp::Kind::IncTarget && op.joint == m.joint_by_effector("lle4")) knee = op.value;
    }
    EXPECT_NEAR(knee, p.get("motion.stand.knee_pitch_deg") * kRad, 1e-12);
    EXPECT_LT(knee, 0.0);  // bent
  }
}

}  // namespace
}  // namespace kicklab::agent
