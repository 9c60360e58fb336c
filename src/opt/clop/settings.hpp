#pragma once
// CLOP's settings, read from a task file's [optimizer_settings.clop] table (every key optional; an unknown
// key or a bad value is an OptError naming the origin and the key). Defaults are CLOP 0.0.9's
// (../shared/spec/optimizers.md section 1.2):
//   outcome = "win_loss"        "win_loss": the original logistic model, a trial's value 1 win, 0 loss,
//                               0.5 draw; "real": weighted least squares on real values (kicklab's mode
//                               for kick distance and the like)
//   H = 3                       localization height (R_j = H sigma_j)
//   draw_elo = 0                draws' Elo width (delta = draw_elo ln(10)/400); 100 suits chess
//   prior_strength = 1e-2       lambda of the Gaussian prior on the coefficients
//   max_weight_iterations = 7   weighting terms per refresh (0: until the 1% rule stops)
//   refresh_rate = 0.1          next refresh after 1 + floor(rate * next) more trials
//   gibbs_steps_per_dim = 1000  Metropolis-within-Gibbs steps per sample and dimension
//   batch = 1                   candidates per ask() (kicklab's extension: several samples from the same
//                               weights, so that local workers run them in parallel; CLOP asks one at a time)
//   correlations = "all"        "all": full quadratic; "none": independent quadratic (no x_i x_j terms)
//   estimator = "sample_mean"   "sample_mean": the weighted sample mean (CMESampleMean, what clop-console
//                               prints); "regression_max": argmax of the model when it is concave and its
//                               maximum lies in the cube with weight 1, else the sample mean
//                               (CMERegressionMAPMax, the GUI's estimator)
//   max_evaluations = 0         evaluations (candidates) before done(); 0 = no limit
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <toml++/toml.h>

namespace kicklab::opt {

struct ClopSettings {
  enum class Outcome { WinLoss, Real };
  enum class Estimator { SampleMean, RegressionMax };

  Outcome outcome = Outcome::WinLoss;
  double height = 3.0;
  double draw_elo = 0.0;
  double prior_strength = 1e-2;
  int max_weight_iterations = 7;
  double refresh_rate = 0.1;
  int gibbs_steps_per_dim = 1000;
  int batch = 1;
  bool correlations = true;
  Estimator estimator = Estimator::SampleMean;
  std::int64_t max_evaluations = 0;

  static ClopSettings from_toml(const toml::table& table, const std::string& origin);
  // Throws OptError (naming `origin`) for a value out of its range.
  void validate(const std::string& origin) const;

  nlohmann::json to_json() const;
  static ClopSettings from_json(const nlohmann::json& j, const std::string& origin);
};

}  // namespace kicklab::opt
