// The ask/tell contract of Clop, determinism, save/restore exactness, and the cost of ask+tell in 12-D.
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <random>

#include "helpers.hpp"

using namespace kicklab::opt;
using namespace kicklab::opt::clop::testing;

namespace {

double log1d_outcome(const std::vector<double>& x, std::mt19937_64& rng) {
  const double v = 2.0 * x[0] + 1.0;
  return win_loss(2.0 * std::log(2.0 * v + 2.1) - 2.0 * v - 1.0, rng);
}

double bowl_2d(const std::vector<double>& x, std::mt19937_64& rng) {
  return -(x[0] - 0.3) * (x[0] - 0.3) - 2.0 * (x[1] + 0.2) * (x[1] + 0.2) + 0.1 * gaussian(rng);
}

ClopSettings fast_settings(ClopSettings::Outcome outcome) {
  ClopSettings s;
  s.outcome = outcome;
  s.gibbs_steps_per_dim = 100;
  return s;
}

}  // namespace

TEST(Clop, FirstAskIsTheExpertPointThenSamplesInsideTheBox) {
  const SearchSpace space({{"a", 0.0, 10.0, 7.5}, {"b", -2.0, 2.0, -1.0}});
  ClopSettings s = fast_settings(ClopSettings::Outcome::Real);
  s.batch = 3;
  Clop clop(space, s, 2, 1);
  EXPECT_EQ(clop.best(), space.initial());
  EXPECT_EQ(clop.best_fitness(), -std::numeric_limits<double>::infinity());
  const std::vector<Candidate> first = clop.ask();
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[0].x, space.initial());
  for (const Candidate& c : first) {
    EXPECT_EQ(c.trials, 2);
    EXPECT_TRUE(space.contains(c.x));
  }
  EXPECT_NE(first[1].x, first[2].x);
  std::vector<Evaluation> evals;
  for (const Candidate& c : first) evals.push_back({c, {{1.0, true}, {3.0, true}}});
  const std::vector<Verdict> v = clop.tell(evals);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].fitness, 2.0);
  EXPECT_EQ(v[0].info["weight"], 1.0);
  EXPECT_TRUE(v[0].info["mean"].is_null());  // no fit before 6 points (the 2-D quadratic's coefficients)
  EXPECT_EQ(v[0].info["samples"], 6);
  EXPECT_EQ(clop.best_fitness(), 2.0);  // no model yet: the mean outcome
}

TEST(Clop, ContractViolationsThrow) {
  const SearchSpace space = unit_space(1);
  Clop clop(space, fast_settings(ClopSettings::Outcome::WinLoss), 1, 1);
  EXPECT_THROW(clop.tell({}), OptError);
  const std::vector<Candidate> c = clop.ask();
  EXPECT_THROW(clop.ask(), OptError);
  EXPECT_THROW(clop.save(), OptError);
  EXPECT_THROW(clop.tell({}), OptError);                                 // missing evaluation
  EXPECT_THROW(clop.tell({{c[0], {{1.0, true}, {0.0, true}}}}), OptError);  // 2 outcomes for 1 trial
  EXPECT_THROW(clop.tell({{c[0], {{0.3, true}}}}), OptError);             // not a win/loss/draw
  Candidate other = c[0];
  other.id += 100;
  EXPECT_THROW(clop.tell({{other, {{1.0, true}}}}), OptError);
  EXPECT_NO_THROW(clop.tell({{c[0], {{0.5, true}}}}));  // a draw
  EXPECT_THROW(Clop(space, ClopSettings{}, 0, 1), OptError);

  nlohmann::json state = clop.save();
  Clop wrong_space(unit_space(2), ClopSettings{}, 1, 1);
  EXPECT_THROW(wrong_space.restore(state), OptError);
  state["optimizer"] = "cmaes";
  EXPECT_THROW(clop.restore(state), OptError);
}

TEST(Clop, MaxEvaluationsEndsTheRun) {
  ClopSettings s = fast_settings(ClopSettings::Outcome::WinLoss);
  s.max_evaluations = 5;
  s.batch = 2;
  Clop clop(unit_space(1), s, 1, 4);
  std::mt19937_64 rng(1);
  std::size_t asked = 0;
  while (!clop.done()) {
    std::vector<Evaluation> evals;
    for (Candidate& c : clop.ask()) {
      ++asked;
      evals.push_back({c, {{log1d_outcome(c.x, rng), true}}});
    }
    clop.tell(evals);
  }
  EXPECT_EQ(asked, 5u);  // batches of 2, 2, then 1
  EXPECT_TRUE(clop.ask().empty());
}

// Same seed and tells: the same candidates bit for bit; another seed: different ones.
TEST(Clop, SameSeedSameRun) {
  auto run = [](std::uint64_t seed) {
    Clop clop(unit_space(2), fast_settings(ClopSettings::Outcome::Real), 1, seed);
    std::mt19937_64 rng(99);
    std::vector<double> xs;
    for (int i = 0; i < 150; ++i) {
      std::vector<Evaluation> evals;
      for (Candidate& c : clop.ask()) {
        xs.insert(xs.end(), c.x.begin(), c.x.end());
        evals.push_back({c, {{bowl_2d(c.x, rng), true}}});
      }
      clop.tell(evals);
    }
    const std::vector<double> best = clop.best();
    xs.insert(xs.end(), best.begin(), best.end());
    return xs;
  };
  const std::vector<double> a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// restore(save()) through JSON text continues exactly: the same asks, estimates and states as the
// uninterrupted optimizer, for both outcome kinds with batches and several trials per candidate.
TEST(Clop, SaveRestoreContinuesExactly) {
  for (const auto outcome : {ClopSettings::Outcome::WinLoss, ClopSettings::Outcome::Real}) {
    ClopSettings s = fast_settings(outcome);
    s.batch = 3;
    const SearchSpace space = unit_space(2, 0.2);
    Clop original(space, s, 2, 21);
    std::mt19937_64 rng(5);
    auto f = [&](const std::vector<double>& x, std::mt19937_64& g) {
      return outcome == ClopSettings::Outcome::Real ? bowl_2d(x, g) : win_loss(2.0 * bowl_2d(x, g) + 0.5, g);
    };
    for (int i = 0; i < 60; ++i) round(original, f, rng);
    ASSERT_FALSE(original.regression().terms().empty());
    const std::string text = original.save().dump();
    Clop restored(space, ClopSettings{}, 1, 0);  // other settings and seed: all come from the state
    restored.restore(nlohmann::json::parse(text));
    EXPECT_EQ(restored.save().dump(), text);

    std::mt19937_64 rng_a = rng, rng_b = rng;
    for (int i = 0; i < 40; ++i) {
      const std::vector<Candidate> ca = original.ask(), cb = restored.ask();
      ASSERT_EQ(ca.size(), cb.size());
      std::vector<Evaluation> ea, eb;
      for (std::size_t k = 0; k < ca.size(); ++k) {
        ASSERT_EQ(ca[k].id, cb[k].id);
        ASSERT_EQ(ca[k].x, cb[k].x) << "round " << i;
        Evaluation a{ca[k], {}}, b{cb[k], {}};
        for (int t = 0; t < ca[k].trials; ++t) {
          a.outcomes.push_back({f(ca[k].x, rng_a), true});
          b.outcomes.push_back({f(cb[k].x, rng_b), true});
        }
        ea.push_back(a);
        eb.push_back(b);
      }
      original.tell(ea);
      restored.tell(eb);
    }
    EXPECT_EQ(original.best(), restored.best());
    EXPECT_EQ(original.best_fitness(), restored.best_fitness());
    EXPECT_EQ(original.save().dump(), restored.save().dump());
  }
}

// The order in which workers return a batch does not change the state.
TEST(Clop, TellOrderDoesNotMatter) {
  ClopSettings s = fast_settings(ClopSettings::Outcome::Real);
  s.batch = 4;
  Clop a(unit_space(2), s, 1, 3), b(unit_space(2), s, 1, 3);
  std::mt19937_64 rng(8);
  for (int i = 0; i < 30; ++i) {
    std::vector<Candidate> ca = a.ask(), cb = b.ask();
    std::vector<Evaluation> ea, eb;
    for (std::size_t k = 0; k < ca.size(); ++k) {
      const double v = bowl_2d(ca[k].x, rng);
      ea.push_back({ca[k], {{v, true}}});
      eb.push_back({cb[k], {{v, true}}});
    }
    std::reverse(eb.begin(), eb.end());
    a.tell(ea);
    b.tell(eb);
  }
  EXPECT_EQ(a.save().dump(), b.save().dump());
}

// The kick paper's scale: 12 parameters, ~1000 evaluations. Prints the mean and the worst ask+tell time
// over evaluations 1000-1099 (refreshes included) and the time of one refresh at N = 1000; asserts only
// that the model is fitted and that the estimate moved toward the optimum.
TEST(Clop, AskTellCostAt1000SamplesIn12D) {
  constexpr std::size_t d = 12;
  Clop clop(unit_space(d), ClopSettings{}, 1, 12);
  std::mt19937_64 rng(12);
  auto strength = [](const std::vector<double>& x) {
    double s = 1.0;
    for (double v : x) s -= (v - 0.3) * (v - 0.3);
    return s;
  };
  auto f = [&](const std::vector<double>& x, std::mt19937_64& g) { return win_loss(strength(x), g); };
  for (int i = 0; i < 1000; ++i) round(clop, f, rng);
  double total = 0.0, worst = 0.0;
  constexpr int kTimed = 100;
  const std::clock_t cpu0 = std::clock();  // CPU time too: the wall clock counts other jobs on a busy machine
  for (int i = 0; i < kTimed; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    round(clop, f, rng);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total += s;
    worst = std::max(worst, s);
  }
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  clop::Regression copy = clop.regression();
  const auto t0 = std::chrono::steady_clock::now();
  copy.localize();
  const double refresh = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[clop d=12 N=1000] ask+tell mean %.2f ms (CPU %.2f ms), worst %.2f ms over %d; one refresh %.1f ms (%zu terms)\n",
              1e3 * total / kTimed, 1e3 * cpu / kTimed, 1e3 * worst, kTimed, 1e3 * refresh, copy.terms().size());
  EXPECT_FALSE(clop.regression().terms().empty());
  EXPECT_GT(strength(clop.best()), strength(std::vector<double>(d, 0.0)));

  // Refreshes at N = 4500 and N = 5000: the refresh is the only part whose cost grows with N (O(N T^2) per
  // Newton step, T = 91 coefficients), and it comes after ~10% more trials (every ~450 evaluations here).
  clop::Regression big(clop::QuadraticBasis(d, true), clop::RegressionSettings{});
  auto add_points = [&](int count) {
    for (int k = 0; k < count; ++k) {
      std::vector<double> u(d);
      for (double& v : u) v = 2.0 * uniform01(rng) - 1.0;
      const bool win = f(u, rng) == 1.0;
      big.add({u, 1, win ? 1 : 0, win ? 0 : 1, 0, 0.0, 0.0, 1.0});
    }
  };
  auto timed_refresh = [&] {
    const auto t1 = std::chrono::steady_clock::now();
    big.localize();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  };
  add_points(4500);
  const double first = timed_refresh();
  const long first_steps = big.newton_steps();
  add_points(500);
  const double second = timed_refresh();
  std::printf("[clop d=12] refresh at N=4500 %.1f ms, %ld Newton steps; at N=5000 %.1f ms, %ld steps\n",
              1e3 * first, first_steps, 1e3 * second, big.newton_steps() - first_steps);
  EXPECT_FALSE(big.terms().empty());
}

// CLOP's refresh schedule: next_refresh grows by 1 + floor(0.1 next_refresh), so refreshes come at trials
// 0..10, 12, 14, 16, 18, 20, 23, 26, 29, then 32. And no weighting term until the 1-D quadratic's three
// coefficients have three points (with two wins and two losses).
TEST(Clop, RefreshScheduleAndFirstFit) {
  ClopSettings s = fast_settings(ClopSettings::Outcome::WinLoss);
  Clop clop(unit_space(1), s, 1, 5);
  const double outcomes[] = {1.0, 0.0, 1.0, 0.0};
  for (int i = 0; i < 4; ++i) {
    const std::vector<Candidate> c = clop.ask();
    clop.tell({{c[0], {{outcomes[i], true}}}});
    if (i < 3) {
      EXPECT_TRUE(clop.regression().terms().empty()) << i;  // < 3 points, or < 2 losses
    }
  }
  EXPECT_FALSE(clop.regression().terms().empty());
  std::mt19937_64 rng(1);
  for (int i = 4; i < 30; ++i) round(clop, log1d_outcome, rng);
  const nlohmann::json state = clop.save();
  EXPECT_EQ(state["refresh_counter"], 30);
  EXPECT_EQ(state["next_refresh"], 32);
}

// estimator = "regression_max": best() is the model's maximum whenever that one is valid.
TEST(Clop, RegressionMaxEstimatorIsUsedWhenValid) {
  ClopSettings s = fast_settings(ClopSettings::Outcome::WinLoss);
  s.estimator = ClopSettings::Estimator::RegressionMax;
  Clop clop(unit_space(1), s, 1, 9);
  std::mt19937_64 rng(9);
  for (int i = 0; i < 400; ++i) round(clop, log1d_outcome, rng);
  const auto top = clop.regression_max_unit();
  ASSERT_TRUE(top.has_value());
  EXPECT_EQ(clop.best_unit(), *top);
  EXPECT_NE(clop.best_unit(), clop.sample_mean_unit());
  EXPECT_NEAR((*top)[0], -0.525, 0.15);
}

// correlations = "none": the independent quadratic (2d + 1 coefficients) on a separable bowl with its
// maximum at (0.3, -0.2).
TEST(Clop, IndependentQuadraticFindsSeparableBowl) {
  ClopSettings s = fast_settings(ClopSettings::Outcome::Real);
  s.correlations = false;
  Clop clop(unit_space(2), s, 1, 4);
  EXPECT_EQ(clop.regression().basis().size(), 5u);
  std::mt19937_64 rng(4);
  for (int i = 0; i < 600; ++i) round(clop, bowl_2d, rng);
  const std::vector<double> b = clop.best();
  std::printf("[clop independent quadratic, 600 samples] estimate (%.3f, %.3f), optimum (0.3, -0.2)\n", b[0], b[1]);
  EXPECT_NEAR(b[0], 0.3, 0.1);
  EXPECT_NEAR(b[1], -0.2, 0.1);
  EXPECT_GT(clop.best_fitness(), -0.05);  // the model's value there; the true maximum is 0
}
