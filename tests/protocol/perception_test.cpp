#include "protocol/perception.hpp"

#include <gtest/gtest.h>

#include <string>

#include "fixture_lines.hpp"
#include "shared_dir.hpp"

namespace kp = kicklab::protocol;

namespace {

// The message of rcssserver3d.md 2.3 (t = 1.16, first after init), shortened to the first items.
const std::string kFirst =
    "(time (now 1.16))(GS (unum 1) (team left) (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))"
    "(GYR (n torso) (rt -0.00 -0.00 0.00))(ACC (n torso) (a -0.00 -0.00 29.42))(HJ (n hj1) (ax 0.00))"
    "(HJ (n laj2) (ax -0.00))(FRP (n lf) (c 0.00 -0.01 -0.01) (f -0.00 -0.01 103.49))";

}  // namespace

TEST(Perception, ParsesEveryItemOfARealMessage) {
  const kp::Perception p = kp::parse_perception(kFirst);
  ASSERT_TRUE(p.time);
  EXPECT_DOUBLE_EQ(*p.time, 1.16);
  ASSERT_TRUE(p.game_state);
  EXPECT_EQ(p.game_state->unum, 1);
  EXPECT_EQ(p.game_state->team, kp::Side::Left);
  EXPECT_EQ(p.game_state->play_mode, "BeforeKickOff");
  ASSERT_TRUE(p.accel);
  EXPECT_EQ(p.accel->name, "torso");
  EXPECT_DOUBLE_EQ(p.accel->value.z(), 29.42);
  EXPECT_TRUE(std::signbit(p.gyro->value.x()));  // "-0.00" keeps its sign
  ASSERT_EQ(p.joints.size(), 2u);
  EXPECT_EQ(p.joint("laj2")->name, "laj2");
  EXPECT_EQ(p.joint("rlj1"), nullptr);
  ASSERT_NE(p.force("lf"), nullptr);
  EXPECT_DOUBLE_EQ(p.force("lf")->force.z(), 103.49);
  EXPECT_DOUBLE_EQ(p.force("lf")->center.y(), -0.01);
  const std::vector<kp::PerceptKind> order = {
      kp::PerceptKind::Time,  kp::PerceptKind::GameState, kp::PerceptKind::Gyro, kp::PerceptKind::Accel,
      kp::PerceptKind::Joint, kp::PerceptKind::Joint,     kp::PerceptKind::Force};
  EXPECT_EQ(p.order, order);
  EXPECT_EQ(kp::write_perception(p), kFirst);
}

TEST(Perception, ParsesVisionWithObjectsPlayersAndLines) {
  const std::string msg =
      "(See (G2R (pol 18.03 -9.44 0.86)) (B (pol 18.57 -5.03 -1.50)) (P (team Test) (id 1) (rlowerarm (pol "
      "0.19 "
      "-34.70 -21.03)) (llowerarm (pol 0.19 34.13 -21.28))) (P (team Opp) (id 4) (head (pol 6.00 -5.93 "
      "-0.03))) "
      "(L (pol 7.41 59.93 -4.03) (pol 5.13 -60.08 -6.13)))";
  const kp::Perception p = kp::parse_perception(msg);
  ASSERT_TRUE(p.see);
  ASSERT_EQ(p.see->objects.size(), 2u);
  EXPECT_EQ(p.see->objects[1].name, "B");
  EXPECT_DOUBLE_EQ(p.see->objects[1].pol.theta_deg, -5.03);
  ASSERT_EQ(p.see->players.size(), 2u);
  EXPECT_EQ(p.see->players[1].team, "Opp");
  EXPECT_EQ(p.see->players[1].id, 4);
  ASSERT_EQ(p.see->players[0].parts.size(), 2u);
  EXPECT_EQ(p.see->players[0].parts[1].name, "llowerarm");
  EXPECT_DOUBLE_EQ(p.see->players[0].parts[1].pol.phi_deg, -21.28);
  ASSERT_EQ(p.see->lines.size(), 1u);
  EXPECT_DOUBLE_EQ(p.see->lines[0].b.theta_deg, -60.08);
  EXPECT_EQ(kp::write_perception(p), msg);
}

TEST(Perception, ParsesHearLabelledUnlabelledSelfAndDirected) {
  const kp::Perception p =
      kp::parse_perception("(hear Test 0.00 self hello123)(hear Opp 0.42 -0.11 oppSays)(hear 12.30 63.78 x)");
  ASSERT_EQ(p.hear.size(), 3u);
  EXPECT_EQ(p.hear[0].team, "Test");
  EXPECT_TRUE(p.hear[0].self);
  EXPECT_EQ(p.hear[0].message, "hello123");
  EXPECT_FALSE(p.hear[1].self);
  EXPECT_DOUBLE_EQ(p.hear[1].time, 0.42);
  EXPECT_DOUBLE_EQ(p.hear[1].direction_deg, -0.11);
  EXPECT_EQ(p.hear[2].team, "");
  EXPECT_DOUBLE_EQ(p.hear[2].time, 12.3);
  EXPECT_EQ(kp::write_perception(p),
            "(hear Test 0.00 self hello123)(hear Opp 0.42 -0.11 oppSays)(hear 12.30 63.78 x)");
}

TEST(Perception, UnknownItemsAreKeptByNameNotFatal) {
  const kp::Perception p = kp::parse_perception("(time (now 2.00))(mypos 1 2 3)(HJ (n hj1) (ax 1.00))");
  ASSERT_EQ(p.unknown.size(), 1u);
  EXPECT_EQ(p.unknown[0], "mypos");
  EXPECT_EQ(p.order[1], kp::PerceptKind::Unknown);
}

TEST(Perception, MalformedMessagesThrowParseErrorWithTheOffset) {
  struct Case {
    const char* text;
    std::size_t offset;
  };
  const Case cases[] = {
      {"(time (now 1.00)", 16},               // unterminated
      {"(time (now x))", 11},                 // not a number
      {"(HJ (n hj1) (ax nan))", 16},          // nan is not accepted
      {"(time (now 1.00))(HJ (n hj1))", 17},  // missing ax
      {"(GS (sl 0) (sr 0) (t 0.00))", 0},     // missing pm
      {"(GS (team up) (pm PlayOn))", 10},     // bad side
      {"(time (now 1.00))atom", 17},          // atom at top level
      // A player without its team or number (found by fuzz_protocol: it was written back as "(team )").
      {"(See (P (id 0)))", 5},
      {"(See (P (team Test) (head (pol 1 2 3))))", 5},
      {"(See (P))", 5},
  };
  for (const Case& c : cases) {
    try {
      kp::parse_perception(c.text);
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const kp::ParseError& e) {
      EXPECT_EQ(e.offset(), c.offset) << c.text << ": " << e.what();
    }
  }
}

TEST(PerceptionWriter, PrintsTwoDecimalsLikeRcssserver3dIncludingNegativeZero) {
  std::string out;
  kp::PerceptionWriter w(out);
  w.time(93.6);
  w.joint("hj1", -0.001);    // rounds to -0.00, as printf("%.2f") does
  w.joint("hj2", 0.005);     // the binary value is just above .005: printf rounds it up to 0.01
  w.joint("raj1", 119.455);  // binary value below .455: 119.45
  w.gyro("torso", Eigen::Vector3d(0.0, -1e-9, 1234.567));
  kp::GameStatePercept gs;
  gs.score_left = 2;
  gs.score_right = 1;
  gs.game_time = 101.284;
  gs.play_mode = "PlayOn";
  w.game_state(gs);
  EXPECT_EQ(out,
            "(time (now 93.60))(HJ (n hj1) (ax -0.00))(HJ (n hj2) (ax 0.01))(HJ (n raj1) (ax 119.45))"
            "(GYR (n torso) (rt 0.00 -0.00 1234.57))(GS (sl 2) (sr 1) (t 101.28) (pm PlayOn))");
  // The same as C's printf, which is what rcssserver3d's std::fixed stream uses.
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", 0.005, 119.455, -0.001);
  EXPECT_EQ(std::string(buf), "0.01 119.45 -0.00");
}

// Every recorded perception parses, and writing it back gives the recorded bytes.
TEST(Perception, EveryFixtureLineRoundTripsByteForByte) {
  const char* files[] = {"agent_msgs.txt", "rules_agent_T1.txt", "rules_agent_T2.txt", "rules_agent_O1.txt"};
  std::size_t total = 0, with_see = 0, with_hear = 0, with_players = 0, with_force = 0;
  for (const char* f : files) {
    KICKLAB_SHARED_FILE_OR_SKIP(path, std::string("fixtures/rcssserver3d/") + f);
    const auto lines = kicklab::testing::read_lines(path);
    ASSERT_GT(lines.size(), 100u) << f;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      kp::Perception p;
      try {
        p = kp::parse_perception(lines[i]);
      } catch (const kp::ParseError& e) {
        FAIL() << f << ":" << i + 1 << ": " << e.what();
      }
      EXPECT_TRUE(p.unknown.empty()) << f << ":" << i + 1;
      ASSERT_EQ(kp::write_perception(p), lines[i]) << f << ":" << i + 1;
      ++total;
      with_see += p.see.has_value();
      with_hear += !p.hear.empty();
      with_players += p.see && !p.see->players.empty();
      with_force += !p.forces.empty();
    }
  }
  // The recordings cover every kind of item (README of the fixtures).
  EXPECT_GT(total, 2000u);
  EXPECT_GT(with_see, 600u);
  EXPECT_GE(with_hear, 9u);
  EXPECT_GT(with_players, 500u);
  EXPECT_GT(with_force, 500u);
}

TEST(PerceptionParser, ReusedParserGivesWhatAFreshParseGives) {
  kp::PerceptionParser parser;
  const std::string see =
      "(time (now 3.00))(See (B (pol 1.00 2.00 3.00)) (L (pol 1.00 2.00 3.00) (pol 4.00 5.00 6.00)))";
  EXPECT_EQ(kp::write_perception(parser.parse(kFirst)), kFirst);
  EXPECT_EQ(kp::write_perception(parser.parse(see)), see);  // nothing of the first message left over
  EXPECT_TRUE(parser.parse(see).joints.empty());
  EXPECT_THROW(parser.parse("(time (now 1.00)"), kp::ParseError);
  EXPECT_EQ(kp::write_perception(parser.parse(kFirst)), kFirst);
}
