#include "protocol/action.hpp"

#include <gtest/gtest.h>

#include <string>

#include "fixture_lines.hpp"
#include "shared_dir.hpp"

namespace kp = kicklab::protocol;

TEST(Action, DecodesEveryEffector) {
  std::vector<kp::ActionFault> faults;
  const kp::Action a = kp::decode_action(
      "(scene rsg/agent/nao/nao_hetero.rsg 3)(init (unum 7)(teamname FHO))(beam -3.0 1.5 90)"
      "(he1 1.0)(lle7 -2.5)(rae4 +0.25)(say hello#123)(pass)(syn)",
      faults);
  EXPECT_TRUE(faults.empty());
  ASSERT_TRUE(a.scene);
  EXPECT_EQ(a.scene->rsg, "rsg/agent/nao/nao_hetero.rsg");
  EXPECT_EQ(a.scene->type, 3);
  ASSERT_TRUE(a.init);
  EXPECT_EQ(a.init->unum, 7);
  EXPECT_EQ(a.init->team, "FHO");
  ASSERT_TRUE(a.beam);
  EXPECT_DOUBLE_EQ(a.beam->x, -3.0);
  EXPECT_DOUBLE_EQ(a.beam->y, 1.5);
  EXPECT_DOUBLE_EQ(a.beam->rot_deg, 90.0);
  ASSERT_EQ(a.hinges.size(), 3u);
  EXPECT_EQ(a.hinges[1].effector, "lle7");
  EXPECT_DOUBLE_EQ(a.hinges[1].velocity, -2.5);
  EXPECT_DOUBLE_EQ(a.hinges[2].velocity, 0.25);
  EXPECT_EQ(a.say, "hello#123");
  EXPECT_TRUE(a.pass);
  EXPECT_TRUE(a.syn);
}

struct FaultCase {
  std::string text;
  std::size_t offset;  // of the first fault
  const char* what;    // part of its description
};

TEST(Action, FaultsNameTheOffsetAndTheGoodEffectorsStillArrive) {
  const FaultCase cases[] = {
      {"(he1 1.0)(kick 3)(syn)", 9, "unknown effector"},
      {"(he1 1.0)(he3 1.0)(syn)", 9, "unknown effector"},  // no such Nao hinge
      {"(he1 1.0)(rle8 1.0)(syn)", 9, "unknown effector"},
      {"(he1 1.0)(he2 fast)(syn)", 14, "not a number"},
      {"(he1 1.0)(he2 nan)(syn)", 14, "not a number"},
      {"(he1 1.0)(he2 1 2)(syn)", 9, "one velocity"},
      {"(he1 1.0)(beam 1 x 0)(syn)", 17, "not a number"},
      {"(he1 1.0)(beam 1 2)(syn)", 9, "beam"},
      {"(he1 1.0)(say abcdefghijklmnopqrstu)(syn)", 14, "longer than 20"},
      {"(he1 1.0)(say two words)(syn)", 9, "say"},
      {"(he1 1.0)(say (x))(syn)", 9, "say"},
      {"(he1 1.0)(say caf\xC3\xA9)(syn)", 17, "printable"},  // non-ASCII byte
      {"(he1 1.0)(say a\tb)(syn)", 9, "say"},                // a tab splits the word
      {"(he1 1.0)(scene)(syn)", 9, "scene"},
      {"(he1 1.0)(scene x.rsg two)(syn)", 22, "integer"},
      {"(he1 1.0)(init (unum one))(syn)", 21, "unum"},
      {"(he1 1.0)(init (colour red))(syn)", 15, "unknown parameter"},
      {"(he1 1.0)(syn 1)(syn)", 9, "no arguments"},
      {"(he1 1.0))(syn)", 9, "unexpected ')'"},
      {"(he1 1.0)(he2 \x01)(syn)", 14, "printable"},
      {"(he1 1.0)()(syn)", 9, "empty list"},
      {"(he1 1.0)garbage(syn)", 9, "atom"},
      {"(he1 1.0)(((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((he2 "
       "1))))))))))))))))))))))))))))"
       "))))))))))))))))))))))))))))))))))))))))(syn)",
       73, "too deep"},
  };
  for (const FaultCase& c : cases) {
    std::vector<kp::ActionFault> faults;
    const kp::Action a = kp::decode_action(c.text, faults);
    ASSERT_FALSE(faults.empty()) << c.text;
    EXPECT_EQ(faults[0].offset, c.offset) << c.text << ": " << faults[0].what;
    EXPECT_NE(faults[0].what.find(c.what), std::string::npos) << c.text << ": " << faults[0].what;
    ASSERT_EQ(a.hinges.size(), 1u) << c.text;
    EXPECT_EQ(a.hinges[0].effector, "he1");
    EXPECT_TRUE(a.syn) << c.text << " lost the (syn) after the fault";
  }
}

TEST(Action, AnUnterminatedTailLosesOnlyItself) {
  std::vector<kp::ActionFault> faults;
  const kp::Action a = kp::decode_action("(he1 1.0)(syn)(he2 2.0", faults);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].offset, 22u);
  EXPECT_EQ(a.hinges.size(), 1u);
  EXPECT_TRUE(a.syn);
}

TEST(Action, HostileMessagesStayBoundedInFaults) {
  std::string junk;
  for (int i = 0; i < 20000; ++i) junk += "(x)";
  std::vector<kp::ActionFault> faults;
  kp::decode_action(junk, faults);
  EXPECT_LE(faults.size(), 40u);
  EXPECT_GE(faults.size(), 16u);
  faults.clear();
  kp::decode_action(std::string(100000, ')'), faults);
  EXPECT_LE(faults.size(), 40u);
  faults.clear();
  const kp::Action a = kp::decode_action(std::string(100000, '('), faults);
  EXPECT_EQ(faults.size(), 1u);
  EXPECT_TRUE(a.hinges.empty());
}

TEST(Action, WriteThenDecodeGivesTheSameAction) {
  kp::Action a;
  a.scene = kp::SceneAction{"rsg/agent/nao/nao_hetero.rsg", 4};
  a.init = kp::InitAction{0, std::string("Opp")};
  a.beam = kp::BeamAction{-2.75, 0.1, -45.5};
  a.hinges = {{"he1", 0.1}, {"rle3", -6.1395}, {"lae2", 1.0 / 3.0}, {"rle4", 1e-7}};
  a.say = "ab+c";
  a.pass = true;
  a.syn = true;
  const std::string text = kp::write_action(a);
  std::vector<kp::ActionFault> faults;
  const kp::Action b = kp::decode_action(text, faults);
  EXPECT_TRUE(faults.empty()) << text;
  EXPECT_EQ(b.scene->rsg, a.scene->rsg);
  EXPECT_EQ(b.scene->type, 4);
  EXPECT_EQ(b.init->unum, 0);
  EXPECT_EQ(b.init->team, "Opp");
  EXPECT_EQ(b.beam->rot_deg, -45.5);
  ASSERT_EQ(b.hinges.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(b.hinges[i].effector, a.hinges[i].effector);
    EXPECT_EQ(b.hinges[i].velocity, a.hinges[i].velocity);  // exact: shortest round-trip digits
  }
  EXPECT_EQ(b.say, "ab+c");
  EXPECT_TRUE(b.pass);
  EXPECT_TRUE(b.syn);
  EXPECT_EQ(kp::write_action(b), text);
}

// What real agents sent to rcssserver3d decodes without a fault, and writes back to the same action.
TEST(Action, EveryRecordedAgentMessageDecodesWithoutFault) {
  std::size_t hinges = 0, messages = 0;
  for (const char* f : {"agent_msgs.txt.sent", "rules_agent_T1.txt.sent"}) {
    KICKLAB_SHARED_FILE_OR_SKIP(path, std::string("fixtures/rcssserver3d/") + f);
    for (const std::string& line : kicklab::testing::read_lines(path)) {
      std::vector<kp::ActionFault> faults;
      const kp::Action a = kp::decode_action(line, faults);
      EXPECT_TRUE(faults.empty()) << f << ": " << line << ": " << (faults.empty() ? "" : faults[0].what);
      std::vector<kp::ActionFault> again;
      const kp::Action b = kp::decode_action(kp::write_action(a), again);
      EXPECT_TRUE(again.empty());
      EXPECT_EQ(kp::write_action(b), kp::write_action(a));
      hinges += a.hinges.size();
      ++messages;
    }
  }
  EXPECT_GT(messages, 400u);
  EXPECT_GE(hinges, 100u);
}
