// MotionManager on the embedded simulator: every robot type holds the stand skill for 10 s (upright, torso
// height steady, feet on the ground) while the head scans; a skill plays to its end before the stand
// returns.
#include "agent/motion/motion_manager.hpp"
#include "agent/motion/walk/walk_sets.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "agent/core/parameters.hpp"
#include "motion_scene.hpp"
#include "robot/kinematics.hpp"

namespace kicklab::agent {
namespace {

using motion_test::kDegPerRad;

struct Robot {
  explicit Robot(int type)
      : model(robot::load_nao(type)), params(load_agent_parameters(type)), skills(model, params) {
    skills.load_file(skills_dir() / "stand.skl");
  }
  robot::RobotModel model;
  Parameters params;
  SkillLibrary skills;
};

class Stand : public ::testing::TestWithParam<int> {};

TEST_P(Stand, EveryTypeHoldsTheCrouchFor10Seconds) {
  const int type = GetParam();
  Robot r(type);
  MotionManager motion(r.model, r.params, r.skills, walk::load_walk_sets(0));
  MotionRequest request;  // Stand, head scanning
  motion_test::MotionScene scene(r.model, [&](const BodyState& body, const GameInfo& game) {
    motion.update(request, body, game);
    return motion.velocities();
  });
  const std::size_t lfoot = r.model.body_by_name("lfoot"), rfoot = r.model.body_by_name("rfoot");
  const std::size_t he1 = r.model.joint_by_effector("he1");
  const std::size_t lle4 = r.model.joint_by_effector("lle4");
  // Torso heights the model predicts on flat ground: straight legs, and the posture the robot ends in.
  const std::vector<double> zeros(r.model.joints.size(), 0.0);
  const double straight_height =
      -robot::lowest_collider_z(r.model, robot::forward_kinematics(r.model, zeros));
  double max_tilt = 0, min_z = 1e9, max_z = -1e9, max_foot_z = 0, min_yaw = 0, max_yaw = 0, knee = 0;
  const double settle_s = 1.0, total_s = 10.0;
  for (int i = 0; i < static_cast<int>(std::lround(total_s / 0.02)); ++i) {
    scene.cycle();
    if (i * 0.02 < settle_s) continue;
    const Eigen::Isometry3d torso = scene.world().torso_pose(scene.robot());
    max_tilt = std::max(max_tilt, motion_test::torso_tilt(torso));
    min_z = std::min(min_z, torso.translation().z());
    max_z = std::max(max_z, torso.translation().z());
    for (std::size_t foot : {lfoot, rfoot}) {
      max_foot_z = std::max(max_foot_z, scene.world().body_pose(scene.robot(), foot).translation().z());
    }
    const double yaw = scene.world().joint_angle(scene.robot(), he1) * kDegPerRad;
    min_yaw = std::min(min_yaw, yaw);
    max_yaw = std::max(max_yaw, yaw);
    knee = scene.world().joint_angle(scene.robot(), lle4) * kDegPerRad;
  }
  std::vector<double> final_angles(r.model.joints.size());
  for (std::size_t j = 0; j < final_angles.size(); ++j)
    final_angles[j] = scene.world().joint_angle(scene.robot(), j);
  const double crouch_height =
      -robot::lowest_collider_z(r.model, robot::forward_kinematics(r.model, final_angles));
  std::printf(
      "type %d: tilt max %.2f deg, torso z %.4f..%.4f m (band %.4f, FK of the posture %.4f), foot z max %.4f "
      "m, "
      "knee %.1f deg, head yaw %.1f..%.1f deg\n",
      type, max_tilt * kDegPerRad, min_z, max_z, max_z - min_z, crouch_height, max_foot_z, knee, min_yaw,
      max_yaw);
  EXPECT_EQ(motion.playing(), "stand");
  EXPECT_FALSE(motion.busy());
  EXPECT_LT(max_tilt * kDegPerRad, 5.0);
  EXPECT_LT(max_z - min_z, 0.01);            // steady: no sinking, no bouncing
  EXPECT_LT(max_z, straight_height - 0.01);  // crouched: lower than the straight-legged robot
  EXPECT_NEAR(min_z, crouch_height, 0.01);   // standing on its soles: not fallen, not kneeling
  EXPECT_LT(max_foot_z, 0.05);               // both feet on the ground
  EXPECT_NEAR(knee, r.params.get("motion.stand.knee_pitch_deg"), 3.0);
  const double amplitude = r.params.get("motion.head_scan.amplitude_deg");
  EXPECT_NEAR(max_yaw, amplitude, 5.0);
  EXPECT_NEAR(min_yaw, -amplitude, 5.0);
}

INSTANTIATE_TEST_SUITE_P(Types, Stand, ::testing::Values(0, 1, 2, 3, 4));

TEST(MotionManager, SkillPlaysToItsEndThenTheStandReturns) {
  Robot r(0);
  r.skills.load_text(R"(STARTSKILL wave
STARTSTATE
  settar rae1 -90 he1 30 end
  wait 0.4 end
ENDSTATE
STARTSTATE
  settar rae1 0 end
  wait 0.4 end
ENDSTATE
ENDSKILL
)",
                     "wave.skl");
  MotionManager motion(r.model, r.params, r.skills, walk::load_walk_sets(0));
  MotionRequest request;
  int cycle = 0;
  std::vector<std::string> playing;
  motion_test::MotionScene scene(r.model, [&](const BodyState& body, const GameInfo& game) {
    // 1 s standing, then "wave" asked once; Stand again from the next cycle on.
    ++cycle;
    request.kind = cycle == 50 ? MotionRequest::Kind::Skill : MotionRequest::Kind::Stand;
    request.skill = "wave";
    motion.update(request, body, game);
    playing.emplace_back(motion.playing());
    return motion.velocities();
  });
  const std::size_t rae1 = r.model.joint_by_effector("rae1");
  const std::size_t he1 = r.model.joint_by_effector("he1");
  double min_arm = 0, max_head = 0;
  for (int i = 0; i < 150; ++i) {
    scene.cycle();
    if (cycle >= 50 && cycle < 90) {
      min_arm = std::min(min_arm, scene.world().joint_angle(scene.robot(), rae1) * kDegPerRad);
      max_head = std::max(max_head, scene.world().joint_angle(scene.robot(), he1) * kDegPerRad);
    }
  }
  ASSERT_GE(playing.size(), 100u);
  EXPECT_EQ(playing[48], "stand");
  // 0.8 s = 40 cycles of wave although Stand was asked for from the next cycle on.
  for (int c = 50; c < 90; ++c) EXPECT_EQ(playing[c - 1], "wave") << c;
  EXPECT_EQ(playing[90], "stand");
  EXPECT_LT(min_arm, -80.0);  // the arm went up
  EXPECT_GT(max_head, 25.0);  // the skill's head target won over the scan
  const Eigen::Isometry3d torso = scene.world().torso_pose(scene.robot());
  EXPECT_LT(motion_test::torso_tilt(torso) * kDegPerRad, 5.0);
}

TEST(MotionManager, HeldHeadAnglesAndZeroOdometry) {
  Robot r(1);
  MotionManager motion(r.model, r.params, r.skills, walk::load_walk_sets(0));
  MotionRequest request;
  request.head_scan = false;
  request.head_yaw = 0.5;
  request.head_pitch = -0.3;
  motion_test::MotionScene scene(r.model, [&](const BodyState& body, const GameInfo& game) {
    motion.update(request, body, game);
    EXPECT_EQ(motion.odometry().translation.norm(), 0.0);
    EXPECT_EQ(motion.odometry().rotation, 0.0);
    return motion.velocities();
  });
  for (int i = 0; i < 50; ++i) scene.cycle();
  EXPECT_NEAR(scene.world().joint_angle(scene.robot(), r.model.joint_by_effector("he1")), 0.5, 0.02);
  EXPECT_NEAR(scene.world().joint_angle(scene.robot(), r.model.joint_by_effector("he2")), -0.3, 0.02);
}

}  // namespace
}  // namespace kicklab::agent

namespace kicklab::agent {
namespace {

// Without the simulator: which skill plays when requests change (the angles do not matter here).
TEST(MotionManager, ASkillIsNotCutShortButTheStandGivesWayAtOnce) {
  Robot r(0);
  r.skills.load_text(
      "STARTSKILL a\nSTARTSTATE\nsettar lle3 10 end\nwait 0.1 end\nENDSTATE\nENDSKILL\n"
      "STARTSKILL b\nSTARTSTATE\nsettar lle3 20 end\nwait 0.1 end\nENDSTATE\nENDSKILL\n",
      "ab.skl");
  MotionManager motion(r.model, r.params, r.skills, walk::load_walk_sets(0));
  BodyState body;
  body.joint_angles.assign(r.model.joints.size(), 0.0);
  GameInfo game;
  MotionRequest stand, a, b;
  a.kind = b.kind = MotionRequest::Kind::Skill;
  a.skill = "a";
  b.skill = "b";
  motion.update(stand, body, game);
  EXPECT_EQ(motion.playing(), "stand");
  motion.update(stand, body, game);
  motion.update(stand, body, game);
  EXPECT_FALSE(motion.busy());   // the stand's 0.04 s are over: held
  body.fall = FallState::Front;  // e.g. the behaviour's get-up
  motion.update(a, body, game);
  EXPECT_EQ(motion.playing(), "a");
  EXPECT_TRUE(motion.busy());
  // b and Stand are asked while a plays: a keeps its 0.1 s (5 cycles).
  for (int i = 0; i < 4; ++i) {
    motion.update(i % 2 == 0 ? b : stand, body, game);
    EXPECT_EQ(motion.playing(), "a") << i;
  }
  motion.update(b, body, game);
  EXPECT_EQ(motion.playing(), "a");
  EXPECT_FALSE(motion.busy());
  motion.update(b, body, game);
  EXPECT_EQ(motion.playing(), "b");
  EXPECT_NEAR(motion.joints().target[r.model.joint_by_effector("lle3")], 20.0 / kDegPerRad, 1e-12);
  // A stand that is still playing gives way too.
  for (int i = 0; i < 6; ++i) motion.update(stand, body, game);
  EXPECT_EQ(motion.playing(), "stand");
  motion.update(stand, body, game);
  EXPECT_TRUE(motion.busy());
  motion.update(a, body, game);
  EXPECT_EQ(motion.playing(), "a");
}

// A skill asked for while walking waits for the walk's stopping steps and cool-down; an urgent one (the
// goalie's dive) starts in the very next cycle.
TEST(MotionManager, AnUrgentSkillInterruptsTheWalkAtOnce) {
  Robot r(0);
  r.skills.load_text("STARTSKILL a\nSTARTSTATE\nsettar lle3 10 end\nwait 0.1 end\nENDSTATE\nENDSKILL\n", "a.skl");
  for (const bool urgent : {false, true}) {
    MotionManager motion(r.model, r.params, r.skills, walk::load_walk_sets(0));
    BodyState body;
    body.joint_angles.assign(r.model.joints.size(), 0.0);
    GameInfo game;
    MotionRequest walk;
    walk.kind = MotionRequest::Kind::Walk;
    walk.walk = WalkCommand{1.0, 0.0, 0.0, "initial"};
    for (int i = 0; i < 50; ++i) motion.update(walk, body, game);  // 1 s of walking
    ASSERT_TRUE(motion.status().stepping);
    MotionRequest a;
    a.kind = MotionRequest::Kind::Skill;
    a.skill = "a";
    a.urgent = urgent;
    int cycles = 0;
    while (motion.playing() != "a" && cycles < 200) {
      motion.update(a, body, game);
      ++cycles;
    }
    std::printf("%s skill started after %d cycles of walking\n", urgent ? "urgent" : "plain", cycles);
    if (urgent) {
      EXPECT_EQ(cycles, 1);
    } else {
      EXPECT_GE(cycles, 25);  // the 0.5 s cool-down at least
      EXPECT_LT(cycles, 200);
    }
  }
}

TEST(MotionManager, MissingStandSkillIsAnErrorAtConstruction) {
  const robot::RobotModel model = robot::load_nao(0);
  const Parameters params = load_agent_parameters(0);
  SkillLibrary empty(model, params);
  EXPECT_THROW(MotionManager(model, params, empty, walk::load_walk_sets(0)), SkillError);
}

}  // namespace
}  // namespace kicklab::agent
