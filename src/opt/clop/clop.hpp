#pragma once
// CLOP, Confident Local Optimization (Coulom 2011), as CLOP 0.0.9 implements it
// (../shared/spec/optimizers.md section 1), behind kicklab's ask/tell interface.
//
// Search happens in the unit cube [-1, 1]^d (SearchSpace::to_unit/from_unit). Every trial is one sample
// (x, outcome); a candidate with k trials adds k samples at x. The model is a quadratic q(x) fitted by
// weighted regression (logistic for win/loss/draw, least squares for real values; see regression.hpp)
// and samples carry the confidence weights w(x) = exp(min(0, min_j (q_j(x) - mu_j) / R_j)), R_j = H sigma_j.
//
// Schedule (CLOP's CRegression::OnOutcome): a refresh point every time the trial counter reaches
// next_refresh, which then grows by 1 + floor(refresh_rate * next_refresh) (about one refresh per 10%
// more trials). A refresh recomputes the weighting terms from uniform weights (localization iterations);
// between refreshes a new sample takes its weight from the current terms and nothing is refitted, which
// keeps ask+tell cheap. kicklab refreshes once at the end of a tell that crossed one or more refresh points
// (a refresh starts from uniform weights, so only the last one of a tell matters); CLOP, one outcome at a
// time, never sees a tell with several.
//
// Sampling (CSPWeight): Metropolis-within-Gibbs with density proportional to w, gibbs_steps_per_dim * d
// steps per sample, each picking a coordinate at random, proposing U[-1, 1] for it and accepting with
// probability min(1, w'/w); the chain continues from the previous sample. Without weighting terms w = 1
// and a sample is uniform in the cube. No terms exist until the data can fit the quadratic: at least as
// many evaluated points as coefficients ((d+1)(d+2)/2 with correlations, 2d+1 without; 91 in 12-D), and
// for win_loss two wins and two losses (CLOP's condition), for real two different values.
//
// The first ask returns the expert's initial point (space.initial()) first; the rest of that batch and
// every later sample come from the sampler. With batch > 1 (kicklab's extension) one ask draws several
// consecutive chain samples under the same weights so that workers can run them in parallel.
//
// best(): the optimum estimate in parameter units (the weighted sample mean, CMESampleMean, or with
// estimator = "regression_max" the model's argmax when it is concave, inside the cube and of weight 1).
// best_fitness(): the model's predicted outcome there with the latest fit (win_loss: the win rate
// P(W) + P(D)/2 in [0, 1]; real: the outcome's value); before the first fit the plain mean outcome of
// all trials; before any tell -inf.
// tell() returns per evaluation: fitness = the mean of its trial values, info = {"weight": w(x) after the
// tell, "mean": mu of the latest weighting term (win_loss: a logit; real: outcome units; null before the
// first fit), "samples": N trials so far}.
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "opt/clop/regression.hpp"
#include "opt/clop/settings.hpp"
#include "opt/optimizer.hpp"
#include "opt/space.hpp"

namespace kicklab::opt {

class Clop : public Optimizer {
 public:
  // trials: trials per candidate (>= 1).
  Clop(const SearchSpace& space, ClopSettings settings, int trials, std::uint64_t seed);

  std::string_view name() const override { return "clop"; }
  std::vector<Candidate> ask() override;
  std::vector<Verdict> tell(const std::vector<Evaluation>& results) override;
  bool done() const override;
  std::vector<double> best() const override;
  double best_fitness() const override;
  // The state holds the samples (with their weights), the weighting terms, the refresh counters, the
  // sampler's chain and the generator, and also the settings and trials: restore() takes those from the
  // state, and throws OptError unless the search space is the same (names, bounds, initial values).
  nlohmann::json save() const override;
  void restore(const nlohmann::json& state) override;

  // For tests and the evolution: the model and the estimate in unit coordinates.
  const clop::Regression& regression() const { return regression_; }
  std::vector<double> best_unit() const;
  // The two estimators on their own (best_unit() picks by settings): the weighted sample mean (the
  // initial point before any sample), and the regression maximum when it is valid (concave model,
  // maximum inside the cube with weight 1).
  std::vector<double> sample_mean_unit() const;
  std::optional<std::vector<double>> regression_max_unit() const;
  const ClopSettings& settings() const { return settings_; }

 private:
  struct Pending {
    std::uint64_t id = 0;
    std::vector<double> u;
  };

  std::vector<double> draw_sample();
  double uniform01();

  SearchSpace space_;
  ClopSettings settings_;
  int trials_;
  std::mt19937_64 rng_;
  clop::Regression regression_;
  std::vector<double> chain_;  // the sampler's current state (the last sample)
  bool initial_asked_ = false;
  std::uint64_t next_id_ = 0;
  std::int64_t evaluations_ = 0;
  std::int64_t refresh_counter_ = 0;  // trials seen (CLOP's RefreshCounter)
  std::int64_t next_refresh_ = 0;
  bool awaiting_tell_ = false;
  std::vector<Pending> pending_;
};

}  // namespace kicklab::opt
