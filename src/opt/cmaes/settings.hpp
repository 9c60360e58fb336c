#pragma once
// CMA-ES settings: the task file's [optimizer_settings.cmaes] table. Every key is optional; the defaults
// are Hansen's (tutorial and his reference code) unless said otherwise.
#include <nlohmann/json.hpp>
#include <string>
#include <toml++/toml.h>

namespace kicklab::opt {

enum class BoundsHandling {
  // Draw again (up to resample_limit times) a sample that falls outside the box, then clip the last one.
  // Hansen's tutorial names resampling as the simple choice when the optimum is not on the boundary; it
  // leaves the distribution untouched (pagmo without force_bounds, the reference, never sees the bounds
  // on the test problems).
  Resample,
  // Project onto the box (pagmo's force_bounds): the clipped point is evaluated and used in the update.
  Clip,
};

// Where an IPOP restart puts the new mean.
enum class RestartMean {
  Random,   // uniform in the box, as Auger & Hansen's IPOP (2005)
  Initial,  // the task's expert values again
};

struct CmaEsSettings {
  // Initial step size in the normalized cube [-1, 1]^d: every coordinate starts with standard deviation
  // sigma0 * (max - min) / 2, i.e. sigma0 is relative to the half-width of the box. 0.3 puts the box
  // edge at about 3.3 sigma from its centre (Hansen: the optimum should lie within x0 +- 3 sigma0).
  // pagmo's sigma0 is relative to the full width: pagmo_sigma0 = sigma0 / 2.
  double sigma0 = 0.3;
  int population = 0;          // lambda; 0: Hansen's 4 + floor(3 ln n). Doubled at each restart (IPOP)
  long max_evaluations = 0;    // candidates told (all restarts together); 0: no limit
  // Stop (then restart if any restart is left) when the fitness range over the current generation and
  // the best fitness of the last 10 + ceil(30 n / lambda) generations is below ftol (Hansen's TolFun) ...
  double ftol = 1e-11;
  // ... or when sigma * max(sqrt(diag C), |p_c|) is below xtol in the cube (Hansen's TolX) ...
  double xtol = 1e-11;
  // ... or when the condition number of C exceeds max_condition (Hansen's ConditionCov).
  double max_condition = 1e14;
  int restarts = 0;            // IPOP restarts, each with twice the previous population
  RestartMean restart_mean = RestartMean::Random;
  BoundsHandling bounds = BoundsHandling::Resample;
  int resample_limit = 100;    // draws per candidate before clipping (Resample only)

  // Keys: sigma0, population, max_evaluations, ftol, xtol, max_condition, restarts,
  // restart_mean ("random" | "initial"), bounds ("resample" | "clip"), resample_limit.
  // An unknown key, a wrong type or a value out of range is an OptError naming origin and key.
  static CmaEsSettings from_toml(const toml::table& table, const std::string& origin);

  nlohmann::json to_json() const;
  static CmaEsSettings from_json(const nlohmann::json& j);  // throws OptError naming "state"
};

}  // namespace kicklab::opt
