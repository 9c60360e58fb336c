// The agent on the embedded simulator, in-process (issue 5, "Running an agent"): it connects with its
// robot type, inits with its number, beams to its kick-off spot and stands upright; a malformed perception
// is counted and answered with (syn) only; lost cycles are counted from the perceptions' server times.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "agent/agent.hpp"
#include "agent/behavior/basic_player.hpp"
#include "agent/behavior/formation.hpp"
#include "agent/world/world_model.hpp"
#include "field_harness.hpp"

using namespace kicklab;
using namespace kicklab::agent_test;

namespace {

agent::AgentConfig config(int unum, int type, std::uint64_t seed = 1) {
  agent::AgentConfig c;
  c.team = "Alpha";
  c.unum = unum;
  c.robot_type = type;
  c.seed = seed;
  return c;
}

// Upright: the torso's up axis within this angle of the vertical (a standing Nao sways by a few degrees).
const double kUprightCos = std::cos(15.0 * std::numbers::pi / 180.0);
// Torso centre height of a standing Nao in the crouched stand posture is about 0.3-0.35 m; lying it is
// below 0.12 m.
constexpr double kStandingHeight = 0.25;
// rcssserver3d's beam noise (up to 0.05 m) plus the settling of the stand posture.
constexpr double kBeamTolerance = 0.15;

}  // namespace

class AgentStandsForEveryType : public ::testing::TestWithParam<int> {};

TEST_P(AgentStandsForEveryType, ConnectsInitsBeamsToItsSpotAndStandsFiveSeconds) {
  const int type = GetParam();
  const int unum = 7;
  AgentOnField f(config(unum, type), 11);
  EXPECT_EQ(f.player().connect(), "(scene rsg/agent/nao/nao_hetero.rsg " + std::to_string(type) + ")");
  f.run(1.0);
  ASSERT_TRUE(f.has_robot());
  const auto info = f.sim().agent(f.id());
  EXPECT_EQ(info->unum, unum);
  EXPECT_EQ(info->side, protocol::Side::Left);
  EXPECT_EQ(info->robot_type, type);
  EXPECT_EQ(info->team, "Alpha");
  ASSERT_FALSE(f.player().replies.empty());
  EXPECT_EQ(f.player().replies.front().rfind("(init (unum 7)(teamname Alpha))", 0), 0u)
      << f.player().replies.front();
  EXPECT_EQ(f.agent().world().game().unum, unum);

  const agent::KickoffSpot spot = agent::load_default_kickoff_formation().spot(unum);
  double min_up = 1.0, min_height = 1.0, max_offset = 0.0;
  for (int i = 0; i < 250; ++i) {  // 5 s
    f.sim().cycle();
    const Eigen::Vector3d p = f.torso().translation();
    min_up = std::min(min_up, f.uprightness());
    min_height = std::min(min_height, p.z());
    max_offset = std::max(max_offset, std::hypot(p.x() - spot.x, p.y() - spot.y));
    EXPECT_EQ(f.agent().world().body().fall, agent::FallState::Upright) << "cycle " << i;
  }
  EXPECT_GT(min_up, kUprightCos) << "type " << type;
  EXPECT_GT(min_height, kStandingHeight) << "type " << type;
  EXPECT_LT(max_offset, kBeamTolerance) << "spot (" << spot.x << ", " << spot.y << ")";
  EXPECT_EQ(f.agent().behavior().beams(), 1);  // one BeforeKickOff: one beam
  EXPECT_EQ(f.agent().faults(), 0u);
  EXPECT_EQ(f.agent().lost_cycles(), 0u);
  // Every reply drives every joint of the type and ends with (syn).
  const std::string& last = f.player().replies.back();
  EXPECT_NE(last.find("(he1 "), std::string::npos);
  EXPECT_NE(last.find("(rle6 "), std::string::npos);
  EXPECT_EQ(last.find("(beam"), std::string::npos);
  EXPECT_EQ(last.substr(last.size() - 5), "(syn)");
  RecordProperty("min_uprightness", std::to_string(min_up));
  RecordProperty("min_torso_height_m", std::to_string(min_height));
  RecordProperty("max_offset_from_spot_m", std::to_string(max_offset));
}

INSTANTIATE_TEST_SUITE_P(Types, AgentStandsForEveryType, ::testing::Values(0, 1, 2, 3, 4));

TEST(Agent, BeamsAgainWhenThePlayModeAllowsItAgain) {
  AgentOnField f(config(3, 0), 12, false);
  f.run(1.0);
  EXPECT_EQ(f.agent().behavior().beams(), 1);
  f.sim().receive_trainer("(playMode PlayOn)");
  f.run(0.5);
  EXPECT_EQ(f.agent().behavior().beams(), 1);  // no beam in PlayOn
  // Moved away by the trainer, then a goal: the agent beams back to its spot.
  f.sim().receive_trainer("(agent (unum 3)(team Left)(move -2 -8 0.4 0))");
  f.run(0.5);
  f.sim().receive_trainer("(playMode Goal_Left)");
  f.run(1.0);
  EXPECT_EQ(f.agent().behavior().beams(), 2);
  const agent::KickoffSpot spot = agent::load_default_kickoff_formation().spot(3);
  const Eigen::Vector3d p = f.torso().translation();
  EXPECT_LT(std::hypot(p.x() - spot.x, p.y() - spot.y), kBeamTolerance);
}

TEST(Agent, MalformedPerceptionIsCountedAnsweredWithSynAndKeepsState) {
  AgentOnField f(config(5, 1), 13);
  f.run(2.0);
  agent::Agent& a = f.agent();
  const auto cycles = a.cycles();
  const double time = a.world().game().server_time;
  const Eigen::Vector2d pose = a.world().self().position;
  EXPECT_EQ(a.act("(time (now 12.34))(GS (t 0.00) (pm BeforeKickOff)"), "(syn)");  // unterminated
  EXPECT_EQ(a.act("(time (now nan))"), "(syn)");                                      // not a number
  EXPECT_EQ(a.act("\x01\x02 garbage )("), "(syn)");
  EXPECT_EQ(a.faults(), 3u);
  EXPECT_EQ(a.cycles(), cycles);
  EXPECT_DOUBLE_EQ(a.world().game().server_time, time);
  EXPECT_EQ(a.world().self().position, pose);
  // The game goes on: the next good perceptions are acted on and the robot still stands.
  f.run(2.0);
  EXPECT_GT(a.cycles(), cycles + 90);
  EXPECT_EQ(a.faults(), 3u);
  EXPECT_GT(f.uprightness(), kUprightCos);
}

TEST(Agent, SparsePerceptionsAreActedOnWithoutFaults) {
  // Well-formed but thin messages (an rcssserver3d perception always has time, GS and the joints; a
  // broken or hostile server need not): the agent answers each without throwing.
  agent::Agent a(config(1, 0));
  EXPECT_EQ(a.act("").rfind("(init (unum 1)(teamname Alpha))", 0), 0u);
  EXPECT_NO_THROW(a.act("(time (now 1.00))"));
  EXPECT_NO_THROW(a.act("(GS (t 0.00) (pm PlayOn))"));
  EXPECT_NO_THROW(a.act("(time (now 1.04))(GS (unum 1) (team left) (t 0.00) (pm BeforeKickOff))(hj (n hj1) (ax 0.00))"));
  const std::string reply = a.act("(time (now 1.06))(GS (t 0.00) (pm BeforeKickOff))");
  EXPECT_EQ(reply.substr(reply.size() - 5), "(syn)");
  EXPECT_EQ(a.faults(), 0u);
  EXPECT_EQ(a.cycles(), 5u);
  EXPECT_EQ(a.lost_cycles(), 1u);  // 1.00 -> 1.04
}

TEST(Agent, CountsLostCyclesFromTheServerTime) {
  // Perceptions of a real run, then a fresh agent that sees only every third one (two lost in between).
  AgentOnField f(config(2, 0), 14);
  f.run(1.5);
  const auto& perceptions = f.player().perceptions;
  ASSERT_GT(perceptions.size(), 60u);
  agent::Agent fresh(config(2, 0));
  std::uint64_t fed = 0;
  for (std::size_t i = 0; i < perceptions.size(); i += 3, ++fed) fresh.act(perceptions[i]);
  EXPECT_EQ(fresh.cycles(), fed);
  EXPECT_EQ(fresh.lost_cycles(), 2 * (fed - 1));
  EXPECT_EQ(fresh.faults(), 0u);
  EXPECT_EQ(f.agent().lost_cycles(), 0u);
}

TEST(Agent, RefusesABadConfigurationNamingIt) {
  auto c = config(12, 0);
  EXPECT_THROW(
      {
        try {
          agent::Agent a(c);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("unum 12"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  c = config(1, 5);
  EXPECT_THROW(agent::Agent a(c), std::invalid_argument);
  c = config(1, 0);
  c.team = "two words";
  EXPECT_THROW(agent::Agent a(c), std::invalid_argument);
  c = config(1, 0);
  c.param_files = {"/nonexistent/params.toml"};
  EXPECT_ANY_THROW(agent::Agent a(c));
}

TEST(Agent, ItsModulesRunInAnOrderThatProvidesEveryInput) {
  agent::Agent a(config(1, 0));
  const std::string text = a.describe_modules();
  EXPECT_NE(text.find("BasicPlayer: GameInfo, BodyState, SelfPose -> MotionRequest"), std::string::npos) << text;
  EXPECT_NE(text.find("MotionManager: MotionRequest, BodyState, GameInfo -> JointRequest"), std::string::npos)
      << text;
  EXPECT_LT(text.find("BasicPlayer"), text.find("MotionManager"));
  // The odometry loop is declared, not hidden: the localizer reads the motion layer's of the last cycle.
  EXPECT_NE(text.find("Localizer: GameInfo, VisionFrame, BodyState (previous cycle: Odometry) -> SelfPose"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("-> JointRequest, Odometry"), std::string::npos) << text;
}
