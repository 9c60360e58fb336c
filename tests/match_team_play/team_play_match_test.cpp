// Issue 10's acceptance on the embedded simulator: the goalie saving a scripted shot that scores against a
// team without one. (The full-game check, nobody off the field or idle, is not here yet: players the
// referee puts off the field after a fall sometimes fail to get up there for minutes; see issue 10.)
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include "match/match.hpp"
#include "server/simulation.hpp"
#include "sim/world.hpp"

namespace kicklab::match {
namespace {

// Shots at the left goal 3 s into the game (play on from 1 s), 9 m/s from 5 m out, passing the goalie's
// spot on either side: every one scores against the "stand" team (its goalie does not move); the final
// team's goalie dives (dive_left / dive_right as soon as its ball filter sees the ball will pass within
// reach) and saves at least one.
struct Shot {
  MatchResult result;
  double goalie_lowest_z = 1e9;  // the left goalie's torso, lowest after the shot (m): < 0.2 lying
};

Shot shot(const std::string& left, double y) {
  Shot out;
  MatchConfig c;
  c.on_simulation = [&out](const server::Simulation& sim) {
    if (sim.game_state().time() < 3.0) return;
    const std::optional<server::AgentId> goalie = sim.find_agent(protocol::Side::Left, 1);
    const std::optional<server::AgentInfo> info = goalie ? sim.agent(*goalie) : std::nullopt;
    if (!info || !info->robot) return;
    out.goalie_lowest_z = std::min(out.goalie_lowest_z, sim.world().torso_pose(*info->robot).translation().z());
  };
  c.left.strategy = left;
  c.right.strategy = "stand";
  c.seed = 2;
  c.physics = sim::PhysicsMode::Fast;
  c.rules.half_time = 7.0;
  c.rules.single_half = true;
  // PlayOn first: the rules pin the ball during the kick-off (rcssserver3d.md 7.3).
  c.trainer_events.push_back({1.0, "(playMode PlayOn)"});
  c.trainer_events.push_back({3.0, fmt::format("(ball (pos -10.0 {} 0.042)(vel -9.0 0.0 0.0))", y)});
  out.result = play_match(c);
  return out;
}

TEST(TeamPlayMatch, TheGoalieSavesScriptedShotsThatScoreWithoutIt) {
  int saved = 0, dives = 0;
  const double ys[] = {0.5, 0.3, 0.7, -0.5};
  for (const double y : ys) {
    const Shot without = shot("stand", y);
    const Shot with = shot("final", y);
    std::printf("shot at y = %+.1f: %d against stand, %d against final (its goalie's torso down to %.2f m)\n", y,
                without.result.score_right, with.result.score_right, with.goalie_lowest_z);
    EXPECT_EQ(without.result.score_right, 1) << "the scripted shot at y = " << y << " must score against a goal nobody keeps";
    EXPECT_GT(without.goalie_lowest_z, 0.25) << "the stand team's goalie does not dive";
    dives += with.goalie_lowest_z < 0.2 ? 1 : 0;  // lying: it dived
    if (with.result.score_right == 0) {
      ++saved;
      EXPECT_LT(with.goalie_lowest_z, 0.2) << "a save without a dive at y = " << y;
    }
  }
  std::printf("the final team's goalie dived for %d and saved %d of 4 shots\n", dives, saved);
  EXPECT_EQ(dives, 4) << "the goalie must dive for every shot that passes beside it";
  EXPECT_GE(saved, 1) << "the goalie saved none";
}

}  // namespace
}  // namespace kicklab::match
