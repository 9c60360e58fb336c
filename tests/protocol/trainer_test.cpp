#include "protocol/trainer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "shared_dir.hpp"

namespace kp = kicklab::protocol;

namespace {

std::vector<kp::TrainerCommand> decode_ok(const std::string& text) {
  std::vector<kp::ActionFault> faults;
  auto out = kp::decode_trainer(text, faults);
  EXPECT_TRUE(faults.empty()) << text << ": " << (faults.empty() ? "" : faults[0].what);
  return out;
}

}  // namespace

TEST(Trainer, DecodesEveryCommandOfTheSpec) {
  const auto cmds = decode_ok(
      "(agent (unum 1)(team Left)(pos -5.0 1.0 0.4))(agent (unum 2)(team Right)(move -6.0 -1.0 0.4 90))"
      "(agent (unum 1)(team Left)(battery 100))(agent)(ball (pos 1.0 2.0 0.042)(vel 0 0 0))(ball (vel 3.0 "
      "0.0 0.0))"
      "(playMode PlayOn)(kickOff None)(dropBall)(time 100)(score (left 2)(right 1))(select (unum -1))(select)"
      "(kill (unum 2)(team Left))(kill)(repos (unum 1)(team Right))(reqfullstate)(killsim)(getAck)");
  ASSERT_EQ(cmds.size(), 19u);
  const auto& a0 = std::get<kp::TrainerAgent>(cmds[0]);
  EXPECT_EQ(a0.unum, 1);
  EXPECT_EQ(a0.team, kp::Side::Left);
  EXPECT_DOUBLE_EQ(a0.pos->x(), -5.0);
  EXPECT_DOUBLE_EQ(a0.pos->z(), 0.4);
  const auto& a1 = std::get<kp::TrainerAgent>(cmds[1]);
  EXPECT_EQ(a1.team, kp::Side::Right);
  EXPECT_DOUBLE_EQ(a1.move_pos->y(), -1.0);
  EXPECT_DOUBLE_EQ(*a1.move_rot_deg, 90.0);
  EXPECT_FALSE(a1.pos);
  EXPECT_DOUBLE_EQ(*std::get<kp::TrainerAgent>(cmds[2]).battery, 100.0);
  EXPECT_FALSE(std::get<kp::TrainerAgent>(cmds[3]).unum);
  const auto& b = std::get<kp::TrainerBall>(cmds[4]);
  EXPECT_DOUBLE_EQ(b.pos->y(), 2.0);
  EXPECT_DOUBLE_EQ(b.vel->norm(), 0.0);
  EXPECT_FALSE(std::get<kp::TrainerBall>(cmds[5]).pos);
  EXPECT_EQ(std::get<kp::TrainerPlayMode>(cmds[6]).name, "PlayOn");
  EXPECT_EQ(std::get<kp::TrainerKickOff>(cmds[7]).side, kp::Side::None);
  EXPECT_TRUE(std::holds_alternative<kp::TrainerDropBall>(cmds[8]));
  EXPECT_DOUBLE_EQ(std::get<kp::TrainerTime>(cmds[9]).time, 100.0);
  EXPECT_EQ(std::get<kp::TrainerScore>(cmds[10]).left, 2);
  EXPECT_EQ(std::get<kp::TrainerScore>(cmds[10]).right, 1);
  EXPECT_EQ(std::get<kp::TrainerSelect>(cmds[11]).unum, -1);
  EXPECT_FALSE(std::get<kp::TrainerSelect>(cmds[12]).unum);
  EXPECT_EQ(std::get<kp::TrainerKill>(cmds[13]).unum, 2);
  EXPECT_FALSE(std::get<kp::TrainerKill>(cmds[14]).team);
  EXPECT_EQ(std::get<kp::TrainerRepos>(cmds[15]).team, kp::Side::Right);
  EXPECT_TRUE(std::holds_alternative<kp::TrainerReqFullState>(cmds[16]));
  EXPECT_TRUE(std::holds_alternative<kp::TrainerKillSim>(cmds[17]));
  EXPECT_TRUE(std::holds_alternative<kp::TrainerGetAck>(cmds[18]));
}

TEST(Trainer, FaultsAreReportedAndTheOtherCommandsKept) {
  struct Case {
    std::string text;
    std::size_t offset;
    const char* what;
  };
  const Case cases[] = {
      {"(dropBall)(fly away)(killsim)", 10, "unknown trainer command"},
      {"(dropBall)(ball (pos 1 2))(killsim)", 16, "3 numbers"},
      {"(dropBall)(ball (pos 1 2 inf))(killsim)", 25, "not a number"},
      {"(dropBall)(agent (unum x))(killsim)", 17, "unum"},
      {"(dropBall)(agent (team Blue))(killsim)", 17, "team"},
      {"(dropBall)(agent (spin 3))(killsim)", 17, "unknown key"},
      {"(dropBall)(kickOff Up)(killsim)", 10, "kickOff"},
      {"(dropBall)(score (left 1.5))(killsim)", 17, "score"},
      {"(dropBall)(time)(killsim)", 10, "time"},
      {"(dropBall)(dropBall now)(killsim)", 10, "no arguments"},
      {"(dropBall)(playMode)(killsim)", 10, "playMode"},
      {"(dropBall)(ball \x7f)(killsim)", 16, "printable"},
      {"(dropBall))(killsim)", 10, "unexpected ')'"},
  };
  for (const Case& c : cases) {
    std::vector<kp::ActionFault> faults;
    const auto cmds = kp::decode_trainer(c.text, faults);
    ASSERT_EQ(faults.size(), 1u) << c.text;
    EXPECT_EQ(faults[0].offset, c.offset) << c.text << ": " << faults[0].what;
    EXPECT_NE(faults[0].what.find(c.what), std::string::npos) << c.text << ": " << faults[0].what;
    ASSERT_EQ(cmds.size(), 2u) << c.text;
    EXPECT_TRUE(std::holds_alternative<kp::TrainerDropBall>(cmds[0]));
    EXPECT_TRUE(std::holds_alternative<kp::TrainerKillSim>(cmds[1]));
  }
}

TEST(Trainer, WriteThenDecodeRoundTripsEveryKind) {
  kp::TrainerAgent agent;
  agent.unum = 3;
  agent.team = kp::Side::Right;
  agent.move_pos = Eigen::Vector3d(-6.0, -1.25, 0.4);
  agent.move_rot_deg = 1.0 / 3.0;
  kp::TrainerBall ball{Eigen::Vector3d(14.0, 0.3, 0.042), Eigen::Vector3d(4.0, 0.0, -0.5)};
  const std::vector<kp::TrainerCommand> cmds = {agent,
                                                ball,
                                                kp::TrainerPlayMode{"corner_kick_left"},
                                                kp::TrainerKickOff{kp::Side::Left},
                                                kp::TrainerDropBall{},
                                                kp::TrainerTime{12.5},
                                                kp::TrainerScore{2, std::nullopt},
                                                kp::TrainerSelect{1, kp::Side::Left},
                                                kp::TrainerKill{},
                                                kp::TrainerRepos{1, kp::Side::Right},
                                                kp::TrainerReqFullState{},
                                                kp::TrainerKillSim{},
                                                kp::TrainerGetAck{}};
  std::string all;
  for (const auto& c : cmds) all += kp::write_trainer(c);
  const auto back = decode_ok(all);
  ASSERT_EQ(back.size(), cmds.size());
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    EXPECT_EQ(back[i].index(), cmds[i].index());
    EXPECT_EQ(kp::write_trainer(back[i]), kp::write_trainer(cmds[i]));
  }
  const auto& a = std::get<kp::TrainerAgent>(back[0]);
  EXPECT_EQ(*a.move_rot_deg, 1.0 / 3.0);  // exact
  EXPECT_EQ(a.move_pos->y(), -1.25);
  EXPECT_EQ(kp::write_trainer(cmds[2]), "(playMode corner_kick_left)");
  EXPECT_EQ(kp::write_trainer(cmds[7]), "(select (unum 1)(team Left))");
  EXPECT_EQ(kp::write_trainer(cmds[8]), "(kill)");
  EXPECT_EQ(kp::write_trainer(cmds[1]), "(ball (pos 14 0.3 0.042)(vel 4 0 -0.5))");
  EXPECT_EQ(kp::write_trainer(cmds[6]), "(score (left 2))");
}

// Every command the recordings sent to rcssserver3d decodes, and its written form decodes to the same.
TEST(Trainer, EveryRecordedCommandDecodes) {
  std::size_t n = 0;
  for (const char* f : {"trainer_cmds.json", "rules_cmds.json"}) {
    KICKLAB_SHARED_FILE_OR_SKIP(path, std::string("fixtures/rcssserver3d/") + f);
    std::ifstream in(path);
    const auto json = nlohmann::json::parse(in);
    for (const auto& pair : json) {
      const std::string text = pair.at(1).get<std::string>();
      const auto cmds = decode_ok(text);
      ASSERT_EQ(cmds.size(), 1u) << text;
      const auto again = decode_ok(kp::write_trainer(cmds[0]));
      ASSERT_EQ(again.size(), 1u);
      EXPECT_EQ(kp::write_trainer(again[0]), kp::write_trainer(cmds[0]));
      ++n;
    }
  }
  EXPECT_EQ(n, 20u);
}
