// Ball Kalman filter (against a synthetic rolling ball and the simulator's own rolling friction) and the
// team message codec.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <random>

#include "agent/world/ball_filter.hpp"
#include "agent/world/team_message.hpp"
#include "server/simulation.hpp"
#include "synthetic.hpp"

namespace kicklab::agent_test {
namespace {

// A ball rolling with v = v0 exp(-k t), seen every 3rd cycle for 1.2 s with 3 cm noise: the filter's
// prediction 1 s past the last sighting lands within 8 cm of where the ball is then (it rolls ~0.3 m in
// that second, so standing still would be ~4 times worse).
TEST(BallFilter, PredictsARollingBall) {
  const agent::BallFilterParams params = agent::BallFilterParams::from(world_parameters());
  agent::BallFilter filter(params);
  agent::BallEstimate ball;
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 0.03);
  const Eigen::Vector2d p0(1.0, -2.0), v0(1.5, 0.8);
  const double k = params.decay_rate;
  auto truth = [&](double t) -> Eigen::Vector2d { return p0 + v0 * (1.0 - std::exp(-k * t)) / k; };
  const int seen_cycles = 60;
  for (int i = 1; i <= seen_cycles; ++i) {
    filter.predict(0.02, ball);
    if (i % 3 == 0) {
      const Eigen::Vector2d z = truth(0.02 * i) + Eigen::Vector2d(noise(rng), noise(rng));
      filter.measure(z, 0.03, 0.02 * i, ball);
    }
  }
  const double t_last = 0.02 * seen_cycles;
  EXPECT_LT((ball.position - truth(t_last)).norm(), 0.04);
  EXPECT_LT((ball.velocity - v0 * std::exp(-k * t_last)).norm(), 0.15);
  const double rolled = (truth(t_last + 1.0) - truth(t_last)).norm();
  EXPECT_GT(rolled, 0.25);
  EXPECT_LT((ball.predict(1.0) - truth(t_last + 1.0)).norm(), 0.08);
  for (int i = 0; i < 50; ++i) filter.predict(0.02, ball);  // 1 s unseen
  EXPECT_LT((ball.position - truth(t_last + 1.0)).norm(), 0.08);
}

TEST(BallFilter, JumpRestartsTheFilter) {
  agent::BallFilter filter(agent::BallFilterParams::from(world_parameters()));
  agent::BallEstimate ball;
  for (int i = 0; i < 10; ++i) filter.measure({0.0, 0.0}, 0.03, 0.06 * i, ball);
  filter.measure({5.0, 5.0}, 0.03, 1.0, ball);  // a trainer moved it
  EXPECT_NEAR(ball.position.x(), 5.0, 1e-9);
  EXPECT_NEAR(ball.velocity.norm(), 0.0, 1e-9);
}

// The decay rate in data/agent/defaults/world.toml is what the simulator's ball does: roll one with the
// trainer and fit log(speed) over time while it rolls.
TEST(BallFilter, DecayRateMatchesTheSimulator) {
  server::SimulationOptions o;
  o.noise = false;
  server::Simulation sim(o);
  sim.receive_trainer("(playMode PlayOn)");
  sim.receive_trainer("(ball (pos -8 0 0.042)(vel 4 0 0))");
  std::vector<double> t, log_v;
  sim.cycle();
  Eigen::Vector3d before = sim.world().ball_position();
  for (int i = 0; i < 200; ++i) {
    sim.cycle();
    const Eigen::Vector3d now = sim.world().ball_position();
    const double v = (now - before).head<2>().norm() / 0.02;
    before = now;
    const double time = 0.02 * (i + 0.5);
    if (time > 0.2 && v > 0.2) {  // rolling (after the first slide), before it nearly stops
      t.push_back(time);
      log_v.push_back(std::log(v));
    }
  }
  ASSERT_GT(t.size(), 20u);
  double mt = 0, mv = 0;
  for (std::size_t i = 0; i < t.size(); ++i) mt += t[i], mv += log_v[i];
  mt /= t.size();
  mv /= t.size();
  double num = 0, den = 0;
  for (std::size_t i = 0; i < t.size(); ++i) num += (t[i] - mt) * (log_v[i] - mv), den += (t[i] - mt) * (t[i] - mt);
  const double fitted = -num / den;
  const double param = world_parameters().get("world.ball.decay_rate");
  RecordProperty("fitted_decay_rate", std::to_string(fitted));
  EXPECT_NEAR(fitted, param, 0.1 * param) << "fitted " << fitted;
}

TEST(TeamMessage, RoundTrip) {
  agent::TeamMessage m;
  m.unum = 9;
  m.game_time = 1400.0;  // past one 16-bit wrap of cycles (1310.72 s)
  m.position = {-4.25, 3.5};
  m.fallen = true;
  m.ball_known = true;
  m.ball = {10.2, -6.7};
  m.ball_seen_time = 1399.5;
  const std::string text = agent::encode_team_message(m);
  EXPECT_EQ(text.size(), agent::kTeamMessageLength);
  EXPECT_LE(text.size(), 20u);
  for (const char c : text) {
    EXPECT_TRUE(c > 0x20 && c < 0x7f && c != '(' && c != ')') << c;
  }
  const auto d = agent::decode_team_message(text, 1400.04, 0.1);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->unum, 9);
  EXPECT_NEAR(d->game_time, 1400.0, 1e-9);
  EXPECT_NEAR(d->ball_seen_time, 1399.5, 1e-9);
  EXPECT_TRUE(d->fallen);
  EXPECT_TRUE(d->ball_known);
  EXPECT_NEAR(d->position.x(), -4.25, 0.025);
  EXPECT_NEAR(d->position.y(), 3.5, 0.02);
  EXPECT_NEAR(d->ball.x(), 10.2, 0.02);
  EXPECT_NEAR(d->ball.y(), -6.7, 0.015);
}

// Team play's role suggestion rides along (18 characters): any permutation of the 10 field roles and the
// goalie bit come back as sent, the plain fields too; a bad permutation is refused when encoding, a rank
// beyond 10! or a damaged character when decoding.
TEST(TeamMessage, RoleSuggestionRoundTrip) {
  agent::TeamMessage m;
  m.unum = 4;
  m.game_time = 33.0;
  m.position = {1.0, -2.0};
  m.ball_known = true;
  m.ball = {3.0, 4.0};
  m.ball_seen_time = 32.9;
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    agent::RoleSuggestion r;
    for (std::uint8_t i = 0; i < 10; ++i) r.slot_of_field_player[i] = i;
    std::shuffle(r.slot_of_field_player.begin(), r.slot_of_field_player.end(), rng);
    r.goalie_on_ball = trial % 3 == 0;
    if (trial == 0) std::reverse(r.slot_of_field_player.begin(), r.slot_of_field_player.end());  // the last rank
    m.roles = r;
    const std::string text = agent::encode_team_message(m);
    ASSERT_EQ(text.size(), agent::kTeamMessageWithRolesLength);
    const auto d = agent::decode_team_message(text, 33.02, 0.1);
    ASSERT_TRUE(d.has_value()) << text;
    ASSERT_TRUE(d->roles.has_value());
    EXPECT_EQ(*d->roles, r);
    EXPECT_EQ(d->unum, 4);
    EXPECT_NEAR(d->ball.x(), 3.0, 0.02);
    std::string damaged = text;
    damaged[15] = damaged[15] == 'a' ? 'b' : 'a';
    EXPECT_FALSE(agent::decode_team_message(damaged, 33.02, 0.1));
  }
  m.roles = agent::RoleSuggestion{};  // all zeros: not a permutation
  EXPECT_THROW(agent::encode_team_message(m), std::invalid_argument);
  m.roles.reset();
  EXPECT_EQ(agent::encode_team_message(m).size(), agent::kTeamMessageLength);
  EXPECT_FALSE(agent::decode_team_message(agent::encode_team_message(m), 33.02, 0.1)->roles.has_value());
}

TEST(TeamMessage, GarbageAndStaleMessagesRejected) {
  agent::TeamMessage m;
  m.unum = 3;
  m.game_time = 12.0;
  const std::string good = agent::encode_team_message(m);
  ASSERT_TRUE(agent::decode_team_message(good, 12.0, 0.1));
  EXPECT_FALSE(agent::decode_team_message(good, 12.5, 0.1));  // too old
  EXPECT_FALSE(agent::decode_team_message("", 12.0, 0.1));
  EXPECT_FALSE(agent::decode_team_message("hello123", 12.0, 0.1));
  EXPECT_FALSE(agent::decode_team_message(good.substr(0, 13), 12.0, 0.1));
  EXPECT_FALSE(agent::decode_team_message(good + "a", 12.0, 0.1));
  std::string bad_char = good;
  bad_char[4] = '!';
  EXPECT_FALSE(agent::decode_team_message(bad_char, 12.0, 0.1));
  int accepted = 0;  // every single-character change of a payload character is caught by the check
  for (std::size_t i = 0; i + 1 < good.size(); ++i) {
    std::string t = good;
    t[i] = t[i] == 'a' ? 'b' : 'a';
    accepted += agent::decode_team_message(t, 12.0, 0.1).has_value() ? 1 : 0;
  }
  EXPECT_EQ(accepted, 0);
  std::string swapped = good;
  std::swap(swapped[0], swapped[5]);
  ASSERT_NE(swapped, good);
  EXPECT_FALSE(agent::decode_team_message(swapped, 12.0, 0.1));
  m.unum = 12;
  EXPECT_THROW(agent::encode_team_message(m), std::invalid_argument);
}

}  // namespace
}  // namespace kicklab::agent_test
