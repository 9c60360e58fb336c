// Localization from synthetic perceptions (the simulator's vision code with noise off, then on).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "agent/world/field_model.hpp"
#include "agent/world/localizer.hpp"
#include "agent/world/vision_processor.hpp"
#include "agent/world/world_model.hpp"
#include "synthetic.hpp"

namespace kicklab::agent_test {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FieldModel, DefaultFileHasTheServersLandmarksAndLines) {
  const agent::FieldModel f = agent::load_default_field_model();
  EXPECT_EQ(f.landmarks.size(), 8u);
  EXPECT_EQ(f.lines.size(), 21u);  // 5 long lines + 6 penalty-area segments + 10 chords
  ASSERT_NE(f.landmark("G2R"), nullptr);
  EXPECT_DOUBLE_EQ(f.landmark("G2R")->position.y(), -1.05);
  EXPECT_DOUBLE_EQ(f.landmark("G2R")->position.z(), 0.8);
  EXPECT_EQ(f.landmark("X9"), nullptr);
}

TEST(FieldModel, UnknownKeyIsAnErrorNamingIt) {
  const auto file = testing::TempDir() + "field_bad.toml";
  {
    std::FILE* out = std::fopen(file.c_str(), "w");
    std::fputs("[field]\nlength = 30\nwidth = 20\ngoal_width = 2.1\ngoal_height = 0.8\npenalty_length = 1.8\n"
               "penalty_width = 6\ncenter_radius = 2\nball_radius = 0.042\nlenght = 3\n", out);
    std::fclose(out);
  }
  try {
    agent::load_field_model(file);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("lenght"), std::string::npos) << e.what();
  }
}

// Vision in the ground frame matches the geometry: a flag's seen ground position is where it is relative
// to the torso.
TEST(VisionProcessor, FlagsLandWhereTheyAreInTheGroundFrame) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 1);
  const SyntheticPose pose{-5.0, 2.0, 0.3, 0.4};
  wm.update(w.perceive(pose, 0.02), {});
  ASSERT_TRUE(wm.vision().seen);
  ASSERT_GE(wm.vision().landmarks.size(), 2u);
  agent::SelfPose truth;
  truth.position = {pose.x, pose.y};
  truth.heading = pose.heading;
  for (const agent::SeenLandmark& l : wm.vision().landmarks) {
    const Eigen::Vector2d seen = truth.to_team(l.ground.head<2>());
    EXPECT_NEAR((seen - l.field.head<2>()).norm(), 0.0, 1e-6) << l.name;
    EXPECT_NEAR(l.ground.z(), l.field.z(), 1e-6) << l.name;
  }
  EXPECT_NEAR(wm.torso_height(), 0.385, 1e-9);
}

// A tilted torso (leaning 10 degrees forward and 6 sideways, as in a walk's sway): the accelerometer's
// up vector levels the vision, so flags and the torso height come out right.
TEST(VisionProcessor, TiltedTorsoIsLevelled) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 1);
  const SyntheticPose pose{3.0, -1.0, 2.8, -0.5, -10.0 * kPi / 180.0, 6.0 * kPi / 180.0};
  for (int i = 0; i < 200; ++i) wm.update(w.perceive(pose, 0.02 * (i + 1)), {});  // the up filter settles
  ASSERT_GE(wm.vision().landmarks.size(), 2u);
  agent::SelfPose truth;
  truth.position = {pose.x, pose.y};
  truth.heading = pose.heading;
  double worst = 0.0;
  for (const agent::SeenLandmark& l : wm.vision().landmarks) {
    worst = std::max(worst, (truth.to_team(l.ground.head<2>()) - l.field.head<2>()).norm());
    EXPECT_NEAR(l.ground.z(), l.field.z(), 1e-6) << l.name;
  }
  // The level frame keeps the torso's projected heading exactly (a minimal rotation from "up" to +z would
  // turn it by ~pitch * roll / 2: 0.19 m at these distances).
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR((wm.self().position - truth.position).norm(), 0.0, 0.01);
}

TEST(Localizer, TwoFlagsGiveTheExactPose) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 1);
  const SyntheticPose pose{4.0, -3.0, 2.5, 0.0};  // facing the left goal's posts and F1L
  wm.update(w.perceive(pose, 0.02), {});
  const auto& marks = wm.vision().landmarks;
  ASSERT_GE(marks.size(), 2u);
  const auto t = agent::Localizer::triangulate(marks[0].ground.head<2>(), marks[0].field.head<2>(),
                                               marks[1].ground.head<2>(), marks[1].field.head<2>());
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->position.x(), pose.x, 1e-6);
  EXPECT_NEAR(t->position.y(), pose.y, 1e-6);
  EXPECT_NEAR(std::remainder(t->heading - pose.heading, 2 * kPi), 0.0, 1e-6);
}

// A robot that never beamed (particles all over the field) finds itself from flags and lines.
TEST(Localizer, KidnappedRobotConvergesToTheExactPose) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 7);
  const SyntheticPose pose{-7.0, 4.0, -2.0, 0.0};
  for (int i = 0; i < 30; ++i) wm.update(w.perceive(pose, 0.02 * (i + 1), i % 3 == 0), {});
  EXPECT_NEAR(wm.self().position.x(), pose.x, 0.01);
  EXPECT_NEAR(wm.self().position.y(), pose.y, 0.01);
  EXPECT_NEAR(std::remainder(wm.self().heading - pose.heading, 2 * kPi), 0.0, 0.005);
  EXPECT_TRUE(wm.self().localized);
  EXPECT_LT(wm.self().spread, 0.3);
}

// Localized at one place, then carried 8 m away without odometry (a trainer move, a referee's
// repositioning): the poor fit reseeds particles from landmark pairs and the estimate follows.
TEST(Localizer, RecoversFromAKidnap) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 11);
  const SyntheticPose a{-5.0, 0.0, 0.0, 0.0}, b{2.0, -4.0, 2.0, 0.0};
  wm.on_beam(a.x, a.y, 0.0);
  int i = 0;
  for (; i < 30; ++i) wm.update(w.perceive(a, 0.02 * (i + 1), i % 3 == 0), {});
  ASSERT_NEAR((wm.self().position - Eigen::Vector2d(a.x, a.y)).norm(), 0.0, 0.01);
  for (; i < 90; ++i) {
    SyntheticPose p = b;
    p.head_yaw = 1.5 * std::sin(2 * kPi * i * 0.02 / 2.0);
    wm.update(w.perceive(p, 0.02 * (i + 1), i % 3 == 0), {});
  }
  EXPECT_NEAR((wm.self().position - Eigen::Vector2d(b.x, b.y)).norm(), 0.0, 0.02);
  EXPECT_NEAR(std::remainder(wm.self().heading - b.heading, 2 * kPi), 0.0, 0.01);
  EXPECT_TRUE(wm.self().localized);
}

// Field lines alone: the seen end points lie on field lines at the true pose (cost ~0) and not at a pose
// 0.3 m or 5 degrees off.
TEST(Localizer, LineLikelihoodPeaksAtTheTruePose) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  const agent::Parameters params = world_parameters();
  agent::WorldModel wm(w.model(), params, field, "kicklab", 1);
  const SyntheticPose pose{1.0, 1.0, 0.2, 0.0};  // the halfway line and the centre circle in view
  wm.update(w.perceive(pose, 0.02), {});
  agent::VisionFrame lines_only = wm.vision();
  lines_only.landmarks.clear();
  ASSERT_GE(lines_only.lines.size(), 3u);
  agent::Localizer loc(field, agent::LocalizerParams::from(params), 1);
  const auto obs = loc.observations(wm.game(), lines_only);
  ASSERT_GE(obs.size(), 6u);
  const Eigen::Vector2d p(pose.x, pose.y);
  const double at_truth = loc.cost(p, pose.heading, obs);
  EXPECT_LT(at_truth, 1e-6);
  EXPECT_GT(loc.cost(p + Eigen::Vector2d(0.3, 0.0), pose.heading, obs), 10.0);
  EXPECT_GT(loc.cost(p + Eigen::Vector2d(0.0, 0.3), pose.heading, obs), 10.0);
  EXPECT_GT(loc.cost(p, pose.heading + 5.0 * kPi / 180.0, obs), 10.0);
}

// With the server's vision noise, a robot standing and scanning is localized to centimetres.
TEST(Localizer, NoisyVisionStandingStillIsAccurate) {
  SyntheticWorld w(0, true, 3);
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 3);
  const SyntheticPose start{-3.0, 0.0, 0.0, 0.0};
  wm.on_beam(start.x, start.y, 0.0);
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    SyntheticPose pose = start;
    pose.head_yaw = 1.5 * std::sin(2 * kPi * i * 0.02 / 4.0);
    wm.update(w.perceive(pose, 0.02 * (i + 1), i % 3 == 0), {});
    if (i > 30) worst = std::max(worst, (wm.self().position - Eigen::Vector2d(start.x, start.y)).norm());
  }
  EXPECT_LT(worst, 0.1);
}

// Odometry alone carries the estimate between vision frames, and both agree when moving.
TEST(Localizer, FollowsOdometryWhileMoving) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 5);
  SyntheticPose pose{-6.0, -2.0, 0.5, 0.0};
  wm.on_beam(pose.x, pose.y, pose.heading * 180.0 / kPi);
  agent::Odometry step;
  step.translation = {0.0, 0.008};  // forward 0.4 m/s
  step.rotation = 0.004;
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    agent::SelfPose at;
    at.position = {pose.x, pose.y};
    at.heading = pose.heading;
    const Eigen::Vector2d next = at.to_team(step.translation);
    pose.x = next.x();
    pose.y = next.y();
    pose.heading += step.rotation;
    wm.update(w.perceive(pose, 0.02 * (i + 1), i % 3 == 0), step);
    if (i > 10) worst = std::max(worst, (wm.self().position - Eigen::Vector2d(pose.x, pose.y)).norm());
  }
  EXPECT_LT(worst, 0.02);
}

TEST(WorldModel, ModuleOrderIsConsistent) {
  const auto modules = agent::WorldModel::modules();
  const auto inputs = agent::WorldModel::inputs();
  // Alone, the world model lacks the motion layer's odometry of the previous cycle; the agent's whole
  // pipeline has it (tests/agent).
  try {
    agent::check_module_order(modules, inputs);
    ADD_FAILURE() << "no error without an Odometry provider";
  } catch (const agent::ModuleOrderError& e) {
    EXPECT_NE(std::string(e.what()).find("Localizer uses Odometry of the previous cycle"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(modules.size(), 6u);
  EXPECT_EQ(modules.front().name, "GameStateReader");
  EXPECT_EQ(modules.back().name, "PlayerTracker");
}

}  // namespace
}  // namespace kicklab::agent_test
