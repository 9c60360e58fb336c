#include "opt/clop/settings.hpp"

#include <cmath>
#include <set>

#include "opt/space.hpp"

namespace kicklab::opt {

namespace {

const std::set<std::string> kKeys = {"outcome",        "H",          "draw_elo",
                                     "prior_strength", "max_weight_iterations",
                                     "refresh_rate",   "gibbs_steps_per_dim",
                                     "batch",          "correlations",
                                     "estimator",      "max_evaluations"};

std::string where(const std::string& origin, const toml::node& node, const std::string& key) {
  const auto line = node.source().begin.line;
  return origin + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": clop setting '" + key + "'";
}

double number(const toml::node& node, const std::string& at) {
  if (auto v = node.value<double>()) return *v;
  throw OptError(at + " must be a number");
}

std::int64_t integer(const toml::node& node, const std::string& at) {
  if (const auto* v = node.as_integer()) return v->get();
  throw OptError(at + " must be an integer");
}

std::string text(const toml::node& node, const std::string& at) {
  if (const auto* v = node.as_string()) return v->get();
  throw OptError(at + " must be a string");
}

const char* outcome_name(ClopSettings::Outcome o) { return o == ClopSettings::Outcome::Real ? "real" : "win_loss"; }
const char* estimator_name(ClopSettings::Estimator e) {
  return e == ClopSettings::Estimator::RegressionMax ? "regression_max" : "sample_mean";
}

ClopSettings::Outcome parse_outcome(const std::string& s, const std::string& at) {
  if (s == "win_loss") return ClopSettings::Outcome::WinLoss;
  if (s == "real") return ClopSettings::Outcome::Real;
  throw OptError(at + ": '" + s + "' is neither \"win_loss\" nor \"real\"");
}

ClopSettings::Estimator parse_estimator(const std::string& s, const std::string& at) {
  if (s == "sample_mean") return ClopSettings::Estimator::SampleMean;
  if (s == "regression_max") return ClopSettings::Estimator::RegressionMax;
  throw OptError(at + ": '" + s + "' is neither \"sample_mean\" nor \"regression_max\"");
}

bool parse_correlations(const std::string& s, const std::string& at) {
  if (s == "all") return true;
  if (s == "none") return false;
  throw OptError(at + ": '" + s + "' is neither \"all\" nor \"none\"");
}

int small_int(std::int64_t v, const std::string& at) {
  if (v < 0 || v > 1'000'000'000) throw OptError(at + " out of range");
  return static_cast<int>(v);
}

}  // namespace

ClopSettings ClopSettings::from_toml(const toml::table& table, const std::string& origin) {
  ClopSettings s;
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    const std::string at = where(origin, node, k);
    if (!kKeys.contains(k)) {
      throw OptError(at + " is unknown (outcome, H, draw_elo, prior_strength, max_weight_iterations, "
                          "refresh_rate, gibbs_steps_per_dim, batch, correlations, estimator, max_evaluations)");
    }
    if (k == "outcome") s.outcome = parse_outcome(text(node, at), at);
    if (k == "H") s.height = number(node, at);
    if (k == "draw_elo") s.draw_elo = number(node, at);
    if (k == "prior_strength") s.prior_strength = number(node, at);
    if (k == "max_weight_iterations") s.max_weight_iterations = small_int(integer(node, at), at);
    if (k == "refresh_rate") s.refresh_rate = number(node, at);
    if (k == "gibbs_steps_per_dim") s.gibbs_steps_per_dim = small_int(integer(node, at), at);
    if (k == "batch") s.batch = small_int(integer(node, at), at);
    if (k == "correlations") s.correlations = parse_correlations(text(node, at), at);
    if (k == "estimator") s.estimator = parse_estimator(text(node, at), at);
    if (k == "max_evaluations") s.max_evaluations = integer(node, at);
  }
  s.validate(origin);
  return s;
}

void ClopSettings::validate(const std::string& origin) const {
  const std::string at = origin + ": clop setting ";
  if (!std::isfinite(height) || !(height > 0.0)) throw OptError(at + "'H' must be > 0");
  if (!std::isfinite(draw_elo) || draw_elo < 0.0) throw OptError(at + "'draw_elo' must be >= 0");
  if (!std::isfinite(prior_strength) || !(prior_strength > 0.0)) {
    throw OptError(at + "'prior_strength' must be > 0 (the prior keeps the fit defined)");
  }
  if (max_weight_iterations < 0) throw OptError(at + "'max_weight_iterations' must be >= 0");
  if (!std::isfinite(refresh_rate) || refresh_rate < 0.0) throw OptError(at + "'refresh_rate' must be >= 0");
  if (gibbs_steps_per_dim < 1) throw OptError(at + "'gibbs_steps_per_dim' must be >= 1");
  if (batch < 1) throw OptError(at + "'batch' must be >= 1");
  if (max_evaluations < 0) throw OptError(at + "'max_evaluations' must be >= 0 (0 = no limit)");
}

nlohmann::json ClopSettings::to_json() const {
  return {{"outcome", outcome_name(outcome)},
          {"H", height},
          {"draw_elo", draw_elo},
          {"prior_strength", prior_strength},
          {"max_weight_iterations", max_weight_iterations},
          {"refresh_rate", refresh_rate},
          {"gibbs_steps_per_dim", gibbs_steps_per_dim},
          {"batch", batch},
          {"correlations", correlations ? "all" : "none"},
          {"estimator", estimator_name(estimator)},
          {"max_evaluations", max_evaluations}};
}

ClopSettings ClopSettings::from_json(const nlohmann::json& j, const std::string& origin) {
  try {
    ClopSettings s;
    const std::string at = origin + ": clop settings";
    s.outcome = parse_outcome(j.at("outcome").get<std::string>(), at);
    s.height = j.at("H").get<double>();
    s.draw_elo = j.at("draw_elo").get<double>();
    s.prior_strength = j.at("prior_strength").get<double>();
    s.max_weight_iterations = j.at("max_weight_iterations").get<int>();
    s.refresh_rate = j.at("refresh_rate").get<double>();
    s.gibbs_steps_per_dim = j.at("gibbs_steps_per_dim").get<int>();
    s.batch = j.at("batch").get<int>();
    s.correlations = parse_correlations(j.at("correlations").get<std::string>(), at);
    s.estimator = parse_estimator(j.at("estimator").get<std::string>(), at);
    s.max_evaluations = j.at("max_evaluations").get<std::int64_t>();
    s.validate(origin);
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw OptError(origin + ": clop settings: " + e.what());
  }
}

}  // namespace kicklab::opt
