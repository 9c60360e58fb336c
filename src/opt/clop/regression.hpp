#pragma once
// CLOP's weighted regression and its "confident" localization weights (Coulom 2011; CLOP 0.0.9's
// CRegression, facts in ../shared/spec/optimizers.md section 1.2), for two outcome kinds:
//   - WinLoss: the original quadratic logistic model, P(W|x) = s(q(x) - delta), P(L|x) = s(-q(x) - delta),
//     a draw counting as one win plus one loss; weighted MAP with a Gaussian prior -(lambda/2)|theta|^2,
//     solved by Newton's method;
//   - Real: kicklab's extension for real-valued outcomes (kick distance): weighted least squares of the
//     outcome on the quadratic, with the same prior expressed in units of the outcome's weighted variance
//     (ridge lambda * s^2), so that lambda means the same whatever the outcome's unit is.
// The localization (ComputeLocalWeights) restarts from uniform weights and adds weighting terms
// (theta_j, mu_j, R_j = H sigma_j) while the total weight shrinks by >= 1%, at most max_iterations of them:
//   w(x) = exp(min(0, min_j (q_j(x) - mu_j) / R_j)).
// mu is the weighted mean outcome (WinLoss: the MAP of a constant rating, the logit of the weighted win
// rate; Real: the weighted mean) and sigma its standard error (WinLoss: from the likelihood's curvature;
// Real: the weighted standard deviation over sqrt(N_eff), N_eff = (sum w)^2 / sum w^2).
#include <Eigen/Dense>
#include <cstddef>
#include <optional>
#include <vector>

#include "opt/clop/quadratic.hpp"

namespace kicklab::opt::clop {

enum class OutcomeKind { WinLoss, Real };

// One location and every trial run there (a candidate with k trials is one point with n = k).
struct SamplePoint {
  std::vector<double> u;  // in [-1, 1]^d
  int n = 0;              // trials
  int wins = 0, losses = 0, draws = 0;  // WinLoss
  double mean = 0.0, m2 = 0.0;          // Real: mean and sum of squared deviations of the trials
  double weight = 1.0;                  // w(u) under the current weighting terms
};

struct WeightTerm {
  Eigen::VectorXd theta;
  double mean = 0.0;
  double radius = 1.0;  // R_j = H sigma_j (CLOP's localization power 0)
};

// w(x) = exp(min(0, min_j (q_j(x) - mu_j) / R_j)), given q_j(x) for every term.
double log_weight(const std::vector<WeightTerm>& terms, const std::vector<double>& q);

struct RegressionSettings {
  OutcomeKind outcome = OutcomeKind::WinLoss;
  double height = 3.0;          // H
  double draw_rating = 0.0;     // delta = DrawElo ln(10) / 400
  double prior_strength = 1e-2; // lambda
  int max_iterations = 7;       // 0: until the 1% rule stops (then CLOP drops the last term)
};

struct MeanDeviation {
  double mean = 0.0;
  double deviation = 0.0;
};

class Regression {
 public:
  Regression(QuadraticBasis basis, RegressionSettings settings);

  const QuadraticBasis& basis() const { return basis_; }
  const RegressionSettings& settings() const { return settings_; }
  const std::vector<SamplePoint>& points() const { return points_; }
  const std::vector<WeightTerm>& terms() const { return terms_; }
  const std::vector<QuadraticForm>& forms() const { return forms_; }  // the terms' q_j as c + b.x + x.A.x
  std::size_t trials() const { return trials_; }

  // Adds a point; its weight is w(u) under the current terms (CLOP: OnSample), whatever `point.weight` was.
  void add(SamplePoint point);
  // Restore: points with their stored weights, and the terms as saved.
  void restore(std::vector<SamplePoint> points, std::vector<WeightTerm> terms);

  double log_weight_at(const std::vector<double>& u) const;
  double weight_at(const std::vector<double>& u) const;

  // Enough data for a fit: at least as many points as coefficients (kicklab's rule, so that the quadratic
  // is determined by the data rather than the prior), and for WinLoss at least two wins and two losses
  // (CLOP's rule), for Real two different outcomes.
  bool can_fit() const;
  // CLOP's refresh: uniform weights, then localization iterations. No terms when !can_fit().
  void localize();

  // Sum of w_k n_k.
  double total_weight() const;
  // mu and sigma of the outcome under the current weights.
  MeanDeviation mean_and_deviation() const;
  // The weighted MAP (WinLoss, Newton from `start`) or weighted least squares (Real) under current weights.
  Eigen::VectorXd fit(const Eigen::VectorXd& start) const;
  // sum w_k n_k u_k / sum w_k n_k (CMESampleMean); nullopt without weight.
  std::optional<std::vector<double>> weighted_mean() const;
  // The fitted model's value of an outcome at u with the last term's theta: WinLoss the win rate
  // P(W) + P(D)/2 (CLOP's WinRate), Real the outcome; without terms, the plain mean outcome.
  double predicted_outcome(const std::vector<double>& u) const;
  // Newton steps (Hessians) computed so far by fit(): the cost of the refreshes, for benchmarks.
  long newton_steps() const { return newton_steps_; }

 private:
  void update_weights();
  void append_row(const std::vector<double>& u);
  double log_likelihood(const Eigen::VectorXd& theta) const;  // WinLoss, with the prior

  QuadraticBasis basis_;
  RegressionSettings settings_;
  std::vector<SamplePoint> points_;
  std::vector<double> design_;  // row-major monomials, one row per point
  std::vector<WeightTerm> terms_;
  std::vector<QuadraticForm> forms_;  // terms_' thetas as quadratic forms
  std::size_t trials_ = 0;
  int total_wins_ = 0, total_losses_ = 0;
  mutable long newton_steps_ = 0;  // a counter, not state: fit() stays logically const
};

// s(t) = 1 / (1 + e^-t)
double logistic(double t);

}  // namespace kicklab::opt::clop
