// STARTCURVE in the skill language: what it reads, its errors (file:line:col), its mirror, and the skill
// player following it through leg IK; IkKicks' list and its reachability test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "agent/core/parameters.hpp"
#include "agent/motion/ik_kicks.hpp"
#include "agent/motion/joint_request.hpp"
#include "agent/motion/skill.hpp"
#include "agent/motion/skill_player.hpp"
#include "robot/leg_ik.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

struct Fixture {
  robot::RobotModel model = robot::load_nao(0);
  Parameters params = load_agent_parameters(0);
};

const char* kCurveSkill = R"(STARTSKILL swing
STARTSTATE
  settar EFF_RL3 10 end
  STARTCURVE LEG_RIGHT
    controlpoint 0.01 -0.15 0.03 2 -4 6 end
    controlpoint 0 ( -0.05 - 0.02 ) 0.02 0 0 0 end
    controlpoint -0.01 0.11 0.01 4 0 -6 end
  ENDCURVE
  wait 0.4 end
ENDSTATE
ENDSKILL
REFLECTSKILL swing swing_mirrored
)";

std::string error_of(const Fixture& f, const std::string& text) {
  SkillLibrary lib(f.model, f.params);
  try {
    lib.load_text(text, "test.skl");
  } catch (const SkillError& e) {
    return e.what();
  }
  return "";
}

TEST(CurveLanguage, ReadsTheControlPointsInSiUnitsAndTheReleasesConvention) {
  Fixture f;
  SkillLibrary lib(f.model, f.params);
  lib.load_text(kCurveSkill, "test.skl");
  const Keyframe& k = lib.get("swing").keyframes.at(0);
  ASSERT_TRUE(k.curve.has_value());
  EXPECT_EQ(k.curve->leg, robot::LegSide::Right);
  EXPECT_EQ(k.curve->where, "test.skl:4:3");
  EXPECT_DOUBLE_EQ(k.wait, 0.4);
  EXPECT_EQ(k.ops.size(), 1u);  // the settar; the curve is followed by the player
  // Point 0 relative to the ball, points 1.. relative to point 0; angles in rad.
  const Eigen::Isometry3d p0 = k.curve->curve.relative_to_ball(0.0);
  const Eigen::Isometry3d p1 = k.curve->curve.relative_to_ball(0.5);
  const Eigen::Isometry3d p2 = k.curve->curve.relative_to_ball(1.0);
  EXPECT_LT((p0.translation() - Eigen::Vector3d(0.01, -0.15, 0.03)).norm(), 1e-12);
  EXPECT_LT((p1.translation() - Eigen::Vector3d(0.01, -0.22, 0.05)).norm(), 1e-12);
  EXPECT_LT((p2.translation() - Eigen::Vector3d(0.0, -0.04, 0.04)).norm(), 1e-12);
  EXPECT_LT((p0.linear() - ik_kick::foot_rotation(Eigen::Vector3d(2, -4, 6) * kRad)).norm(), 1e-12);
  EXPECT_LT((p2.linear() - ik_kick::foot_rotation(Eigen::Vector3d(4, 0, -6) * kRad)).norm(), 1e-12);
}

TEST(CurveLanguage, ReflectskillMirrorsTheCurveOntoTheOtherLeg) {
  Fixture f;
  SkillLibrary lib(f.model, f.params);
  lib.load_text(kCurveSkill, "test.skl");
  const Keyframe& a = lib.get("swing").keyframes.at(0);
  const Keyframe& b = lib.get("swing_mirrored").keyframes.at(0);
  ASSERT_TRUE(b.curve.has_value());
  EXPECT_EQ(b.curve->leg, robot::LegSide::Left);
  // x, roll and yaw negated: the pose is the mirror image M P M (M = diag(-1, 1, 1)) at every t.
  const Eigen::Matrix3d m = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  for (double t : {0.0, 0.3, 0.5, 0.8, 1.0}) {
    const Eigen::Isometry3d pa = a.curve->curve.relative_to_ball(t);
    const Eigen::Isometry3d pb = b.curve->curve.relative_to_ball(t);
    EXPECT_LT((pb.translation() - m * pa.translation()).norm(), 1e-12) << t;
    EXPECT_LT((pb.linear() - m * pa.linear() * m).norm(), 1e-12) << t;
  }
}

TEST(CurveLanguage, ErrorsNameFileLineAndColumn) {
  Fixture f;
  const std::string head = "STARTSKILL s\nSTARTSTATE\n  STARTCURVE LEG_RIGHT\n";
  const std::string point = "    controlpoint 0 0 0 0 0 0 end\n";
  const std::string tail = "  ENDCURVE\n  wait 0.3 end\nENDSTATE\nENDSKILL\n";
  // A control point without its 'end': the next word is where it is expected.
  EXPECT_EQ(error_of(f, head + point + "    controlpoint 0 0 0 0 0 0\n" + point + tail),
            "test.skl:6:5: expected 'end' after controlpoint's six values (x y z roll pitch yaw) but found "
            "'controlpoint'");
  EXPECT_EQ(error_of(f, head + point + point + tail),
            "test.skl:6:3: a curve needs at least 3 control points, this one has 2");
  EXPECT_EQ(error_of(f, head + point + point + point + point + point + point + tail),
            "test.skl:9:5: a curve has at most 5 control points");
  EXPECT_EQ(error_of(f, "STARTSKILL s\nSTARTSTATE\n  STARTCURVE ARM_LEFT\n" + point + tail),
            "test.skl:3:14: expected LEG_LEFT or LEG_RIGHT after STARTCURVE but found 'ARM_LEFT'");
  EXPECT_EQ(error_of(f, head + point + point + point + "  wait 0.3 end\nENDSTATE\nENDSKILL\n"),
            "test.skl:7:3: expected 'controlpoint' or ENDCURVE in the curve started at test.skl:3:3 but found "
            "'wait'");
  EXPECT_EQ(error_of(f, head + point + point + point + "  ENDCURVE\nENDSTATE\nENDSKILL\n"),
            "test.skl:3:3: a keyframe with a curve needs a wait > 0 (the curve's duration)");
  EXPECT_EQ(error_of(f, head + "    controlpoint 0 0 $nope 0 0 0 end\n" + point + point + tail),
            "test.skl:4:22: unknown parameter '$nope'");
}

TEST(CurvePlayer, FollowsTheCurveRelativeToTheBallThroughLegIk) {
  Fixture f;
  SkillLibrary lib(f.model, f.params);
  lib.load_dir(skills_dir());
  lib.load_text(kCurveSkill, "test.skl");
  const Skill& swing = lib.get("swing");
  const Eigen::Vector2d ball(0.06, 0.12);  // the whole test curve within reach
  std::vector<double> angles(f.model.joints.size(), 0.0);
  for (const auto& op : lib.get("stand").keyframes[0].ops) {
    if (op.kind == SkillOp::Kind::IncTarget) angles[op.joint] += op.value;
  }
  SkillPlayer player;
  JointRequest request;
  player.set_ball(ball);
  player.start(swing, angles, request);
  ASSERT_TRUE(player.following_curve());
  const auto left = robot::leg_joints(f.model, robot::LegSide::Left);
  const auto right = robot::leg_joints(f.model, robot::LegSide::Right);
  std::array<double, 6> support{}, kicking{};
  for (int i = 0; i < 6; ++i) support[i] = request.target[left[i]];
  const Eigen::Isometry3d ground = ik_kick::ground_in_torso(f.model, robot::LegSide::Left, support);
  const double dt = 0.02;
  double elapsed = 0.0;
  Eigen::Vector2d anchor = ball;
  int reached = 0;
  // The last cycle ends the skill (nothing left to follow).
  for (int cycle = 1; cycle < 20; ++cycle) {
    // The ball estimate moves 1 mm a cycle: followed while t < 0.8, then the anchor stays.
    const Eigen::Vector2d seen = ball + Eigen::Vector2d(0.0, 0.001 * cycle);
    player.set_ball(seen);
    player.execute(dt, request);
    elapsed += dt;
    const double t = std::min(elapsed / 0.4, 1.0);
    if (t < 0.8) anchor = seen;
    const Eigen::Isometry3d want = swing.keyframes[0].curve->curve.in_torso(t, ground, anchor);
    EXPECT_LT((player.curve_target().translation() - want.translation()).norm(), 1e-12) << "cycle " << cycle;
    if (!robot::solve_leg_ik(f.model, robot::LegSide::Right, want).reachable) continue;
    ++reached;
    for (int i = 0; i < 6; ++i) kicking[i] = request.target[right[i]];
    const Eigen::Isometry3d foot = robot::leg_foot_pose(f.model, robot::LegSide::Right, kicking);
    EXPECT_LT((foot.translation() - want.translation()).norm(), 1e-4) << "cycle " << cycle;
    EXPECT_LT((foot.linear() - want.linear()).norm(), 1e-3) << "cycle " << cycle;
  }
  EXPECT_GE(reached, 10);  // the poses within the leg's reach (the others get the nearest clamped solution)
  // Without a ball the curve is skipped: the leg holds its targets.
  SkillPlayer blind;
  JointRequest r2;
  blind.start(swing, angles, r2);
  EXPECT_FALSE(blind.following_curve());
}

TEST(IkKicks, ListsTheDirectionalKicksOfBothFeet) {
  Fixture f;
  SkillLibrary lib(f.model, f.params);
  lib.load_dir(skills_dir());
  const IkKicks kicks(f.model, lib, f.params);
  EXPECT_GE(kicks.kicks().size(), 14u);
  const auto& fr = kicks.get("forward_right");
  const auto& fl = kicks.get("forward_left");
  EXPECT_EQ(fr.leg, robot::LegSide::Right);
  EXPECT_EQ(fl.leg, robot::LegSide::Left);
  EXPECT_DOUBLE_EQ(fl.ball_offset.x(), -fr.ball_offset.x());
  EXPECT_DOUBLE_EQ(kicks.get("in45_right").direction, 45 * kRad);
  EXPECT_DOUBLE_EQ(kicks.get("in45_left").direction, -45 * kRad);
  EXPECT_DOUBLE_EQ(kicks.get("behind_left").direction, 180 * kRad);
  EXPECT_THROW(kicks.get("bicycle"), SkillError);
}

// The paper's "> 90% of the trajectory reachable" test: at the kick's own offset most of the curve is within
// the leg's reach (all of it for the kicks whose waypoints stay inside the joint limits), and half a metre
// away hardly any.
TEST(IkKicks, ReachableAtItsOffsetAndNotHalfAMetreAway) {
  Fixture f;
  SkillLibrary lib(f.model, f.params);
  lib.load_dir(skills_dir());
  const IkKicks kicks(f.model, lib, f.params);
  for (const auto& k : kicks.kicks()) {
    const double at = kicks.reachable_fraction(k.name, k.ball_offset);
    const bool full = k.name.starts_with("forward") || k.name.starts_with("in90") ||
                      k.name.starts_with("out90") || k.name.starts_with("out45") || k.name.starts_with("side");
    if (full) {
      EXPECT_DOUBLE_EQ(at, 1.0) << k.name;
    } else {
      EXPECT_GE(at, 0.6) << k.name;
    }
    const Eigen::Vector2d away = k.ball_offset + 0.5 * Eigen::Vector2d(std::cos(k.direction + std::numbers::pi / 2),
                                                                        std::sin(k.direction + std::numbers::pi / 2));
    EXPECT_LT(kicks.reachable_fraction(k.name, away), 0.5) << k.name;
    EXPECT_LT(kicks.reachable_fraction(k.name, k.ball_offset + Eigen::Vector2d(0.0, 0.5)), 0.5) << k.name;
  }
}

}  // namespace
}  // namespace kicklab::agent
