#include "opt/clop/regression.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace kicklab::opt::clop {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// log s(t) without overflow for large |t|.
double log_logistic(double t) { return t >= 0.0 ? -std::log1p(std::exp(-t)) : t - std::log1p(std::exp(t)); }

// Newton's method takes its last step once the Newton decrement grad.H^-1.grad (the squared distance to
// the MAP in units of the posterior's deviation) is this small: Newton's quadratic convergence leaves the
// result ~1e-8 of a deviation away, far below anything the weights or the sampler could see, and saves
// the extra Hessian (the cost of a refresh) that would only confirm it.
constexpr double kNewtonDecrement = 1e-4;
constexpr int kNewtonMaxSteps = 50;
// Step halvings before a Newton step is taken as it is (the log likelihood is concave, so a full step
// almost always increases it; halving guards the first steps from theta = 0 on separable data).
constexpr int kMaxHalvings = 30;
// CLOP's stopping rule of the localization: another term only while the total weight shrank by >= 1%.
constexpr double kShrinkRatio = 0.99;

}  // namespace

double logistic(double t) { return 1.0 / (1.0 + std::exp(-t)); }

double log_weight(const std::vector<WeightTerm>& terms, const std::vector<double>& q) {
  double lw = 0.0;
  for (std::size_t j = 0; j < terms.size(); ++j) {
    const double lj = (q[j] - terms[j].mean) / terms[j].radius;
    if (lj < lw) lw = lj;
  }
  return lw;
}

Regression::Regression(QuadraticBasis basis, RegressionSettings settings)
    : basis_(std::move(basis)), settings_(settings) {}

void Regression::append_row(const std::vector<double>& u) {
  const std::size_t t = basis_.size();
  design_.resize(design_.size() + t);
  basis_.monomials(u, design_.data() + design_.size() - t);
}

void Regression::add(SamplePoint point) {
  point.weight = weight_at(point.u);
  append_row(point.u);
  trials_ += static_cast<std::size_t>(point.n);
  total_wins_ += point.wins;
  total_losses_ += point.losses;
  points_.push_back(std::move(point));
}

void Regression::restore(std::vector<SamplePoint> points, std::vector<WeightTerm> terms) {
  points_.clear();
  design_.clear();
  trials_ = 0;
  total_wins_ = 0;
  total_losses_ = 0;
  terms_ = std::move(terms);
  forms_.clear();
  for (const WeightTerm& term : terms_) forms_.push_back(basis_.form(term.theta));
  for (SamplePoint& p : points) {
    append_row(p.u);
    trials_ += static_cast<std::size_t>(p.n);
    total_wins_ += p.wins;
    total_losses_ += p.losses;
    points_.push_back(std::move(p));
  }
}

double Regression::log_weight_at(const std::vector<double>& u) const {
  if (terms_.empty()) return 0.0;
  std::vector<double> m(basis_.size());
  basis_.monomials(u, m.data());
  const Eigen::Map<const Eigen::VectorXd> mv(m.data(), static_cast<Eigen::Index>(m.size()));
  std::vector<double> q(terms_.size());
  for (std::size_t j = 0; j < terms_.size(); ++j) q[j] = terms_[j].theta.dot(mv);
  return log_weight(terms_, q);
}

double Regression::weight_at(const std::vector<double>& u) const { return std::exp(log_weight_at(u)); }

bool Regression::can_fit() const {
  if (points_.size() < basis_.size()) return false;
  if (settings_.outcome == OutcomeKind::WinLoss) return total_wins_ > 1 && total_losses_ > 1;
  if (trials_ < 2) return false;
  // Two different outcomes: some spread inside a point, or two points with different means.
  for (const SamplePoint& p : points_) {
    if (p.m2 > 0.0 || p.mean != points_.front().mean) return true;
  }
  return false;
}

double Regression::total_weight() const {
  double total = 0.0;
  for (const SamplePoint& p : points_) total += p.weight * p.n;
  return total;
}

void Regression::update_weights() {
  const auto t = static_cast<Eigen::Index>(basis_.size());
  std::vector<double> q(terms_.size());
  for (std::size_t k = 0; k < points_.size(); ++k) {
    const Eigen::Map<const Eigen::VectorXd> row(design_.data() + k * basis_.size(), t);
    for (std::size_t j = 0; j < terms_.size(); ++j) q[j] = terms_[j].theta.dot(row);
    points_[k].weight = std::exp(log_weight(terms_, q));
  }
}

MeanDeviation Regression::mean_and_deviation() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (settings_.outcome == OutcomeKind::WinLoss) {
    double w = 0.0, l = 0.0, d = 0.0;
    for (const SamplePoint& p : points_) {
      w += p.weight * p.wins;
      l += p.weight * p.losses;
      d += p.weight * p.draws;
    }
    const double wins = w + d, losses = l + d;  // a draw is one win plus one loss
    if (!(wins > 0.0) || !(losses > 0.0)) return {0.0, inf};
    // The MAP of a constant rating mu: with g = e^mu, c = e^delta, the stationarity condition
    // wins c/(c+g) = losses g c/(g c+1) is the quadratic losses g^2 + (l - w) c g - wins = 0.
    const double c = std::exp(settings_.draw_rating);
    const double diff = (w - l) * c;
    const double g = (diff + std::sqrt(diff * diff + 4.0 * losses * wins)) / (2.0 * losses);
    const double mu = std::log(g);
    const double pw = logistic(mu - settings_.draw_rating);
    const double pl = logistic(-mu - settings_.draw_rating);
    const double information = wins * pw * (1.0 - pw) + losses * pl * (1.0 - pl);
    return {mu, 1.0 / std::sqrt(information)};
  }
  double w1 = 0.0, w2 = 0.0, sum = 0.0;
  for (const SamplePoint& p : points_) {
    w1 += p.weight * p.n;
    w2 += p.weight * p.weight * p.n;
    sum += p.weight * p.n * p.mean;
  }
  if (!(w1 > 0.0)) return {0.0, inf};
  const double mu = sum / w1;
  double scatter = 0.0;
  for (const SamplePoint& p : points_) scatter += p.weight * (p.m2 + p.n * (p.mean - mu) * (p.mean - mu));
  const double n_eff = w1 * w1 / w2;
  if (!(n_eff > 1.0)) return {mu, inf};
  const double variance = scatter / w1 * n_eff / (n_eff - 1.0);  // unbiased for N_eff samples
  return {mu, std::sqrt(variance / n_eff)};
}

double Regression::log_likelihood(const Eigen::VectorXd& theta) const {
  const auto n = static_cast<Eigen::Index>(points_.size());
  const auto t = static_cast<Eigen::Index>(basis_.size());
  const Eigen::Map<const RowMajor> phi(design_.data(), n, t);
  const Eigen::VectorXd r = phi * theta;
  double total = -0.5 * settings_.prior_strength * theta.squaredNorm();
  const double delta = settings_.draw_rating;
  for (Eigen::Index k = 0; k < n; ++k) {
    const SamplePoint& p = points_[static_cast<std::size_t>(k)];
    if (p.weight == 0.0) continue;
    total += p.weight * ((p.wins + p.draws) * log_logistic(r(k) - delta) +
                         (p.losses + p.draws) * log_logistic(-r(k) - delta));
  }
  return total;
}

Eigen::VectorXd Regression::fit(const Eigen::VectorXd& start) const {
  const auto n = static_cast<Eigen::Index>(points_.size());
  const auto t = static_cast<Eigen::Index>(basis_.size());
  const Eigen::Map<const RowMajor> phi(design_.data(), n, t);
  const double lambda = settings_.prior_strength;
  const Eigen::MatrixXd prior = lambda * Eigen::MatrixXd::Identity(t, t);

  if (settings_.outcome == OutcomeKind::Real) {
    // Gaussian likelihood -sum w n (ybar - q)^2 / (2 s^2) plus the prior: the normal equations
    // (Phi' W Phi + lambda s^2 I) theta = Phi' W ybar. The spread inside a point does not move theta.
    double w1 = 0.0, sum = 0.0;
    for (const SamplePoint& p : points_) {
      w1 += p.weight * p.n;
      sum += p.weight * p.n * p.mean;
    }
    const double mu = w1 > 0.0 ? sum / w1 : 0.0;
    double scatter = 0.0;
    for (const SamplePoint& p : points_) scatter += p.weight * (p.m2 + p.n * (p.mean - mu) * (p.mean - mu));
    const double variance = w1 > 0.0 && scatter > 0.0 ? scatter / w1 : 1.0;
    Eigen::VectorXd sw(n), rhs_weights(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const SamplePoint& p = points_[static_cast<std::size_t>(k)];
      sw(k) = std::sqrt(p.weight * p.n);
      rhs_weights(k) = p.weight * p.n * p.mean;
    }
    const RowMajor scaled = sw.asDiagonal() * phi;
    Eigen::MatrixXd normal = lambda * variance * Eigen::MatrixXd::Identity(t, t);
    normal.selfadjointView<Eigen::Lower>().rankUpdate(scaled.transpose());
    const Eigen::VectorXd rhs = phi.transpose() * rhs_weights;
    return normal.selfadjointView<Eigen::Lower>().ldlt().solve(rhs);
  }

  Eigen::VectorXd theta = start.size() == t ? start : Eigen::VectorXd::Zero(t);
  double current = log_likelihood(theta);
  const double delta = settings_.draw_rating;
  Eigen::VectorXd g(n), sh(n);
  for (int step = 0; step < kNewtonMaxSteps; ++step) {
    const Eigen::VectorXd r = phi * theta;
    for (Eigen::Index k = 0; k < n; ++k) {
      const SamplePoint& p = points_[static_cast<std::size_t>(k)];
      const double pw = logistic(r(k) - delta);
      const double pl = logistic(-r(k) - delta);
      const double wins = p.wins + p.draws, losses = p.losses + p.draws;
      g(k) = p.weight * (wins * (1.0 - pw) - losses * (1.0 - pl));
      sh(k) = std::sqrt(p.weight * (wins * pw * (1.0 - pw) + losses * pl * (1.0 - pl)));
    }
    const Eigen::VectorXd gradient = phi.transpose() * g - lambda * theta;
    const RowMajor scaled = sh.asDiagonal() * phi;
    Eigen::MatrixXd hessian = prior;  // the opposite of the Hessian: lambda I + Phi' diag(h) Phi
    hessian.selfadjointView<Eigen::Lower>().rankUpdate(scaled.transpose());
    const Eigen::VectorXd newton = hessian.selfadjointView<Eigen::Lower>().ldlt().solve(gradient);
    ++newton_steps_;
    const double decrement = gradient.dot(newton);
    double scale = 1.0;
    Eigen::VectorXd next = theta + newton;
    double value = log_likelihood(next);
    for (int h = 0; h < kMaxHalvings && value < current; ++h) {
      scale *= 0.5;
      next = theta + scale * newton;
      value = log_likelihood(next);
    }
    theta = next;
    current = value;
    if (!(decrement > kNewtonDecrement)) break;
  }
  return theta;
}

void Regression::localize() {
  terms_.clear();
  forms_.clear();
  for (SamplePoint& p : points_) p.weight = 1.0;
  if (!can_fit()) return;

  Eigen::VectorXd theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(basis_.size()));
  int iterations = 0;
  double previous = 0.0;
  do {
    previous = total_weight();
    const MeanDeviation md = mean_and_deviation();
    if (!std::isfinite(md.deviation) || !(md.deviation > 0.0)) break;
    theta = fit(theta);  // Newton from the previous iteration's MAP (from 0 for the first, as CLOP)
    terms_.push_back({theta, md.mean, settings_.height * md.deviation});
    forms_.push_back(basis_.form(theta));
    update_weights();
    if (!(total_weight() > 0.0)) {  // every point weighed 0: this term says nothing, keep the others
      terms_.pop_back();
      forms_.pop_back();
      update_weights();
      break;
    }
    ++iterations;
    if (settings_.max_iterations > 0 && iterations >= settings_.max_iterations) break;
  } while (total_weight() < kShrinkRatio * previous);

  // CLOP without an iteration cap drops the term that made the weights stop shrinking.
  if (settings_.max_iterations == 0 && !terms_.empty()) {
    terms_.pop_back();
    forms_.pop_back();
    update_weights();
  }
}

std::optional<std::vector<double>> Regression::weighted_mean() const {
  std::vector<double> sum(basis_.dimensions(), 0.0);
  double total = 0.0;
  for (const SamplePoint& p : points_) {
    const double w = p.weight * p.n;
    total += w;
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += w * p.u[i];
  }
  if (!(total > 0.0)) return std::nullopt;
  for (double& s : sum) s /= total;
  return sum;
}

double Regression::predicted_outcome(const std::vector<double>& u) const {
  if (terms_.empty()) {
    double sum = 0.0;
    for (const SamplePoint& p : points_) {
      sum += settings_.outcome == OutcomeKind::WinLoss ? p.wins + 0.5 * p.draws : p.n * p.mean;
    }
    return trials_ > 0 ? sum / static_cast<double>(trials_) : 0.0;
  }
  const double q = basis_.value(terms_.back().theta, u);
  if (settings_.outcome == OutcomeKind::Real) return q;
  const double pw = logistic(q - settings_.draw_rating);
  const double pl = logistic(-q - settings_.draw_rating);
  return pw + 0.5 * (1.0 - pw - pl);
}

}  // namespace kicklab::opt::clop
