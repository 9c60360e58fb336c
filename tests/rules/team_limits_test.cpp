// Team and robot-type limits at init (rcssserver3d.md 2.5, 3.4): at most 11 players a side, at most 7 robots
// of one type, at least 3 types, and any two types together at most 9. A refused init leaves the player
// without a team (it never gets a side or a number).
#include "referee/team_composition.hpp"

#include <algorithm>

#include "scene.hpp"

namespace kicklab::rules_test {
namespace {

using referee::robot_type_refusal;
using referee::RefereeRules;

TEST(TeamComposition, AtMostSevenRobotsOfOneType) {
  std::vector<int> team(7, 0);
  const auto refusal = robot_type_refusal(team, 0, RefereeRules{});
  ASSERT_TRUE(refusal.has_value());
  EXPECT_NE(refusal->find("No more robots of type 0"), std::string::npos) << *refusal;
  EXPECT_FALSE(robot_type_refusal(team, 1, RefereeRules{}).has_value());
  team.pop_back();
  EXPECT_FALSE(robot_type_refusal(team, 0, RefereeRules{}).has_value());
}

TEST(TeamComposition, AnyTwoTypesTogetherAtMostNine) {
  const std::vector<int> team{0, 0, 0, 0, 0, 1, 1, 1, 1};  // 5 + 4 = 9
  EXPECT_TRUE(robot_type_refusal(team, 0, RefereeRules{}).has_value());
  EXPECT_TRUE(robot_type_refusal(team, 1, RefereeRules{}).has_value());
  EXPECT_FALSE(robot_type_refusal(team, 2, RefereeRules{}).has_value());
}

TEST(TeamComposition, OnceTheFreeSlotsOnlyJustSufficeOnlyUnusedTypesAreAccepted) {
  RefereeRules rules;
  rules.max_sum_two_robot_types = 11;  // isolate the minimum-types rule
  std::vector<int> team{0, 0, 0, 0, 0, 0, 0, 1, 1};  // 9 players, 2 types, 2 slots left, 1 type missing
  EXPECT_FALSE(robot_type_refusal(team, 1, rules).has_value());
  team.push_back(1);  // 1 slot left, 1 type missing: only a new type
  const auto refusal = robot_type_refusal(team, 1, rules);
  ASSERT_TRUE(refusal.has_value());
  EXPECT_NE(refusal->find("at least 3 different types"), std::string::npos) << *refusal;
  EXPECT_FALSE(robot_type_refusal(team, 3, rules).has_value());
}

TEST(TeamComposition, ALegalElevenPasses) {
  std::vector<int> team;
  for (int type : {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4}) {
    EXPECT_FALSE(robot_type_refusal(team, type, RefereeRules{}).has_value()) << "at player " << team.size() + 1;
    team.push_back(type);
  }
}

int players_with_side(Scene& s, Side side) {
  const auto agents = s.sim().agents();
  return static_cast<int>(std::count_if(agents.begin(), agents.end(), [&](const auto& a) { return a.side == side; }));
}

TEST(TeamLimits, TheEighthRobotOfOneTypeIsRefusedAtInit) {
  std::vector<ScenePlayer> players;
  for (int n = 1; n <= 8; ++n) players.push_back({Side::Left, n, 0, -2.0 - n, 0.0});
  Scene s(players);
  EXPECT_EQ(players_with_side(s, Side::Left), 7);
  EXPECT_FALSE(s.sim().find_agent(Side::Left, 8).has_value());
}

TEST(TeamLimits, ATwelfthPlayerIsRefusedAtInit) {
  std::vector<ScenePlayer> players;
  const int types[] = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 0};
  for (int n = 0; n < 12; ++n) players.push_back({Side::Left, n < 11 ? n + 1 : 0, types[n], -1.0 - n, 0.0});
  Scene s(players);
  EXPECT_EQ(players_with_side(s, Side::Left), 11);
}

}  // namespace
}  // namespace kicklab::rules_test
