// Trainer commands (rcssserver3d.md 7.3), each with an effect that can be observed in the world or in the
// agents' perceptions; and the beam rules (2.5, 6.6).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "protocol/perception.hpp"
#include "server/simulation.hpp"
#include "test_agents.hpp"

using namespace kicklab;
using namespace kicklab::server;
using server::test::RecordingAgent;

namespace {

struct Fixture {
  explicit Fixture(std::uint64_t seed = 3, bool noise = true) {
    SimulationOptions o;
    o.seed = seed;
    o.noise = noise;
    sim = std::make_unique<Simulation>(o);
  }
  // An agent of `team` that inits with unum and beams to (x, y, rot), then sends (syn).
  RecordingAgent* add(const std::string& team, int unum, double x = -3, double y = 0, double rot = 0) {
    ScriptedAgentConfig c;
    c.team = team;
    c.unum = unum;
    c.beam_x = x;
    c.beam_y = y;
    c.beam_rot_deg = rot;
    auto* a = new RecordingAgent(c);
    ids.push_back(sim->connect_inprocess(std::unique_ptr<InProcessAgent>(a)));
    // Scene, first perception, init: the robot leaves the RSG's build spot before the next one appears.
    cycles(3);
    return a;
  }
  void cycles(int n) {
    for (int k = 0; k < n; ++k) sim->cycle();
  }
  Eigen::Vector3d torso(std::size_t k) const {
    return sim->world().torso_pose(*sim->agent(ids[k])->robot).translation();
  }
  protocol::Perception last(std::size_t k) const {
    return protocol::parse_perception(sim->next_perception(ids[k]));
  }

  std::unique_ptr<Simulation> sim;
  std::vector<AgentId> ids;
};

double yaw_of(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d f = pose.linear().col(1);
  return std::atan2(-f.x(), f.y());
}

}  // namespace

TEST(Trainer, BallMovesInPlayOnButIsPinnedInBeforeKickOff) {
  Fixture f;
  f.add("A", 1);
  f.cycles(4);
  f.sim->receive_trainer("(ball (pos 1.0 2.0 0.042)(vel 0 0 0))");
  f.cycles(2);
  EXPECT_NEAR(f.sim->world().ball_position().x(), 0.0, 1e-6);  // BeforeKickOff pins it at the centre
  f.sim->receive_trainer("(playMode PlayOn)(ball (pos 1.0 2.0 0.042)(vel 0 0 0))");
  f.cycles(2);
  EXPECT_NEAR(f.sim->world().ball_position().x(), 1.0, 1e-3);
  EXPECT_NEAR(f.sim->world().ball_position().y(), 2.0, 1e-3);
  f.sim->receive_trainer("(ball (vel 3.0 0.0 0.0))");
  f.cycles(10);
  EXPECT_GT(f.sim->world().ball_position().x(), 1.2);
  EXPECT_EQ(f.last(0).game_state->play_mode, "PlayOn");
}

TEST(Trainer, AgentPosAndMovePlaceTheRobot) {
  Fixture f;
  f.add("A", 1);
  f.cycles(6);
  f.sim->receive_trainer("(agent (unum 1)(team Left)(pos -5.0 1.0 0.4))");
  f.cycles(1);
  EXPECT_NEAR(f.torso(0).x(), -5.0, 1e-3);
  EXPECT_NEAR(f.torso(0).y(), 1.0, 1e-3);
  f.sim->receive_trainer("(agent (unum 1)(team Left)(move -6.0 -1.0 0.4 90))");
  f.cycles(1);
  EXPECT_NEAR(f.torso(0).x(), -6.0, 1e-3);
  const auto pose = f.sim->world().torso_pose(*f.sim->agent(f.ids[0])->robot);
  EXPECT_NEAR(yaw_of(pose), std::numbers::pi / 2, 1e-2);  // absolute yaw, no team offset, no noise
}

TEST(Trainer, PlayModeTimeScoreKickOffAndDropBallShowInTheGameStatePercept) {
  Fixture f;
  f.add("A", 1);
  f.cycles(5);
  f.sim->receive_trainer("(playMode PlayOn)");
  f.cycles(10);
  auto gs = *f.last(0).game_state;
  EXPECT_EQ(gs.play_mode, "PlayOn");
  EXPECT_NEAR(gs.game_time, 0.2, 1e-9);  // the clock runs in PlayOn only (10 cycles)
  f.sim->receive_trainer("(time 100)(score (left 2)(right 1))");
  f.cycles(1);
  gs = *f.last(0).game_state;
  EXPECT_NEAR(gs.game_time, 100.02, 1e-9);
  EXPECT_EQ(gs.score_left, 2);
  EXPECT_EQ(gs.score_right, 1);
  f.sim->receive_trainer("(kickOff Right)");
  f.cycles(1);
  EXPECT_EQ(f.last(0).game_state->play_mode, "KickOff_Right");
  f.sim->receive_trainer("(kickOff None)");
  f.cycles(1);
  EXPECT_EQ(f.last(0).game_state->play_mode, "KickOff_Left");
  f.sim->receive_trainer("(dropBall)");
  f.cycles(1);
  EXPECT_EQ(f.last(0).game_state->play_mode, "PlayOn");
  f.sim->receive_trainer("(playMode NoSuchMode)");
  f.cycles(1);
  EXPECT_EQ(f.last(0).game_state->play_mode, "PlayOn");
  f.sim->receive_trainer("(playMode BeforeKickOff)");
  f.cycles(3);
  EXPECT_NEAR(f.last(0).game_state->game_time, gs.game_time + 0.08, 1e-9);  // stopped again
}

TEST(Trainer, KillRemovesTheRobotAndTheAgentKeepsGettingItsLastPerception) {
  Fixture f;
  auto* a = f.add("A", 1);
  f.add("A", 2, -5, 2);
  f.cycles(6);
  f.sim->receive_trainer("(kill (unum 1)(team Left))");
  f.cycles(1);
  EXPECT_EQ(f.sim->robot_count(), 1u);
  const std::size_t n = a->perceptions.size();
  f.cycles(3);
  ASSERT_EQ(a->perceptions.size(), n + 3);
  EXPECT_EQ(a->perceptions[n], a->perceptions[n + 1]);
  EXPECT_EQ(a->perceptions[n + 1], a->perceptions[n + 2]);
  // select + kill without arguments kills the selected one.
  f.sim->receive_trainer("(select (unum 2)(team Left))(kill)");
  f.cycles(1);
  EXPECT_EQ(f.sim->robot_count(), 0u);
}

TEST(Trainer, ReposMovesAPlayerOutsideTheFieldAwayFromTheBall) {
  Fixture f;
  f.add("A", 1);
  f.add("B", 1);
  f.cycles(6);
  f.sim->receive_trainer("(repos (unum 1)(team Right))");
  f.cycles(1);
  EXPECT_NEAR(f.torso(1).x(), 3.6, 1e-3);
  EXPECT_NEAR(std::abs(f.torso(1).y()), 10.5, 1e-3);
}

TEST(Trainer, KillsimAsksTheServerToQuit) {
  Fixture f;
  f.cycles(1);
  EXPECT_FALSE(f.sim->quit_requested());
  f.sim->receive_trainer("(getAck)(killsim)");
  f.cycles(1);
  EXPECT_TRUE(f.sim->quit_requested());
}

TEST(Beam, HonouredBeforeKickOffWithBoundedNoiseAndClampedToTheOwnHalf) {
  Fixture f(5, true);
  f.add("A", 1, -4.0, 2.0, 30.0);
  f.add("A", 2, 6.0, -3.0, 0.0);  // asks for the opponent half
  f.cycles(5);
  EXPECT_NEAR(f.torso(0).x(), -4.0, 0.05 + 1e-9);
  EXPECT_NEAR(f.torso(0).y(), 2.0, 0.05 + 1e-9);
  EXPECT_GT(std::abs(f.torso(0).x() + 4.0) + std::abs(f.torso(0).y() - 2.0), 1e-6);  // noise is on
  const auto yaw = yaw_of(f.sim->world().torso_pose(*f.sim->agent(f.ids[0])->robot)) * 180 / std::numbers::pi;
  EXPECT_NEAR(yaw, 30.0 - 90.0, 10.0 + 0.5);
  EXPECT_LE(f.torso(1).x(), 1e-3);  // clamped to x <= 0 (then it falls a little)
  EXPECT_NEAR(f.torso(1).y(), -3.0, 0.06);
}

TEST(Beam, RightTeamIsPointMirroredAndFacesMinusX) {
  Fixture f(5, false);
  f.add("A", 1, -3.0, 1.0, 0.0);
  f.add("B", 1, -3.0, 1.0, 0.0);
  f.cycles(5);
  EXPECT_NEAR(f.torso(0).x(), -3.0, 1e-3);
  EXPECT_NEAR(f.torso(1).x(), 3.0, 1e-3);
  EXPECT_NEAR(f.torso(1).y(), -1.0, 1e-3);
  EXPECT_NEAR(yaw_of(f.sim->world().torso_pose(*f.sim->agent(f.ids[1])->robot)), std::numbers::pi / 2, 1e-3);
}

TEST(Beam, IgnoredInPlayOnHonouredInGoalLeft) {
  Fixture f(5, false);
  ScriptedAgentConfig c;
  c.team = "A";
  c.unum = 1;
  auto* a = new RecordingAgent(c, [](std::size_t i, std::string_view) {
    if (i == 0) return std::string("(init (unum 1)(teamname A))(beam -3 0 0)(syn)");
    if (i == 10) return std::string("(beam -7 2 0)(syn)");
    if (i == 20) return std::string("(beam -8 -2 0)(syn)");
    return std::string("(syn)");
  });
  f.ids.push_back(f.sim->connect_inprocess(std::unique_ptr<InProcessAgent>(a)));
  f.cycles(5);
  f.sim->receive_trainer("(playMode PlayOn)");
  f.cycles(10);
  EXPECT_NEAR(f.torso(0).x(), -3.0, 1e-2);  // the beam of perception 10 was ignored
  f.sim->receive_trainer("(playMode Goal_Left)");
  f.cycles(10);
  EXPECT_NEAR(f.torso(0).x(), -8.0, 1e-2);
  EXPECT_NEAR(f.torso(0).y(), -2.0, 1e-2);
}
