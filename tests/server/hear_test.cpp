// say / hear (rcssserver3d.md 2.3, 2.5): self, direction in the team-flipped field frame, the hearing
// capacity, the 50 m range, and bad messages dropped.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "protocol/perception.hpp"
#include "server/hearing.hpp"
#include "server/simulation.hpp"
#include "test_agents.hpp"

using namespace kicklab;
using namespace kicklab::server;
using server::test::RecordingAgent;

TEST(Hearing, SelfMateAndOpponentWithCapacity) {
  Listener me{1, "A", protocol::Side::Left, {-3, 0, 0.4}};
  std::vector<Utterance> said = {{1, "A", {-3, 0, 0.4}, "mine"},
                                 {2, "A", {-2, 2, 0.4}, "mate1"},
                                 {3, "A", {0, 0, 0.4}, "mate2"},
                                 {4, "B", {-3, -1, 0.4}, "opp"}};
  HearingCapacity cap;
  auto h = hear(me, said, cap, 1.5, 50.0);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_TRUE(h[0].self);
  EXPECT_EQ(h[0].message, "mine");
  EXPECT_EQ(h[1].message, "mate1");  // only one team-mate message gets through
  EXPECT_NEAR(h[1].direction_deg, std::atan2(2.0, 1.0) * 180 / 3.141592653589793, 1e-9);
  EXPECT_EQ(h[2].message, "opp");
  EXPECT_NEAR(h[2].direction_deg, -90.0, 1e-9);
  EXPECT_EQ(h[2].team, "B");
  EXPECT_DOUBLE_EQ(h[2].time, 1.5);
  // Capacity spent: next cycle (+1) nothing from others, the cycle after (+1 again) one more.
  cap.regenerate();
  EXPECT_EQ(hear(me, said, cap, 1.52, 50.0).size(), 1u);  // self only
  cap.regenerate();
  EXPECT_EQ(hear(me, said, cap, 1.54, 50.0).size(), 3u);
}

TEST(Hearing, RightTeamDirectionIsFlippedAndRangeIs50m) {
  Listener me{1, "B", protocol::Side::Right, {3, 0, 0.4}};
  HearingCapacity cap;
  auto h = hear(me, {{2, "B", {3, 2, 0.4}, "up"}}, cap, 0, 50.0);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_NEAR(h[0].direction_deg, -90.0, 1e-9);  // +y in the field is -y in the right team's frame
  HearingCapacity cap2;
  EXPECT_TRUE(hear(me, {{2, "B", {3, 50.5, 0.4}, "far"}}, cap2, 0, 50.0).empty());
  EXPECT_EQ(hear(me, {{2, "B", {3, 49.5, 0.4}, "near"}}, cap2, 0, 50.0).size(), 1u);
}

TEST(Hearing, InTheSimulationASayIsHeardByTheSpeakerAndAMateTwoCyclesLater) {
  test::LogCapture log;
  SimulationOptions o;
  o.noise = false;
  Simulation sim(o);
  auto make = [](const std::string& team, int unum, double x, double y, std::size_t say_at, std::string msg) {
    ScriptedAgentConfig c;
    c.team = team;
    c.unum = unum;
    c.beam_x = x;
    c.beam_y = y;
    return new RecordingAgent(c, [c, say_at, msg](std::size_t i, std::string_view) {
      std::string r = scripted_reply(c, i);
      if (i == say_at) r = "(say " + msg + ")" + r;
      return r;
    });
  };
  auto* t1 = make("Test", 1, -3, 0, 10, "hello123");
  auto* t2 = make("Test", 2, -2, 2, 99, "x");
  auto* bad = make("Test", 3, -6, 0, 10, "has(paren");
  // All three connect at once: the say of each is timed by its own perception count.
  sim.connect_inprocess(std::unique_ptr<InProcessAgent>(t1));
  sim.connect_inprocess(std::unique_ptr<InProcessAgent>(t2));
  sim.connect_inprocess(std::unique_ptr<InProcessAgent>(bad));
  for (int k = 0; k < 16; ++k) sim.cycle();
  auto hears = [](const RecordingAgent* a, std::size_t i) {
    return protocol::parse_perception(a->perceptions.at(i)).hear;
  };
  // Said in reply to perception 10: heard in perception 12 (t + 0.04), like any action.
  EXPECT_TRUE(hears(t1, 11).empty());
  const auto self = hears(t1, 12);
  ASSERT_EQ(self.size(), 1u);
  EXPECT_TRUE(self[0].self);
  EXPECT_EQ(self[0].message, "hello123");
  const auto mate = hears(t2, 12);
  ASSERT_EQ(mate.size(), 1u);
  EXPECT_FALSE(mate[0].self);
  EXPECT_NEAR(mate[0].direction_deg, std::atan2(-2.0, -1.0) * 180 / 3.141592653589793, 0.5);
  // The forbidden message was dropped with one log line, and nobody heard it.
  for (const auto* a : {t1, t2, bad}) {
    for (const auto& h : hears(a, 12)) EXPECT_EQ(h.message, "hello123");
  }
  EXPECT_EQ(log.count({"inprocess#3"}), 1u);
  // The item order of a message with hear: time, GS, hear, GYR, ACC, ...
  const auto p = protocol::parse_perception(t1->perceptions.at(12));
  ASSERT_GE(p.order.size(), 5u);
  EXPECT_EQ(p.order[2], protocol::PerceptKind::Hear);
  EXPECT_EQ(p.order[3], protocol::PerceptKind::Gyro);
}
