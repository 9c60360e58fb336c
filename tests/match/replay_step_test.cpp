// --replay-step: a replay with frames every 0.2 s instead of every monitor step (0.04 s) has a fifth of the
// frames, and, because each frame carries every change since the last one, ends in the same state.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "match/match.hpp"
#include "match/replay_reader.hpp"
#include "match/replay_summary.hpp"
#include "temp_file.hpp"

namespace {

std::vector<std::string> read_all(const std::filesystem::path& file) {
  kicklab::match::ReplayReader reader(file);
  std::vector<std::string> out;
  while (auto m = reader.next()) out.push_back(std::move(*m));
  return out;
}

kicklab::match::MatchConfig game(const std::filesystem::path& replay, double step) {
  kicklab::match::MatchConfig c;
  c.left.strategy = "stand";
  c.right.strategy = "wiggle";
  c.physics = kicklab::sim::PhysicsMode::Fast;
  c.rules.half_time = 2.0;
  c.seed = 5;
  c.replay = replay;
  c.replay_step = step;
  return c;
}

TEST(ReplayStep, AFifthOfTheFramesAndTheSameEnd) {
  const auto fine = kicklab::testing::unique_temp_path("step_fine.log.gz");
  const auto coarse = kicklab::testing::unique_temp_path("step_coarse.log.gz");
  const auto a = kicklab::match::play_match(game(fine, 0.04));
  const auto b = kicklab::match::play_match(game(coarse, 0.2));
  ASSERT_TRUE(a.completed);
  ASSERT_TRUE(b.completed);
  EXPECT_EQ(a.cycles, b.cycles);
  const auto fa = read_all(fine);
  const auto fb = read_all(coarse);
  EXPECT_NEAR(static_cast<double>(fb.size()) / static_cast<double>(fa.size()), 0.2, 0.03);
  const auto sa = kicklab::match::summarize_replay(fine);
  const auto sb = kicklab::match::summarize_replay(coarse);
  EXPECT_EQ(sa.score_left, sb.score_left);
  EXPECT_EQ(sa.play_modes.back().mode, sb.play_modes.back().mode);
  EXPECT_NEAR(sa.duration(), sb.duration(), 0.21);
  std::filesystem::remove(fine);
  std::filesystem::remove(coarse);
}

}  // namespace
