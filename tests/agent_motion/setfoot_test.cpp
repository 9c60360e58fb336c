// setfoot: a foot pose in the torso frame becomes leg joint targets through robot::solve_leg_ik; mirrored
// it solves the other leg for the mirrored pose; an unreachable pose is an error naming the macro.
#include <gtest/gtest.h>

#include <numbers>

#include "agent/core/parameters.hpp"
#include "agent/motion/skill.hpp"
#include "robot/kinematics.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

TEST(SetFoot, FootPoseOfTheStandGivesTheStandAnglesOnBothLegs) {
  for (int type = 0; type <= 4; ++type) {
    SCOPED_TRACE(type);
    const robot::RobotModel m = robot::load_nao(type);
    std::vector<double> angles(m.joints.size(), 0.0);
    for (const char* side : {"l", "r"}) {
      angles[m.joint_by_effector(std::string(side) + "le3")] = 19 * kRad;
      angles[m.joint_by_effector(std::string(side) + "le4")] = -40 * kRad;
      angles[m.joint_by_effector(std::string(side) + "le5")] = 20 * kRad;
    }
    const auto poses = robot::forward_kinematics(m, angles);
    const Eigen::Vector3d p = poses[m.body_by_name("lfoot")].translation();
    Parameters params;
    params.declare("x", p.x());
    params.declare("y", p.y());
    params.declare("z", p.z());
    SkillLibrary lib(m, params);
    // The sole pitches 19 - 40 + 20 = -1 deg about x.
    lib.load_text(
        "STARTSKILL f\nSTARTSTATE\nsetfoot LEG_LEFT $x $y $z 0 -1 0 end\nENDSTATE\nENDSKILL\n"
        "REFLECTSKILL f g\n",
        "f.skl");
    for (const char* name : {"f", "g"}) {
      const auto& ops = lib.get(name).keyframes[0].ops;
      ASSERT_EQ(ops.size(), 6u);
      for (const auto& op : ops) {
        EXPECT_EQ(op.kind, SkillOp::Kind::SetTarget);
        const std::string& e = m.joints[op.joint].effector;
        EXPECT_EQ(e[0], name[0] == 'f' ? 'l' : 'r') << e;
        EXPECT_NEAR(op.value, angles[op.joint], 0.1 * kRad) << name << " " << e;
      }
    }
  }
}

TEST(SetFoot, UnreachablePoseIsAnErrorNamingTheMacro) {
  const robot::RobotModel m = robot::load_nao(0);
  Parameters params;
  SkillLibrary lib(m, params);
  try {
    lib.load_text("STARTSKILL f\nSTARTSTATE\n  setfoot LEG_LEFT 0.05 0 -0.8 0 0 0 end\nENDSTATE\nENDSKILL\n",
                  "f.skl");
    FAIL() << "no error";
  } catch (const SkillError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("f.skl:3:3: setfoot target unreachable: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace kicklab::agent
