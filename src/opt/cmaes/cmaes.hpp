#pragma once
// CMA-ES (Hansen's (mu/mu_w, lambda)-CMA-ES with full covariance, tutorial defaults) behind the ask/tell
// interface, with box bounds and IPOP restarts (Auger & Hansen 2005: each restart doubles the population).
//
// The search runs in the normalized cube [-1, 1]^d (SearchSpace::to_unit/from_unit), so parameters in mm
// and rad are stepped alike; the first mean is the task's initial values. Every ask() is one generation of
// lambda candidates (fewer only for the last one when max_evaluations cuts it: that batch is evaluated and
// counted but not used for an update). A candidate's fitness is mean_value(outcomes), maximized; NaN ranks
// last. Ranking breaks ties by ask order, so results may be told in any order.
// Verdict info: {"generation": g (within the restart, 0-based), "restart": r, "sigma": step size in the cube}.
#include <Eigen/Dense>
#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "opt/cmaes/settings.hpp"
#include "opt/cmaes/strategy_parameters.hpp"
#include "opt/optimizer.hpp"
#include "opt/space.hpp"

namespace kicklab::opt {

class CmaEs : public Optimizer {
 public:
  // trials: trials per candidate (>= 1); seed: the generator of every sample and restart mean.
  CmaEs(const SearchSpace& space, CmaEsSettings settings, int trials, std::uint64_t seed);

  std::string_view name() const override { return "cmaes"; }
  std::vector<Candidate> ask() override;
  std::vector<Verdict> tell(const std::vector<Evaluation>& results) override;
  bool done() const override { return finished_; }
  std::vector<double> best() const override { return best_x_; }
  double best_fitness() const override { return best_f_; }
  // Valid at any time (also between ask() and tell(): the pending batch is part of the state).
  nlohmann::json save() const override;
  void restore(const nlohmann::json& state) override;

  // For tests, logs and the history.
  const CmaEsSettings& settings() const { return settings_; }
  const StrategyParameters& parameters() const { return params_; }
  int restart() const { return restart_; }
  long generation() const { return generation_; }
  long evaluations() const { return evaluations_; }
  double sigma() const { return sigma_; }
  std::vector<double> mean() const;  // search-space units
  // Why the last restart (or the run) stopped: "ftol", "xtol", "condition", "numerics",
  // "max_evaluations"; empty while running.
  const std::string& stop_reason() const { return stop_reason_; }

 private:
  void start_restart();  // resets the distribution for restart_ with lambda = lambda0 * 2^restart_
  Eigen::VectorXd sample_inside(std::normal_distribution<double>& normal);
  void update(const std::vector<std::size_t>& ranked);  // indices into pending_, best first
  void decompose();
  // Records the generation's best and returns why this restart should stop (empty: go on).
  std::string check_stop(const std::vector<double>& fitness);
  int lambda_of_restart(int restart) const;
  long remaining_evaluations() const;

  SearchSpace space_;
  CmaEsSettings settings_;
  int trials_ = 1;
  int n_ = 0;
  std::mt19937_64 rng_;
  StrategyParameters params_;

  Eigen::VectorXd mean_;   // in the cube
  double sigma_ = 0.0;
  Eigen::MatrixXd C_;
  Eigen::MatrixXd B_;      // eigenvectors of C (columns) at the last decomposition
  Eigen::VectorXd D_;      // square roots of the eigenvalues
  Eigen::VectorXd p_c_;
  Eigen::VectorXd p_sigma_;
  long generation_ = 0;          // generations updated in this restart
  long eigen_generation_ = 0;    // generation_ at the last decomposition
  std::deque<double> best_history_;  // best fitness of the recent generations (TolFun)
  int restart_ = 0;

  long evaluations_ = 0;
  std::uint64_t next_id_ = 0;
  std::vector<double> best_x_;
  double best_f_ = 0.0;
  bool finished_ = false;
  std::string stop_reason_;

  std::vector<Candidate> pending_;           // the last ask(), until its tell()
  std::vector<Eigen::VectorXd> pending_unit_;  // the same points in the cube (exact, for the update)
};

}  // namespace kicklab::opt
