// What monitors see of the referee (rcssserver3d.md 7.2): every foul called goes out once as
// (foul <index> <type> <team 1|2> <unum>) in the next monitor message, and a pass mode's score wait as
// (pass_mode_score_wait_left <s>) while it runs.
#include <string>
#include <vector>

#include "scene.hpp"

namespace kicklab::rules_test {
namespace {

std::size_t count(const std::vector<std::string>& messages, const std::string& needle) {
  std::size_t n = 0;
  for (const auto& m : messages) {
    for (std::size_t at = m.find(needle); at != std::string::npos; at = m.find(needle, at + 1)) ++n;
  }
  return n;
}

TEST(MonitorStream, AFoulIsSentOnceWithIndexTypeTeamAndNumber) {
  Scene s({{Side::Left, 2, 0, -5.0, 0.0}, {Side::Right, 3, 0, -5.0, 0.0}});
  std::vector<std::string> messages;
  s.sim().set_monitor_sink([&](const std::string& m, bool) { messages.push_back(m); });
  // Lay L2 down (a sunk move: ODE throws the robot out and it lands lying), then play on.
  s.trainer("(agent (unum 2)(team Left)(move -5 0 0 0))");
  s.run(3.0);
  ASSERT_LT(s.torso(Side::Left, 2).z(), 0.15);
  s.play_mode(PlayMode::PlayOn);
  s.run(16.0);  // GroundMaxTime 15 s, then the call
  ASSERT_EQ(s.sim().referee().fouls().size(), 1u);
  EXPECT_EQ(count(messages, "(foul "), 1u);
  EXPECT_EQ(count(messages, "(foul 1 4 1 2)"), 1u);  // index 1, FT_Incapable, left team, number 2
}

TEST(MonitorStream, APassModesScoreWaitIsSentWhileItRuns) {
  auto extra = std::make_shared<std::string>();
  Scene s({{Side::Left, 1, 0, -3.0, 0.0, extra}, {Side::Left, 2, 0, -6.0, 3.0}, {Side::Right, 1, 0, -6.0, 0.0}});
  std::vector<std::string> messages;
  s.sim().set_monitor_sink([&](const std::string& m, bool) { messages.push_back(m); });
  s.play_mode(PlayMode::PlayOn);
  s.move(Side::Left, 1, 0.0, 0.0, 0.0);
  s.run(0.5);
  const Eigen::Vector3d t = s.torso(Side::Left, 1);
  s.ball(t.x() + 0.3, t.y());
  s.run(0.3);
  EXPECT_EQ(count(messages, "pass_mode_score_wait_left"), 0u);
  *extra = "(pass)";
  s.run(1.0);
  ASSERT_EQ(s.mode(), PlayMode::PassLeft);
  const std::size_t during = count(messages, "pass_mode_score_wait_left");
  EXPECT_GE(during, 20u);  // one per monitor message (every 0.04 s) of the last ~0.95 s
  EXPECT_EQ(count(messages, "pass_mode_score_wait_right"), 0u);
}

TEST(MonitorStream, TheHeaderCarriesTheRulesTheGameIsPlayedWith) {
  referee::RefereeRules rules;
  rules.half_time = 20.0;
  Scene s({{Side::Left, 2, 0, -5.0, 0.0}}, 1, false, rules);
  std::vector<std::string> messages;
  s.sim().set_monitor_sink([&](const std::string& m, bool) { messages.push_back(m); });
  s.run_cycles(2);
  ASSERT_FALSE(messages.empty());
  EXPECT_NE(messages.front().find("(RuleHalfTime 20)"), std::string::npos);
  EXPECT_NE(messages.front().find("(RuleGoalPauseTime 3)"), std::string::npos);
}

}  // namespace
}  // namespace kicklab::rules_test
