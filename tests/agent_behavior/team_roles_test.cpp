// Who takes which role (issue 10, agent/behavior/team_roles.hpp and team_play.hpp's pure parts): every role
// once, f_v for a dynamic strategy, uniform numbers for a static one, the goalie taking the ball in its
// penalty area with a field player covering the goal, the set play's taker left out of onBall, all_ball;
// the goalie's dive; the team view from the world model's estimates.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "agent/behavior/ball_formation.hpp"
#include "agent/behavior/formation.hpp"
#include "agent/behavior/role_assignment.hpp"
#include "agent/behavior/team_play.hpp"
#include "agent/behavior/team_roles.hpp"
#include "agent/core/parameters.hpp"

namespace kicklab::agent {
namespace {

const FormationField kField;

TeamView kickoff_view(const Eigen::Vector2d& ball) {
  const KickoffFormation k = load_default_kickoff_formation();
  TeamView v;
  v.ball = ball;
  for (int u = 1; u <= kTeamSize; ++u) v.players[u - 1] = {k.spot(u).x, k.spot(u).y};
  return v;
}

TeamView random_view(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> x(-14.0, 14.0), y(-9.5, 9.5);
  TeamView v;
  v.ball = {x(rng), y(rng)};
  for (auto& p : v.players) p = {x(rng), y(rng)};
  v.players[0] = {-14.5, 0.3 * y(rng) / 9.5};  // the goalie near its goal
  return v;
}

TEST(TeamRoles, EveryRoleOnceAndTheFieldPlayersMappedByFv) {
  const Strategy s = load_named_strategy("final");
  std::mt19937_64 rng(7);
  int goalie_on_ball = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const TeamView v = random_view(rng);
    const TeamRoles r = decide_team_roles(s, kField, v);
    std::set<int> roles;
    int playing = 0;
    for (int u = 2; u <= kTeamSize; ++u) {
      roles.insert(r.of_unum[u - 1].role);
      playing += r.of_unum[u - 1].on_ball ? 1 : 0;
    }
    EXPECT_EQ(roles.size(), 10u);
    EXPECT_EQ(playing + (r.goalie_on_ball ? 1 : 0), 1);
    goalie_on_ball += r.goalie_on_ball ? 1 : 0;
    if (r.goalie_on_ball) {
      EXPECT_EQ(r.on_ball_unum, 1);
      EXPECT_TRUE(roles.contains(TeamRole::kCover));
      continue;
    }
    EXPECT_EQ(r.of_unum[0].role, TeamRole::kGoalie);
    // The nearest field player is onBall; the others' mapping is f_v of their positions to the other roles.
    int nearest = 2;
    for (int u = 3; u <= kTeamSize; ++u) {
      if ((v.players[u - 1] - v.ball).norm() < (v.players[nearest - 1] - v.ball).norm()) nearest = u;
    }
    EXPECT_EQ(r.on_ball_unum, nearest);
    EXPECT_EQ(s.roles[r.of_unum[r.on_ball_unum - 1].role].name, "onBall");
    const std::vector<Eigen::Vector2d> all_targets = role_positions(s, v.ball, kField);
    std::vector<Eigen::Vector2d> players, targets;
    std::vector<int> unums, role_index;
    for (int u = 2; u <= kTeamSize; ++u) {
      if (u == nearest) continue;
      players.push_back(v.players[u - 1]);
      unums.push_back(u);
    }
    for (std::size_t k = 0; k < all_targets.size(); ++k) {
      if (k == s.on_ball_role()) continue;
      targets.push_back(all_targets[k]);
      role_index.push_back(static_cast<int>(k));
    }
    const std::vector<int> fv = role_assignment(players, targets);
    for (std::size_t i = 0; i < unums.size(); ++i) {
      EXPECT_EQ(r.of_unum[unums[i] - 1].role, role_index[fv[i]]);
      EXPECT_TRUE(r.of_unum[unums[i] - 1].target.isApprox(targets[fv[i]]));
    }
  }
  std::printf("goalie on the ball in %d of 300 random views\n", goalie_on_ball);
}

// The ball in the own penalty area, the goalie nearest: it plays the ball and a field player covers the
// goal in front of its centre. Outside the area the goalie keeps its spot even when it is the nearest.
TEST(TeamRoles, TheGoalieTakesTheBallInItsAreaAndAFieldPlayerCovers) {
  const Strategy s = load_named_strategy("final");
  TeamView v = kickoff_view({-13.8, 0.6});
  v.players[0] = {-14.5, 0.2};
  TeamRoles r = decide_team_roles(s, kField, v);
  ASSERT_TRUE(r.goalie_on_ball);
  EXPECT_TRUE(r.of_unum[0].on_ball);
  EXPECT_EQ(team_role_name(s, r.of_unum[0]), "onBall");
  int covers = 0;
  for (int u = 2; u <= kTeamSize; ++u) {
    if (r.of_unum[u - 1].role != TeamRole::kCover) continue;
    ++covers;
    EXPECT_TRUE(r.of_unum[u - 1].target.isApprox(Eigen::Vector2d(-14.0, 0.0)));
    EXPECT_EQ(team_role_name(s, r.of_unum[u - 1]), "cover");
  }
  EXPECT_EQ(covers, 1);
  // A field player nearer the ball: it is onBall, the goalie stays in goal.
  v.players[2] = {-13.7, 0.5};
  r = decide_team_roles(s, kField, v);
  EXPECT_FALSE(r.goalie_on_ball);
  EXPECT_EQ(r.on_ball_unum, 3);
  EXPECT_EQ(team_role_name(s, r.of_unum[0]), "goalie");
  // Outside the penalty area the goalie never leaves its spot.
  v = kickoff_view({-11.0, 0.0});
  v.players[0] = {-11.3, 0.0};
  r = decide_team_roles(s, kField, v);
  EXPECT_FALSE(r.goalie_on_ball);
  EXPECT_TRUE(r.of_unum[0].target.isApprox(goalie_position(s.goalie, v.ball, kField)));
}

TEST(TeamRoles, StaticGivesRolesByUniformNumberAllBallSendsEveryoneToTheBall) {
  const Strategy st = load_named_strategy("static");
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const TeamView v = random_view(rng);
    const TeamRoles r = decide_team_roles(st, kField, v);
    if (r.goalie_on_ball) continue;
    // By number, but the nearest player plays the ball and its numbered role goes to onBall's owner (#2).
    const int nearest = r.on_ball_unum;
    for (int u = 3; u <= kTeamSize; ++u) {
      EXPECT_LE((v.players[nearest - 1] - v.ball).norm(), (v.players[u - 1] - v.ball).norm());
    }
    for (int u = 2; u <= kTeamSize; ++u) {
      const int expected = u == nearest ? 0 : u == 2 ? nearest - 2 : u - 2;
      EXPECT_EQ(r.of_unum[u - 1].role, expected) << u;
    }
  }
  const Strategy all = load_named_strategy("allball");
  const TeamRoles r = decide_team_roles(all, kField, kickoff_view({2.0, 1.0}));
  for (int u = 2; u <= kTeamSize; ++u) {
    EXPECT_TRUE(r.of_unum[u - 1].on_ball);
    EXPECT_TRUE(r.of_unum[u - 1].target.isApprox(Eigen::Vector2d(2.0, 1.0)));
  }
  EXPECT_EQ(r.of_unum[0].role, TeamRole::kGoalie);
}

// The taker of a set play is never onBall while barred: the nearest other field player is, and the rest
// stay f_v of the other roles.
TEST(TeamRoles, TheTakerLeavesTheBallToTheNearestTeammate) {
  const Strategy s = load_named_strategy("final");
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const TeamView v = random_view(rng);
    const TeamRoles free = decide_team_roles(s, kField, v);
    if (free.goalie_on_ball) continue;
    const int taker = free.on_ball_unum;
    const TeamRoles r = decide_team_roles(s, kField, v, taker);
    EXPECT_NE(r.on_ball_unum, taker);
    int nearest = 0;
    double best = 1e9;
    for (int u = 2; u <= kTeamSize; ++u) {
      if (u == taker) continue;
      const double d = (v.players[u - 1] - v.ball).norm();
      if (d < best) best = d, nearest = u;
    }
    EXPECT_EQ(r.on_ball_unum, nearest);
    std::set<int> roles;
    for (int u = 2; u <= kTeamSize; ++u) roles.insert(r.of_unum[u - 1].role);
    EXPECT_EQ(roles.size(), 10u);
  }
}

// The vote: a suggestion round-trips to the same roles; the assignment most players suggest wins, a tie
// going to the lowest uniform number's; all_ball has nothing to vote on.
TEST(TeamRolesVote, TheMostSuggestedAssignmentWinsTiesToTheLowestNumber) {
  const Strategy s = load_named_strategy("final");
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 50; ++trial) {
    const TeamView v = random_view(rng);
    const TeamRoles r = decide_team_roles(s, kField, v);
    const std::optional<RoleSuggestion> sug = suggestion_of(s, r);
    ASSERT_TRUE(sug);
    const TeamRoles back = roles_of(s, kField, v, *sug);
    EXPECT_EQ(back.goalie_on_ball, r.goalie_on_ball);
    EXPECT_EQ(back.on_ball_unum, r.on_ball_unum);
    for (int u = 1; u <= kTeamSize; ++u) {
      EXPECT_EQ(back.of_unum[u - 1].role, r.of_unum[u - 1].role) << u;
      EXPECT_TRUE(back.of_unum[u - 1].target.isApprox(r.of_unum[u - 1].target)) << u;
      EXPECT_EQ(back.of_unum[u - 1].on_ball, r.of_unum[u - 1].on_ball) << u;
    }
  }
  RoleSuggestion a, b;
  for (std::uint8_t i = 0; i < 10; ++i) a.slot_of_field_player[i] = b.slot_of_field_player[i] = i;
  std::swap(b.slot_of_field_player[0], b.slot_of_field_player[1]);
  EXPECT_EQ(*vote({{5, a}, {3, b}, {7, a}}), a);           // two against one
  EXPECT_EQ(*vote({{5, a}, {3, b}}), b);                   // a tie: number 3's
  EXPECT_EQ(*vote({{9, b}, {2, a}, {4, b}, {6, a}}), a);   // a tie: number 2's
  EXPECT_FALSE(vote({}).has_value());
  EXPECT_FALSE(suggestion_of(load_named_strategy("allball"), decide_team_roles(s, kField, kickoff_view({0, 0}))));
}

TEST(TeamPlayDive, DivesTowardABallThatWillPassBesideTheGoalie) {
  const TeamPlayParams p = TeamPlayParams::from(load_agent_parameters(0));
  SelfPose self;
  self.position = {-14.5, 0.0};
  self.heading = 0.0;  // facing the field: its left is +y
  BallEstimate ball;
  ball.known = true;
  ball.position = {-12.0, 0.6};
  ball.velocity = {-4.0, 0.0};
  EXPECT_EQ(dive_for(ball, self, p, kField), "dive_left");
  ball.position = {-12.0, -0.6};
  EXPECT_EQ(dive_for(ball, self, p, kField), "dive_right");
  ball.position = {-12.0, 0.05};  // at the goalie: it stops it standing
  EXPECT_EQ(dive_for(ball, self, p, kField), "");
  ball.position = {-12.0, 3.0};  // wide of the goal
  EXPECT_EQ(dive_for(ball, self, p, kField), "");
  ball.position = {-12.0, 0.6};
  ball.velocity = {-0.2, 0.0};  // too slow: it will not arrive within the horizon
  EXPECT_EQ(dive_for(ball, self, p, kField), "");
  ball.velocity = {2.0, 0.0};  // rolling away
  EXPECT_EQ(dive_for(ball, self, p, kField), "");
  // Facing its own goal (turned round), the goalie's left is -y.
  self.heading = 3.14159;
  ball.velocity = {-4.0, 0.0};
  EXPECT_EQ(dive_for(ball, self, p, kField), "dive_right");
}

TEST(TeamPlayView, TheTeamBallIsOwnWhenFreshElseTheFreshestHeard) {
  GameInfo game;
  game.unum = 4;
  game.server_time = 100.0;
  game.game_time = 50.0;
  BodyState body;
  SelfPose self;
  self.position = {1.0, 2.0};
  BallEstimate ball;
  ball.known = true;
  ball.position = {3.0, 3.0};
  ball.last_seen_time = 99.0;
  Players players;
  PlayerEstimate mate;
  mate.unum = 7;
  mate.position = {-2.0, 1.0};
  mate.last_seen_time = 99.5;
  mate.ball_known = true;
  mate.ball = {5.0, -1.0};
  mate.ball_seen_time = 49.0;
  players.teammates.push_back(mate);
  MotionStatus motion;
  const KickoffFormation kickoff = load_default_kickoff_formation();
  const BehaviorInput in{game, body, self, ball, players, motion};
  std::optional<TeamView> v = team_view(in, kickoff, 4.0);
  ASSERT_TRUE(v);
  EXPECT_TRUE(v->ball.isApprox(Eigen::Vector2d(3.0, 3.0)));
  EXPECT_TRUE(v->players[3].isApprox(self.position));
  EXPECT_TRUE(v->players[6].isApprox(mate.position));
  EXPECT_TRUE(v->players[1].isApprox(Eigen::Vector2d(kickoff.spot(2).x, kickoff.spot(2).y)));
  // Our own sighting too old: the teammate's.
  ball.last_seen_time = 90.0;
  v = team_view(in, kickoff, 4.0);
  ASSERT_TRUE(v);
  EXPECT_TRUE(v->ball.isApprox(Eigen::Vector2d(5.0, -1.0)));
  // Theirs too old as well: nobody knows.
  players.teammates[0].ball_seen_time = 40.0;
  EXPECT_FALSE(team_view(in, kickoff, 4.0));
}

}  // namespace
}  // namespace kicklab::agent
