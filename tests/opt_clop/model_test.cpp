// The model pieces on cases with known answers: the weight formula, the quadratic's two forms, mu and
// sigma of both outcome kinds, and fits recovering a known quadratic from synthetic data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "helpers.hpp"
#include "opt/clop/quadratic.hpp"
#include "opt/clop/regression.hpp"

using namespace kicklab::opt::clop;
using kicklab::opt::clop::testing::gaussian;
using kicklab::opt::clop::testing::uniform01;

namespace {

WeightTerm term(std::vector<double> theta, double mean, double radius) {
  WeightTerm t;
  t.theta = Eigen::Map<Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(theta.size()));
  t.mean = mean;
  t.radius = radius;
  return t;
}

}  // namespace

// w(x) = exp(min(0, min_j (q_j(x) - mu_j) / R_j)) with two 1-D terms, worked by hand:
//   q1 = 0.5 + x - 2x^2, mu1 = 0.2, R1 = 0.6;   q2 = -x, mu2 = 0.1, R2 = 0.5.
//   x = 0.5:   q1 = 0.5 -> +0.5;     q2 = -0.5 -> -1.2    => w = e^-1.2
//   x = -0.25: q1 = 0.125 -> -0.125; q2 = 0.25 -> +0.3    => w = e^-0.125
//   x = -0.1:  q1 = 0.38 -> +0.3;    q2 = 0.1 -> 0        => w = 1 (the min with 0 caps it)
//   x = -0.5:  q1 = -0.5 -> -7/6;    q2 = 0.5 -> +0.8     => w = e^(-7/6)
TEST(ClopModel, WeightFormulaMatchesHandComputedCase) {
  Regression r(QuadraticBasis(1, true), RegressionSettings{});
  r.restore({}, {term({0.5, 1.0, -2.0}, 0.2, 0.6), term({0.0, -1.0, 0.0}, 0.1, 0.5)});
  EXPECT_NEAR(r.weight_at({0.5}), std::exp(-1.2), 1e-14);
  EXPECT_NEAR(r.weight_at({-0.25}), std::exp(-0.125), 1e-14);
  EXPECT_NEAR(r.weight_at({-0.1}), 1.0, 1e-14);
  EXPECT_NEAR(r.weight_at({-0.5}), std::exp(-7.0 / 6.0), 1e-14);
  // Without terms every weight is 1.
  Regression none(QuadraticBasis(1, true), RegressionSettings{});
  EXPECT_EQ(none.weight_at({0.3}), 1.0);
}

TEST(ClopModel, QuadraticFormAgreesWithMonomialsAndItsOneCoordinateChange) {
  std::mt19937_64 rng(3);
  for (const bool full : {true, false}) {
    const QuadraticBasis basis(4, full);
    EXPECT_EQ(basis.size(), full ? 15u : 9u);
    Eigen::VectorXd theta(static_cast<Eigen::Index>(basis.size()));
    for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) = 2.0 * uniform01(rng) - 1.0;
    const QuadraticForm form = basis.form(theta);
    std::vector<double> x = {0.3, -0.7, 0.1, 0.9};
    EXPECT_NEAR(form.value(x), basis.value(theta, x), 1e-13);
    const double before = form.value(x);
    const double change = form.change(x, 2, -0.4);
    x[2] = -0.4;
    EXPECT_NEAR(before + change, basis.value(theta, x), 1e-13);
  }
  // argmax: A = [[-1, 0.25], [0.25, -2]] (theta_xx = -1, theta_xy = 0.5, theta_yy = -2) and b = -2 A x*
  // put the maximum at x* = (0.2, -0.1); a convex form has none.
  const QuadraticBasis basis(2, true);
  Eigen::VectorXd theta(6);  // 1, x, y, x^2, xy, y^2
  theta << 0.0, -2.0 * (-1.0 * 0.2 + 0.25 * -0.1), -2.0 * (0.25 * 0.2 + -2.0 * -0.1), -1.0, 0.5, -2.0;
  const auto top = basis.form(theta).argmax();
  ASSERT_TRUE(top.has_value());
  EXPECT_NEAR((*top)[0], 0.2, 1e-12);
  EXPECT_NEAR((*top)[1], -0.1, 1e-12);
  theta(3) = 1.0;
  EXPECT_FALSE(basis.form(theta).argmax().has_value());
}

// mu and sigma with uniform weights: real outcomes 1, 2, 3, 4 give mu = 2.5 and sigma = s / sqrt(4) with
// s^2 = 5/3; 30 wins and 10 losses give mu = ln 3 and sigma = 1 / sqrt(40 * 0.75 * 0.25).
TEST(ClopModel, MeanAndDeviationOfBothOutcomeKinds) {
  RegressionSettings real_settings;
  real_settings.outcome = OutcomeKind::Real;
  Regression real(QuadraticBasis(1, true), real_settings);
  for (double v : {1.0, 2.0, 3.0, 4.0}) real.add({{0.1 * v}, 1, 0, 0, 0, v, 0.0, 1.0});
  const MeanDeviation r = real.mean_and_deviation();
  EXPECT_NEAR(r.mean, 2.5, 1e-14);
  EXPECT_NEAR(r.deviation, std::sqrt(5.0 / 3.0 / 4.0), 1e-14);

  Regression wl(QuadraticBasis(1, true), RegressionSettings{});
  wl.add({{0.0}, 40, 30, 10, 0, 0.0, 0.0, 1.0});
  const MeanDeviation w = wl.mean_and_deviation();
  EXPECT_NEAR(w.mean, std::log(3.0), 1e-12);
  EXPECT_NEAR(w.deviation, 1.0 / std::sqrt(40 * 0.75 * 0.25), 1e-12);
}

// The logistic MAP recovers a known 2-D quadratic from 20000 single-trial win/loss samples: every
// coefficient within 4 standard errors (from the Fisher information at the truth), and those errors are
// small enough (< 0.12) for the check to mean something.
TEST(ClopModel, WinLossFitRecoversKnownQuadratic) {
  const QuadraticBasis basis(2, true);
  Eigen::VectorXd truth(6);  // 1, x, y, x^2, xy, y^2
  truth << 0.3, 0.8, -0.5, -1.2, 0.6, -0.9;
  Regression r(basis, RegressionSettings{});
  std::mt19937_64 rng(11);
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(6, 6);
  std::vector<double> m(6);
  for (int k = 0; k < 20000; ++k) {
    const std::vector<double> u = {2.0 * uniform01(rng) - 1.0, 2.0 * uniform01(rng) - 1.0};
    const double p = logistic(basis.value(truth, u));
    const bool win = uniform01(rng) < p;
    r.add({u, 1, win ? 1 : 0, win ? 0 : 1, 0, 0.0, 0.0, 1.0});
    basis.monomials(u, m.data());
    const Eigen::Map<Eigen::VectorXd> mv(m.data(), 6);
    information += p * (1.0 - p) * mv * mv.transpose();
  }
  const Eigen::VectorXd fit = r.fit(Eigen::VectorXd::Zero(6));
  const Eigen::VectorXd se = information.inverse().diagonal().cwiseSqrt();
  for (Eigen::Index i = 0; i < 6; ++i) {
    EXPECT_LT(se(i), 0.12) << i;
    EXPECT_LT(std::abs(fit(i) - truth(i)), 4.0 * se(i)) << "coefficient " << i << ": " << fit(i) << " vs " << truth(i);
  }
}

// Weighted least squares recovers a quadratic from noisy real values (noise 0.5, 4000 points).
TEST(ClopModel, RealFitRecoversKnownQuadratic) {
  const QuadraticBasis basis(2, true);
  Eigen::VectorXd truth(6);
  truth << 1.0, -0.4, 0.7, -2.0, 0.3, -1.5;
  RegressionSettings s;
  s.outcome = OutcomeKind::Real;
  Regression r(basis, s);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 4000; ++k) {
    const std::vector<double> u = {2.0 * uniform01(rng) - 1.0, 2.0 * uniform01(rng) - 1.0};
    r.add({u, 1, 0, 0, 0, basis.value(truth, u) + 0.5 * gaussian(rng), 0.0, 1.0});
  }
  const Eigen::VectorXd fit = r.fit(Eigen::VectorXd::Zero(6));
  for (Eigen::Index i = 0; i < 6; ++i) EXPECT_NEAR(fit(i), truth(i), 0.08) << i;
}

// A refresh adds terms that down-weight the side of a 1-D problem that is confidently worse, and stops
// within max_weight_iterations.
TEST(ClopModel, LocalizationDownWeightsTheWorseSide) {
  RegressionSettings s;
  Regression r(QuadraticBasis(1, true), s);
  std::mt19937_64 rng(2);
  for (int k = 0; k < 2000; ++k) {
    const double u = 2.0 * uniform01(rng) - 1.0;
    const bool win = uniform01(rng) < logistic(2.0 * u);  // better to the right
    r.add({{u}, 1, win ? 1 : 0, win ? 0 : 1, 0, 0.0, 0.0, 1.0});
  }
  r.localize();
  ASSERT_FALSE(r.terms().empty());
  EXPECT_LE(r.terms().size(), 7u);
  EXPECT_EQ(r.weight_at({0.9}), 1.0);
  EXPECT_LT(r.weight_at({-0.9}), 0.01);
  EXPECT_LT(r.total_weight(), 0.7 * 2000);
}

// With draws and DrawElo 100 (delta = 100 ln(10) / 400), mu is the constant rating where the draw model's
// log likelihood is stationary: (W + D)(1 - P(W)) = (L + D)(1 - P(L)).
TEST(ClopModel, ConstantRatingWithDrawsIsTheMap) {
  RegressionSettings s;
  s.draw_rating = 100.0 * std::log(10.0) / 400.0;
  Regression r(QuadraticBasis(1, true), s);
  r.add({{0.0}, 60, 25, 15, 20, 0.0, 0.0, 1.0});
  const MeanDeviation md = r.mean_and_deviation();
  const double pw = logistic(md.mean - s.draw_rating), pl = logistic(-md.mean - s.draw_rating);
  EXPECT_NEAR((25.0 + 20.0) * (1.0 - pw), (15.0 + 20.0) * (1.0 - pl), 1e-9);
  EXPECT_GT(md.mean, 0.0);  // more wins than losses
  EXPECT_NEAR(md.deviation, 1.0 / std::sqrt(45.0 * pw * (1.0 - pw) + 35.0 * pl * (1.0 - pl)), 1e-12);
}
