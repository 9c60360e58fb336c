// The simulation loop without sockets: the cycle pipeline, the handshake, the perception content, the
// action latency and determinism (rcssserver3d.md 1, 2.2, 2.3, 8.1).
#include "server/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "protocol/perception.hpp"
#include "test_agents.hpp"

using namespace kicklab;
using namespace kicklab::server;
using server::test::RecordingAgent;

namespace {

SimulationOptions quiet(std::uint64_t seed = 1) {
  SimulationOptions o;
  o.seed = seed;
  return o;
}

double yaw_of(const Eigen::Isometry3d& pose) {
  // The robot's forward axis is its local +y; yaw 0 = facing world +y.
  const Eigen::Vector3d f = pose.linear().col(1);
  return std::atan2(-f.x(), f.y());
}

}  // namespace

TEST(Simulation, HandshakeBuildsTheRobotThenInitMovesItToItsInitPosition) {
  Simulation sim(quiet());
  auto* agent = new RecordingAgent({}, [](std::size_t i, std::string_view) {
    return i == 0 ? std::string("(init (unum 0)(teamname Alpha))") : std::string("(syn)");
  });
  const AgentId id = sim.connect_inprocess(std::unique_ptr<InProcessAgent>(agent));
  EXPECT_EQ(sim.robot_count(), 0u);
  sim.cycle();  // scene applied; no perception yet (rcssserver3d's first comes one step after the build)
  ASSERT_EQ(sim.robot_count(), 1u);
  EXPECT_TRUE(agent->perceptions.empty());
  const Eigen::Vector3d built = sim.world().torso_pose(*sim.agent(id)->robot).translation();
  EXPECT_NEAR(built.y(), -1.0, 0.02);  // the RSG builds the torso at (0, -1, 1.5), then it falls
  EXPECT_GT(built.z(), 1.4);
  sim.cycle();  // first perception built (not yet sent)
  EXPECT_TRUE(agent->perceptions.empty());
  sim.cycle();  // first perception sent; the agent answers init
  ASSERT_EQ(agent->perceptions.size(), 1u);
  sim.cycle();  // init applied
  const auto info = sim.agent(id);
  EXPECT_EQ(info->side, protocol::Side::Left);
  EXPECT_EQ(info->unum, 1);
  const auto pose = sim.world().torso_pose(*info->robot);
  EXPECT_NEAR(pose.translation().x(), -14.2, 1e-6);
  EXPECT_NEAR(pose.translation().y(), 9.2, 1e-6);
  EXPECT_LT(pose.translation().z(), 0.41);
  EXPECT_NEAR(yaw_of(pose), -std::numbers::pi / 2, 1e-3);  // facing +x
  // The first GS after the team is known carries unum and team, the next ones do not.
  sim.cycle();
  const auto p3 = protocol::parse_perception(agent->perceptions.back());
  ASSERT_TRUE(p3.game_state);
  EXPECT_EQ(p3.game_state->unum, 1);
  EXPECT_EQ(p3.game_state->team, protocol::Side::Left);
  sim.cycle();
  const auto p4 = protocol::parse_perception(agent->perceptions.back());
  EXPECT_FALSE(p4.game_state->unum.has_value());
  EXPECT_FALSE(p4.game_state->team.has_value());
}

namespace {
// Connects agents one after the other, 3 cycles apart, so each robot has left the spot where the RSG builds
// it (init moves it) before the next one appears there.
std::vector<AgentId> connect_inits(Simulation& sim, const std::vector<std::pair<std::string, int>>& inits) {
  std::vector<AgentId> ids;
  for (const auto& [team, unum] : inits) {
    ids.push_back(sim.connect_inprocess(std::make_unique<RecordingAgent>(
        ScriptedAgentConfig{}, [team, unum](std::size_t i, std::string_view) {
          return i == 0 ? "(init (unum " + std::to_string(unum) + ")(teamname " + team + "))"
                        : std::string("(syn)");
        })));
    for (int k = 0; k < 3; ++k) sim.cycle();
  }
  return ids;
}
}  // namespace

TEST(Simulation, InitAssignsSidesAndNumbersAndRefusesTakenNumbers) {
  Simulation sim(quiet());
  const auto ids = connect_inits(sim, {{"A", 0}, {"A", 0}, {"B", 5}, {"A", 2}});
  EXPECT_EQ(sim.agent(ids[0])->unum, 1);
  EXPECT_EQ(sim.agent(ids[1])->unum, 2);  // unum 0 = the next free number
  EXPECT_EQ(sim.agent(ids[2])->side, protocol::Side::Right);
  EXPECT_EQ(sim.agent(ids[2])->unum, 5);
  EXPECT_EQ(sim.agent(ids[3])->side, protocol::Side::None);  // A 2 is taken
  EXPECT_EQ(sim.game_state().team_name(protocol::Side::Left), "A");
  EXPECT_EQ(sim.game_state().team_name(protocol::Side::Right), "B");
  // The second left robot is placed 3 agent radii lower; the right one mirrored, facing -x (it has had
  // a few cycles to settle on its feet: millimetres).
  const auto p0 = sim.world().torso_pose(*sim.agent(ids[0])->robot);
  const auto p1 = sim.world().torso_pose(*sim.agent(ids[1])->robot);
  const auto p2 = sim.world().torso_pose(*sim.agent(ids[2])->robot);
  EXPECT_NEAR(p0.translation().y() - p1.translation().y(), 1.2, 1e-3);
  EXPECT_NEAR(p2.translation().x(), 14.2, 1e-3);
  EXPECT_NEAR(p2.translation().y(), 9.2, 1e-3);
  EXPECT_NEAR(yaw_of(p2), std::numbers::pi / 2, 1e-3);
}

TEST(Simulation, InitRefusesAThirdTeam) {
  Simulation sim(quiet());
  const auto ids = connect_inits(sim, {{"A", 1}, {"B", 1}, {"C", 1}});
  EXPECT_EQ(sim.agent(ids[1])->side, protocol::Side::Right);
  EXPECT_EQ(sim.agent(ids[2])->side, protocol::Side::None);
  EXPECT_TRUE(sim.agent(ids[2])->has_robot);  // it keeps its body (and its perceptions)
}

TEST(Simulation, TimeStampsAdvanceByOneCycleAndVisionComesEveryThirdPerception) {
  Simulation sim(quiet());
  auto* agent = new RecordingAgent();
  sim.connect_inprocess(std::unique_ptr<InProcessAgent>(agent));
  for (int k = 0; k < 40; ++k) sim.cycle();
  ASSERT_EQ(agent->perceptions.size(), 38u);  // the first is built in cycle 2 and sent in cycle 3
  for (std::size_t i = 0; i < agent->perceptions.size(); ++i) {
    const auto p = protocol::parse_perception(agent->perceptions[i]);
    ASSERT_TRUE(p.time);
    EXPECT_NEAR(*p.time, 0.02 * static_cast<double>(i + 2), 1e-9) << i;
    EXPECT_EQ(p.see.has_value(), i % 3 == 0) << i;
    EXPECT_EQ(p.joints.size(), 22u);
  }
}

TEST(Simulation, AnActionRepliedToPerceptionTFirstShowsAtTPlus004) {
  // (he1 2.0) sent only in reply to perception number 10 (stamped t), zero before and after.
  Simulation sim(quiet());
  auto* agent = new RecordingAgent({}, [](std::size_t i, std::string_view) {
    if (i == 0) return std::string("(init (unum 1)(teamname A))(syn)");
    if (i == 10) return std::string("(he1 2.0)(syn)");
    if (i == 11) return std::string("(he1 0.0)(syn)");
    return std::string("(syn)");
  });
  sim.connect_inprocess(std::unique_ptr<InProcessAgent>(agent));
  for (int k = 0; k < 20; ++k) sim.cycle();
  auto hj1 = [&](std::size_t i) {
    return protocol::parse_perception(agent->perceptions.at(i)).joint("hj1")->angle_deg;
  };
  auto stamp = [&](std::size_t i) { return *protocol::parse_perception(agent->perceptions.at(i)).time; };
  EXPECT_NEAR(hj1(10), 0.0, 0.01);
  EXPECT_NEAR(hj1(11), 0.0, 0.01);  // t + 0.02: not yet
  EXPECT_NEAR(stamp(12) - stamp(10), 0.04, 1e-9);
  // One cycle at 2 rad/s: 2 * 0.02 rad = 2.29 deg (ODE's motor reaches the speed within the step).
  EXPECT_GT(hj1(12), 1.5);
  EXPECT_LT(hj1(12), 2.5);
}

TEST(Simulation, SyncStateWaitsForSynOnlyAfterTheHandshake) {
  Simulation sim(quiet());
  const AgentId id = sim.connect("tcp-like");
  EXPECT_FALSE(sim.has_active_agents());
  EXPECT_EQ(sim.sync_state(id), SyncState::NotWaitedFor);
  sim.receive(id, "(scene rsg/agent/nao/nao.rsg)");
  EXPECT_TRUE(sim.has_active_agents());
  sim.cycle();  // robot built, nothing sent yet
  EXPECT_EQ(sim.sync_state(id), SyncState::NotWaitedFor);
  sim.cycle();  // first perception built, not sent
  EXPECT_EQ(sim.sync_state(id), SyncState::NotWaitedFor);
  sim.cycle();  // first perception sent
  EXPECT_EQ(sim.sync_state(id), SyncState::Handshake);
  sim.receive(id, "(init (unum 1)(teamname A))");
  EXPECT_EQ(sim.sync_state(id), SyncState::Ready);  // an answer is enough during the handshake
  for (int k = 0; k < 5; ++k) {
    sim.cycle();
    sim.receive(id, "(syn)");
  }
  sim.cycle();
  EXPECT_EQ(sim.sync_state(id), SyncState::Waiting);
  sim.receive(id, "(he1 0.0)");
  EXPECT_EQ(sim.sync_state(id), SyncState::Waiting);  // no (syn) yet
  sim.skip(id);
  EXPECT_EQ(sim.sync_state(id), SyncState::NotWaitedFor);
  sim.receive(id, "(syn)");
  EXPECT_EQ(sim.sync_state(id), SyncState::Ready);
  EXPECT_FALSE(sim.skipped(id));
}

TEST(Simulation, SameSeedGivesTheSameBytesAndAnotherSeedOtherNoise) {
  auto run = [](std::uint64_t seed) {
    Simulation sim(quiet(seed));
    ScriptedAgentConfig c;
    c.behaviour = ScriptedAgentConfig::Behaviour::Wiggle;
    auto* agent = new RecordingAgent(c);
    sim.connect_inprocess(std::unique_ptr<InProcessAgent>(agent));
    for (int k = 0; k < 60; ++k) sim.cycle();
    return agent->perceptions;
  };
  const auto a = run(11);
  const auto b = run(11);
  const auto c = run(12);
  ASSERT_EQ(a.size(), 58u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // beam noise and vision noise differ
}

TEST(Simulation, AnUnknownEffectorIsLoggedAndTheRestOfTheMessageApplied) {
  test::LogCapture log;
  Simulation sim(quiet());
  const AgentId id = sim.connect("10.0.0.1:1");
  sim.receive(id, "(scene rsg/agent/nao/nao.rsg)");
  sim.cycle();
  sim.receive(id, "(he1 1.0)(warp 3)(syn)");
  EXPECT_EQ(log.count({"10.0.0.1:1", "warp"}), 1u);
  for (int k = 0; k < 4; ++k) sim.cycle();
  const auto p = protocol::parse_perception(sim.next_perception(id));
  EXPECT_GT(p.joint("hj1")->angle_deg, 3.0);
}
