// Teammates and opponents from vision and from heard team messages; the right team's flipped frame.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "agent/world/player_tracker.hpp"
#include "agent/world/team_message.hpp"
#include "agent/world/world_model.hpp"
#include "synthetic.hpp"

namespace kicklab::agent_test {
namespace {

constexpr double kPi = std::numbers::pi;

protocol::Polar polar_of(const Eigen::Vector3d& head_frame) {
  protocol::Polar p;
  p.distance = head_frame.norm();
  p.theta_deg = std::atan2(head_frame.y(), head_frame.x()) * 180.0 / kPi - 90.0;
  p.phi_deg = std::atan2(head_frame.z(), head_frame.head<2>().norm()) * 180.0 / kPi;
  return p;
}

// Robots seen through the camera land at their team-frame positions; our own parts are dropped; a head
// near the ground is a fallen robot.
TEST(PlayerTracker, SeenRobotsInTheTeamFrame) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 1);
  const SyntheticPose pose{-2.0, 1.0, 0.0, 0.0};  // facing +x
  wm.on_beam(pose.x, pose.y, 0.0);
  protocol::Perception p = w.perceive(pose, 0.02);
  const Eigen::Isometry3d camera = w.camera(pose);
  auto seen = [&](const Eigen::Vector3d& world) { return polar_of(camera.inverse() * world); };
  p.see->players.push_back({"kicklab", 1, {{"rlowerarm", seen({-1.9, 0.9, 0.3})}}});        // ourselves
  p.see->players.push_back({"kicklab", 4, {{"head", seen({1.0, 2.0, 0.54})}}});              // teammate
  p.see->players.push_back({"other", 7, {{"head", seen({3.0, -1.0, 0.1})}}});                // lying
  wm.update(p, {});
  const agent::Players& pl = wm.players();
  ASSERT_EQ(pl.teammates.size(), 1u);
  ASSERT_EQ(pl.opponents.size(), 1u);
  EXPECT_EQ(pl.teammates[0].unum, 4);
  EXPECT_NEAR((pl.teammates[0].position - Eigen::Vector2d(1.0, 2.0)).norm(), 0.0, 0.02);
  EXPECT_FALSE(pl.teammates[0].fallen);
  EXPECT_FALSE(pl.teammates[0].heard);
  EXPECT_EQ(pl.opponents[0].unum, 7);
  EXPECT_NEAR((pl.opponents[0].position - Eigen::Vector2d(3.0, -1.0)).norm(), 0.0, 0.02);
  EXPECT_TRUE(pl.opponents[0].fallen);
}

// A teammate's message sets its position, fall state and ball; other teams' and our own messages do not.
TEST(PlayerTracker, HeardTeammateMessages) {
  agent::PlayerTracker tracker(agent::PlayerTrackerParams::from(world_parameters()), "kicklab");
  agent::GameInfo game;
  game.unum = 2;
  game.server_time = 50.0;
  game.game_time = 20.0;
  agent::TeamMessage m;
  m.unum = 5;
  m.game_time = 20.0;
  m.position = {-6.0, 3.0};
  m.fallen = true;
  m.ball_known = true;
  m.ball = {1.0, 1.0};
  m.ball_seen_time = 19.8;
  protocol::Perception p;
  p.hear.push_back({"kicklab", 20.0, false, 30.0, agent::encode_team_message(m)});
  agent::TeamMessage ours = m;
  ours.unum = 2;
  p.hear.push_back({"kicklab", 20.0, false, 0.0, agent::encode_team_message(ours)});
  agent::TeamMessage theirs = m;
  theirs.unum = 6;
  p.hear.push_back({"rivals", 20.0, false, 10.0, agent::encode_team_message(theirs)});
  p.hear.push_back({"kicklab", 20.0, false, 10.0, "notamessage"});
  agent::Players players;
  tracker.update(p, game, agent::VisionFrame{}, agent::SelfPose{}, players);
  ASSERT_EQ(players.teammates.size(), 1u);
  const agent::PlayerEstimate& e = players.teammates[0];
  EXPECT_EQ(e.unum, 5);
  EXPECT_TRUE(e.heard);
  EXPECT_TRUE(e.fallen);
  EXPECT_NEAR((e.position - Eigen::Vector2d(-6.0, 3.0)).norm(), 0.0, 0.03);
  EXPECT_TRUE(e.ball_known);
  EXPECT_NEAR(e.ball_seen_time, 19.8, 1e-9);
  EXPECT_TRUE(players.opponents.empty());
  // Forgotten after forget_after seconds without news.
  game.server_time += world_parameters().get("world.players.forget_after") + 0.1;
  tracker.update(protocol::Perception{}, game, agent::VisionFrame{}, agent::SelfPose{}, players);
  EXPECT_TRUE(players.teammates.empty());
}

// The world model's own message decodes to its pose.
TEST(WorldModel, TeamMessageCarriesOurPose) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 1);
  const SyntheticPose pose{-4.0, -2.0, 0.7, 0.0};
  wm.on_beam(pose.x, pose.y, pose.heading * 180.0 / kPi);
  // Player 1 speaks on cycles 0, 22, 44, ... and stays silent on the others.
  int spoke = 0;
  std::string text;
  for (int i = 0; i < 44; ++i) {
    wm.update(w.perceive(pose, 0.02 * (i + 1), i % 3 == 0), {});
    const std::string said = wm.team_message();
    if (!said.empty()) {
      ++spoke;
      text = said;
      EXPECT_EQ((i + 1) % 22, 0) << "cycle " << i + 1;
    }
  }
  EXPECT_EQ(spoke, 2);
  const auto m = agent::decode_team_message(text, wm.game().game_time, 0.1);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->unum, 1);
  EXPECT_NEAR(m->position.x(), -4.0, 0.03);
  EXPECT_NEAR(m->position.y(), -2.0, 0.03);
  EXPECT_FALSE(m->fallen);
}

// For the right team the team frame is the field turned by 180 degrees: a right-team robot at field
// (5, 2) facing -x is at team (-5, -2) facing +x.
TEST(Localizer, RightTeamFrameIsFlipped) {
  SyntheticWorld w;
  const agent::FieldModel field = agent::load_default_field_model();
  agent::WorldModel wm(w.model(), world_parameters(), field, "kicklab", 2);
  const SyntheticPose field_pose{5.0, 2.0, kPi, 0.0};
  for (int i = 0; i < 30; ++i) {
    protocol::Perception p = w.perceive(field_pose, 0.02 * (i + 1), i % 3 == 0);
    if (i == 0) p.game_state->team = protocol::Side::Right;
    wm.update(p, {});
  }
  EXPECT_EQ(wm.game().side, protocol::Side::Right);
  EXPECT_NEAR(wm.self().position.x(), -5.0, 0.01);
  EXPECT_NEAR(wm.self().position.y(), -2.0, 0.01);
  EXPECT_NEAR(std::remainder(wm.self().heading, 2 * kPi), 0.0, 0.005);
}

}  // namespace
}  // namespace kicklab::agent_test
