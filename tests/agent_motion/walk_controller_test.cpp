// The walk's integration (WalkController) without the simulator: a standing walk asks the legs for the
// engine's standing feet exactly (FK of the targets, leaned by torso_pitch), the arms for the mirrored posture, a set change
// blends over walk.set_blend_s, every cycle of each set's gait is within a centimetre of the leg IK's reach for every type,
// and an unknown set is an error naming it.
#include "agent/motion/walk_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "agent/core/parameters.hpp"
#include "agent/motion/skill.hpp"
#include "robot/leg_ik.hpp"

namespace kicklab::agent {
namespace {

constexpr double kCycle = 0.02;

struct Fixture {
  explicit Fixture(int type)
      : model(robot::load_nao(type)), params(load_agent_parameters(type)),
        walker(model, params, walk::load_walk_sets(type)) {
    request.resize(model.joints.size());
    body.joint_angles.assign(model.joints.size(), 0.0);
  }
  robot::RobotModel model;
  Parameters params;
  WalkController walker;
  JointRequest request;
  BodyState body;
};

TEST(WalkController, StandingTargetsAreTheEnginesStandingFeet) {
  Fixture f(0);
  f.walker.update(WalkCommand{}, f.body, kCycle, f.request);
  EXPECT_FALSE(f.walker.walking());
  const auto left = robot::leg_joints(f.model, robot::LegSide::Left);
  std::array<double, 6> angles{};
  for (std::size_t i = 0; i < 6; ++i) {
    angles[i] = f.request.target[left[i]];
    EXPECT_TRUE(f.request.active[left[i]]);
    EXPECT_DOUBLE_EQ(f.request.scale[left[i]], f.walker.params().joint_scale);
  }
  const Eigen::Isometry3d foot = robot::leg_foot_pose(f.model, robot::LegSide::Left, angles);
  // The engine's standing foot, leaned by the set's torso_pitch (no feedback while standing).
  const Eigen::Isometry3d expected =
      Eigen::Isometry3d(Eigen::AngleAxisd(-f.walker.params().torso_pitch, Eigen::Vector3d::UnitX())) *
      f.walker.output().left_foot;
  EXPECT_NEAR((foot.translation() - expected.translation()).norm(), 0.0, 1e-9);
  // The hip yaw-pitch is held at the groin angle, so the foot's yaw is free: the sole's normal must match.
  const Eigen::Vector3d normal = foot.rotation().col(2), expected_normal = expected.rotation().col(2);
  EXPECT_NEAR(std::acos(std::min(1.0, normal.dot(expected_normal))), 0.0, 1e-6);
}

TEST(WalkController, ArmsHoldTheMirroredPosture) {
  Fixture f(0);
  f.walker.update(WalkCommand{1.0, 0.0, 0.0, "initial"}, f.body, kCycle, f.request);
  const double pitch = f.params.get("walk.arm.shoulder_pitch_deg") * M_PI / 180.0;
  EXPECT_NEAR(f.request.target[f.model.joint_by_effector("lae1")], pitch, 1e-12);
  // Shoulder pitch axes are the same on both sides: the mirror keeps the sign.
  EXPECT_NEAR(f.request.target[f.model.joint_by_effector("rae1")], pitch, 1e-12);
  EXPECT_TRUE(f.request.active[f.model.joint_by_effector("rae4")]);
}

TEST(WalkController, ASetChangeBlendsOverTheBlendTime) {
  Fixture f(0);
  const double blend = f.params.get("walk.set_blend_s");
  ASSERT_GT(blend, 0.0);
  const walk::WalkParams initial = walk::load_walk_sets(0).at("initial");
  const walk::WalkParams sprint = walk::load_walk_sets(0).at("sprint");
  ASSERT_NE(initial.max_step_size_x, sprint.max_step_size_x);
  WalkCommand command{1.0, 0.0, 0.0, "initial"};
  for (int i = 0; i < 10; ++i) f.walker.update(command, f.body, kCycle, f.request);
  command.set = "sprint";
  const int cycles = static_cast<int>(std::lround(blend / kCycle));
  double previous = f.walker.params().max_step_size_x;
  for (int i = 1; i < cycles; ++i) {
    f.walker.update(command, f.body, kCycle, f.request);
    const double now = f.walker.params().max_step_size_x;
    // Strictly between the two sets, moving monotonically toward the new one.
    EXPECT_GT((now - previous) * (sprint.max_step_size_x - initial.max_step_size_x), 0.0) << i;
    EXPECT_GT(std::abs(sprint.max_step_size_x - now), 1e-9) << i;
    previous = now;
  }
  for (int i = 0; i < 3; ++i) f.walker.update(command, f.body, kCycle, f.request);
  EXPECT_DOUBLE_EQ(f.walker.params().max_step_size_x, sprint.max_step_size_x);
  EXPECT_EQ(f.walker.set(), "sprint");
}

// The release's direct joint gains (balance_*): with the torso leaning, both legs' hip pitch and knee move by
// their gain times the pitch, hip roll and ankle roll by theirs times the roll, on top of the same targets
// without them; only while walking.
TEST(WalkController, BalanceGainsOffsetTheLegJointsByTheLean) {
  const auto targets = [](double gain, bool walk) {
    walk::WalkSets sets = walk::load_walk_sets(0);
    walk::WalkParams& p = sets.at("initial");
    p.balance_hip_pitch = gain;
    p.balance_knee_pitch = -2.0 * gain;
    p.balance_hip_roll = 3.0 * gain;
    p.balance_ankle_roll = -gain;
    // No COM feedback: it measures the previous targets, which the gains change.
    p.pid_com_x = p.pid_com_y = p.pid_arm_x = p.pid_arm_y = 0.0;
    p.max_normal_com_error = 1e3;
    p.max_acceptable_com_error = 2e3;
    const robot::RobotModel model = robot::load_nao(0);
    WalkController walker(model, load_agent_parameters(0), sets);
    JointRequest request;
    request.resize(model.joints.size());
    BodyState body;
    body.joint_angles.assign(model.joints.size(), 0.0);
    body.up = Eigen::Vector3d(-0.05, -0.1, 1.0).normalized();  // leaning forward and right
    const WalkCommand command = walk ? WalkCommand{1.0, 0.0, 0.0, "initial"} : WalkCommand{};
    for (int i = 0; i < 5; ++i) walker.update(command, body, kCycle, request);
    return request.target;
  };
  const robot::RobotModel model = robot::load_nao(0);
  const double pitch = std::atan2(0.1, 1.0), roll = std::atan2(0.05, 1.0);
  const std::vector<double> plain = targets(0.0, true), balanced = targets(0.4, true);
  for (const robot::LegSide side : {robot::LegSide::Left, robot::LegSide::Right}) {
    const auto leg = robot::leg_joints(model, side);
    EXPECT_NEAR(balanced[leg[0]] - plain[leg[0]], 0.0, 1e-12);
    EXPECT_NEAR(balanced[leg[1]] - plain[leg[1]], 1.2 * roll, 1e-9);
    EXPECT_NEAR(balanced[leg[2]] - plain[leg[2]], 0.4 * pitch, 1e-9);
    EXPECT_NEAR(balanced[leg[3]] - plain[leg[3]], -0.8 * pitch, 1e-9);
    EXPECT_NEAR(balanced[leg[4]] - plain[leg[4]], 0.0, 1e-12);
    EXPECT_NEAR(balanced[leg[5]] - plain[leg[5]], -0.4 * roll, 1e-9);
  }
  // Standing: no feedback.
  const std::vector<double> stand_plain = targets(0.0, false), stand_balanced = targets(0.4, false);
  for (std::size_t j = 0; j < stand_plain.size(); ++j) EXPECT_DOUBLE_EQ(stand_plain[j], stand_balanced[j]) << j;
}

TEST(WalkController, EveryGaitOfEverySetIsWithinReachForEveryType) {
  constexpr double kMaxReachError = 0.01;  // m
  double worst = 0.0;
  for (int type = 0; type < 5; ++type) {
    for (const char* set : {"initial", "sprint", "positioning"}) {
      for (const WalkCommand& command : {WalkCommand{1, 0, 0, set}, WalkCommand{-1, 0, 0, set},
                                        WalkCommand{0, 1, 0, set}, WalkCommand{0, -1, 0, set},
                                        WalkCommand{0, 0, 1, set}, WalkCommand{0, 0, -1, set},
                                        WalkCommand{1, 1, 1, set}, WalkCommand{-1, -1, -1, set}}) {
        Fixture f(type);
        for (int i = 0; i < 200; ++i) f.walker.update(command, f.body, kCycle, f.request);
        // Some gaits ask for a foot a little beyond reach at the end of a long step (the joints then get the
        // nearest solution); never by more than a centimetre.
        EXPECT_LT(f.walker.max_ik_error(), kMaxReachError)
            << "type " << type << " set " << set << " command " << command.forward << " " << command.side
            << " " << command.turn << ": " << f.walker.unreachable_cycles() << " of 200 cycles out of reach";
        worst = std::max(worst, f.walker.max_ik_error());
      }
    }
  }
  std::printf("worst foot target out of reach by %.4f m\n", worst);
}

TEST(WalkController, AnUnknownSetIsAnErrorNamingIt) {
  Fixture f(0);
  try {
    f.walker.update(WalkCommand{1.0, 0.0, 0.0, "moonwalk"}, f.body, kCycle, f.request);
    FAIL() << "an unknown set was accepted";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("moonwalk"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("initial"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kicklab::agent
