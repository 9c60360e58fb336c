#include "opt/cmaes/cmaes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace kicklab::opt {

namespace {

// Hansen's h_sigma threshold: ||p_sigma|| / sqrt(1 - (1 - c_sigma)^(2(g+1))) < (1.4 + 2/(n+1)) E||N||.
constexpr double kHsigmaBase = 1.4;
constexpr double kHsigmaDimensionTerm = 2.0;
// The eigendecomposition is refreshed when lambda/(c1+cmu)/n/10 evaluations have passed (Hansen's
// purecmaes.m), which keeps its O(n^3) below the O(n^2) per sample of the update.
constexpr double kEigenLagDivisor = 10.0;
// TolFun looks back 10 + ceil(30 n / lambda) generations (Hansen's reference code).
constexpr double kHistoryBase = 10.0;
constexpr double kHistoryPerDimension = 30.0;

double ranked_value(double f) { return std::isnan(f) ? -std::numeric_limits<double>::infinity() : f; }

}  // namespace

CmaEs::CmaEs(const SearchSpace& space, CmaEsSettings settings, int trials, std::uint64_t seed)
    : space_(space), settings_(settings), trials_(trials), n_(static_cast<int>(space.size())), rng_(seed) {
  if (n_ < 1) throw OptError("cmaes: empty search space");
  if (trials_ < 1) throw OptError("cmaes: trials per candidate must be >= 1, got " + std::to_string(trials_));
  if (!(settings_.sigma0 > 0.0)) throw OptError("cmaes: sigma0 must be > 0");
  best_x_ = space_.initial();
  best_f_ = -std::numeric_limits<double>::infinity();
  start_restart();
}

int CmaEs::lambda_of_restart(int restart) const {
  const int lambda0 = settings_.population > 0 ? settings_.population : default_population(n_);
  return lambda0 << restart;
}

void CmaEs::start_restart() {
  params_ = hansen_parameters(n_, lambda_of_restart(restart_));
  if (restart_ == 0 || settings_.restart_mean == RestartMean::Initial) {
    const std::vector<double> u = space_.to_unit(space_.initial());
    mean_ = Eigen::Map<const Eigen::VectorXd>(u.data(), n_);
  } else {
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    mean_.resize(n_);
    for (int i = 0; i < n_; ++i) mean_[i] = uniform(rng_);
  }
  sigma_ = settings_.sigma0;
  C_ = Eigen::MatrixXd::Identity(n_, n_);
  B_ = Eigen::MatrixXd::Identity(n_, n_);
  D_ = Eigen::VectorXd::Ones(n_);
  p_c_ = Eigen::VectorXd::Zero(n_);
  p_sigma_ = Eigen::VectorXd::Zero(n_);
  generation_ = 0;
  eigen_generation_ = 0;
  best_history_.clear();
}

long CmaEs::remaining_evaluations() const {
  if (settings_.max_evaluations <= 0) return std::numeric_limits<long>::max();
  return std::max(0L, settings_.max_evaluations - evaluations_);
}

std::vector<double> CmaEs::mean() const {
  return space_.clip(space_.from_unit(std::vector<double>(mean_.data(), mean_.data() + n_)));
}

Eigen::VectorXd CmaEs::sample_inside(std::normal_distribution<double>& normal) {
  const int attempts = settings_.bounds == BoundsHandling::Resample ? settings_.resample_limit : 1;
  Eigen::VectorXd u(n_);
  for (int a = 0; a < attempts; ++a) {
    Eigen::VectorXd z(n_);
    for (int i = 0; i < n_; ++i) z[i] = normal(rng_);
    u = mean_ + sigma_ * (B_ * D_.cwiseProduct(z));
    if ((u.array() >= -1.0).all() && (u.array() <= 1.0).all()) return u;
  }
  return u.cwiseMax(-1.0).cwiseMin(1.0);
}

std::vector<Candidate> CmaEs::ask() {
  if (!pending_.empty()) throw OptError("cmaes: ask() called again before tell() of the last batch");
  if (finished_) return {};
  const long count = std::min<long>(params_.lambda, remaining_evaluations());
  // A fresh distribution per batch: its cached second normal would otherwise be state outside rng_.
  std::normal_distribution<double> normal(0.0, 1.0);
  for (long k = 0; k < count; ++k) {
    Eigen::VectorXd u = sample_inside(normal);
    Candidate c;
    c.id = next_id_++;
    c.x = space_.clip(space_.from_unit(std::vector<double>(u.data(), u.data() + n_)));
    c.trials = trials_;
    pending_.push_back(std::move(c));
    pending_unit_.push_back(std::move(u));
  }
  return pending_;
}

std::vector<Verdict> CmaEs::tell(const std::vector<Evaluation>& results) {
  if (pending_.empty()) throw OptError("cmaes: tell() without a pending ask()");
  if (results.size() != pending_.size()) {
    throw OptError("cmaes: tell() got " + std::to_string(results.size()) + " evaluations for the " +
                   std::to_string(pending_.size()) + " candidates of the last ask()");
  }
  std::map<std::uint64_t, std::size_t> index_of;
  for (std::size_t i = 0; i < pending_.size(); ++i) index_of[pending_[i].id] = i;
  // Check everything before changing any state, so a rejected tell() can be retried.
  std::vector<double> fitness(pending_.size(), 0.0);
  std::vector<bool> seen(pending_.size(), false);
  std::vector<std::size_t> position(results.size());
  for (std::size_t r = 0; r < results.size(); ++r) {
    const Evaluation& e = results[r];
    auto it = index_of.find(e.candidate.id);
    if (it == index_of.end()) {
      throw OptError("cmaes: tell() got candidate id " + std::to_string(e.candidate.id) +
                     ", which is not in the last ask()");
    }
    if (seen[it->second]) throw OptError("cmaes: tell() got candidate id " + std::to_string(e.candidate.id) + " twice");
    if (static_cast<int>(e.outcomes.size()) != trials_) {
      throw OptError("cmaes: candidate " + std::to_string(e.candidate.id) + " has " +
                     std::to_string(e.outcomes.size()) + " trial outcomes, expected " + std::to_string(trials_));
    }
    seen[it->second] = true;
    position[r] = it->second;
    fitness[it->second] = mean_value(e.outcomes);
  }

  std::vector<Verdict> verdicts;
  for (std::size_t r = 0; r < results.size(); ++r) {
    Verdict v;
    v.id = results[r].candidate.id;
    v.fitness = fitness[position[r]];
    v.info = {{"generation", generation_}, {"restart", restart_}, {"sigma", sigma_}};
    verdicts.push_back(std::move(v));
  }
  for (std::size_t i = 0; i < pending_.size(); ++i) {  // ask order: ties keep the earlier candidate
    if (fitness[i] > best_f_) {
      best_f_ = fitness[i];
      best_x_ = pending_[i].x;
    }
  }
  evaluations_ += static_cast<long>(pending_.size());

  std::string stop;
  if (static_cast<int>(pending_.size()) == params_.lambda) {
    std::vector<std::size_t> ranked(pending_.size());
    for (std::size_t i = 0; i < ranked.size(); ++i) ranked[i] = i;
    std::stable_sort(ranked.begin(), ranked.end(),
                     [&](std::size_t a, std::size_t b) { return ranked_value(fitness[a]) > ranked_value(fitness[b]); });
    update(ranked);
    stop = check_stop(fitness);
  }
  if (remaining_evaluations() == 0) stop = "max_evaluations";
  pending_.clear();
  pending_unit_.clear();

  if (!stop.empty()) {
    stop_reason_ = stop;
    if (stop != "max_evaluations" && restart_ < settings_.restarts) {
      ++restart_;
      start_restart();
    } else {
      finished_ = true;
    }
  }
  return verdicts;
}

void CmaEs::update(const std::vector<std::size_t>& ranked) {
  const StrategyParameters& p = params_;
  const Eigen::VectorXd old_mean = mean_;
  std::vector<Eigen::VectorXd> y(p.mu);
  Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n_);
  for (int k = 0; k < p.mu; ++k) {
    y[k] = (pending_unit_[ranked[k]] - old_mean) / sigma_;
    y_w += p.weights[k] * y[k];
  }
  mean_ = old_mean + sigma_ * y_w;  // c_m = 1

  const Eigen::VectorXd c_inv_sqrt_y = B_ * (B_.transpose() * y_w).cwiseQuotient(D_);
  p_sigma_ = (1.0 - p.c_sigma) * p_sigma_ + std::sqrt(p.c_sigma * (2.0 - p.c_sigma) * p.mueff) * c_inv_sqrt_y;
  const double ps_norm = p_sigma_.norm();
  const double ps_bias = std::sqrt(1.0 - std::pow(1.0 - p.c_sigma, 2.0 * static_cast<double>(generation_ + 1)));
  const bool h_sigma = ps_norm / ps_bias < (kHsigmaBase + kHsigmaDimensionTerm / (n_ + 1.0)) * p.chi_n;
  p_c_ = (1.0 - p.c_c) * p_c_ + (h_sigma ? std::sqrt(p.c_c * (2.0 - p.c_c) * p.mueff) : 0.0) * y_w;

  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n_, n_);
  for (int k = 0; k < p.mu; ++k) rank_mu += p.weights[k] * y[k] * y[k].transpose();
  const double lost_variance = h_sigma ? 0.0 : p.c_1 * p.c_c * (2.0 - p.c_c);  // c_1 delta(h_sigma)
  C_ = (1.0 - p.c_1 - p.c_mu + lost_variance) * C_ + p.c_1 * p_c_ * p_c_.transpose() + p.c_mu * rank_mu;

  sigma_ *= std::exp(p.c_sigma / p.d_sigma * (ps_norm / p.chi_n - 1.0));
  ++generation_;
  const double lag = 1.0 / ((p.c_1 + p.c_mu) * n_ * kEigenLagDivisor);
  if (static_cast<double>(generation_ - eigen_generation_) > lag) decompose();
}

void CmaEs::decompose() {
  C_ = 0.5 * (C_ + C_.transpose());  // rounding makes C drift from symmetric
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(C_);
  // Non-positive eigenvalues leave a zero in D, which check_stop() reports as "numerics".
  D_ = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  B_ = solver.eigenvectors();
  eigen_generation_ = generation_;
}

std::string CmaEs::check_stop(const std::vector<double>& fitness) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (double f : fitness) {
    if (std::isnan(f)) continue;
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  if (std::isfinite(hi)) best_history_.push_front(hi);
  const auto history_length = static_cast<std::size_t>(
      kHistoryBase + std::ceil(kHistoryPerDimension * n_ / static_cast<double>(params_.lambda)));
  while (best_history_.size() > history_length) best_history_.pop_back();

  if (!std::isfinite(sigma_) || !D_.allFinite() || !C_.allFinite() || D_.minCoeff() <= 0.0) return "numerics";
  const double condition = (D_.maxCoeff() / D_.minCoeff()) * (D_.maxCoeff() / D_.minCoeff());
  if (condition > settings_.max_condition) return "condition";
  const double spread = std::max(C_.diagonal().cwiseSqrt().maxCoeff(), p_c_.cwiseAbs().maxCoeff());
  if (sigma_ * spread < settings_.xtol) return "xtol";
  if (best_history_.size() >= history_length && std::isfinite(lo) && std::isfinite(hi)) {
    const auto [hmin, hmax] = std::minmax_element(best_history_.begin(), best_history_.end());
    if (std::max(hi, *hmax) - std::min(lo, *hmin) < settings_.ftol) return "ftol";
  }
  return "";
}

}  // namespace kicklab::opt
