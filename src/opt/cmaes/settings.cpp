#include "opt/cmaes/settings.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "opt/space.hpp"

namespace kicklab::opt {

namespace {

const char* const kKeys = "sigma0, population, max_evaluations, ftol, xtol, max_condition, restarts, "
                          "restart_mean, bounds, resample_limit";

std::string where(const std::string& origin, const std::string& key) { return origin + ": key '" + key + "'"; }

double positive_number(const toml::node& node, const std::string& origin, const std::string& key) {
  std::optional<double> v = node.value<double>();
  if (!node.is_number() || !v) throw OptError(where(origin, key) + " must be a number");
  if (!std::isfinite(*v) || *v <= 0.0) throw OptError(where(origin, key) + " must be > 0");
  return *v;
}

std::int64_t integer(const toml::node& node, const std::string& origin, const std::string& key,
                     std::int64_t min, std::int64_t max) {
  const toml::value<std::int64_t>* v = node.as_integer();
  if (!v) throw OptError(where(origin, key) + " must be an integer");
  if (v->get() < min || v->get() > max) {
    throw OptError(where(origin, key) + " must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return v->get();
}

std::string text(const toml::node& node, const std::string& origin, const std::string& key) {
  const toml::value<std::string>* v = node.as_string();
  if (!v) throw OptError(where(origin, key) + " must be a string");
  return v->get();
}

const char* name_of(BoundsHandling b) { return b == BoundsHandling::Clip ? "clip" : "resample"; }
const char* name_of(RestartMean r) { return r == RestartMean::Initial ? "initial" : "random"; }

BoundsHandling bounds_from(const std::string& s, const std::string& place) {
  if (s == "resample") return BoundsHandling::Resample;
  if (s == "clip") return BoundsHandling::Clip;
  throw OptError(place + " must be \"resample\" or \"clip\", got \"" + s + "\"");
}

RestartMean restart_mean_from(const std::string& s, const std::string& place) {
  if (s == "random") return RestartMean::Random;
  if (s == "initial") return RestartMean::Initial;
  throw OptError(place + " must be \"random\" or \"initial\", got \"" + s + "\"");
}

// Limits that keep lambda * 2^restarts and the counters inside their types.
constexpr std::int64_t kMaxPopulation = 1 << 20;
constexpr std::int64_t kMaxRestarts = 20;

}  // namespace

CmaEsSettings CmaEsSettings::from_toml(const toml::table& table, const std::string& origin) {
  CmaEsSettings s;
  for (const auto& [k, node] : table) {
    const std::string key(k.str());
    if (key == "sigma0") {
      s.sigma0 = positive_number(node, origin, key);
    } else if (key == "population") {
      s.population = static_cast<int>(integer(node, origin, key, 0, kMaxPopulation));
      if (s.population == 1) throw OptError(where(origin, key) + " must be 0 (default) or >= 2");
    } else if (key == "max_evaluations") {
      s.max_evaluations = static_cast<long>(integer(node, origin, key, 0, std::numeric_limits<long>::max()));
    } else if (key == "ftol") {
      s.ftol = positive_number(node, origin, key);
    } else if (key == "xtol") {
      s.xtol = positive_number(node, origin, key);
    } else if (key == "max_condition") {
      s.max_condition = positive_number(node, origin, key);
    } else if (key == "restarts") {
      s.restarts = static_cast<int>(integer(node, origin, key, 0, kMaxRestarts));
    } else if (key == "restart_mean") {
      s.restart_mean = restart_mean_from(text(node, origin, key), where(origin, key));
    } else if (key == "bounds") {
      s.bounds = bounds_from(text(node, origin, key), where(origin, key));
    } else if (key == "resample_limit") {
      s.resample_limit = static_cast<int>(integer(node, origin, key, 1, kMaxPopulation));
    } else {
      throw OptError(origin + ": unknown key '" + key + "' (known: " + kKeys + ")");
    }
  }
  return s;
}

nlohmann::json CmaEsSettings::to_json() const {
  return {{"sigma0", sigma0},       {"population", population},     {"max_evaluations", max_evaluations},
          {"ftol", ftol},           {"xtol", xtol},                 {"max_condition", max_condition},
          {"restarts", restarts},   {"restart_mean", name_of(restart_mean)},
          {"bounds", name_of(bounds)}, {"resample_limit", resample_limit}};
}

CmaEsSettings CmaEsSettings::from_json(const nlohmann::json& j) {
  try {
    CmaEsSettings s;
    s.sigma0 = j.at("sigma0").get<double>();
    s.population = j.at("population").get<int>();
    s.max_evaluations = j.at("max_evaluations").get<long>();
    s.ftol = j.at("ftol").get<double>();
    s.xtol = j.at("xtol").get<double>();
    s.max_condition = j.at("max_condition").get<double>();
    s.restarts = j.at("restarts").get<int>();
    s.restart_mean = restart_mean_from(j.at("restart_mean").get<std::string>(), "state: settings.restart_mean");
    s.bounds = bounds_from(j.at("bounds").get<std::string>(), "state: settings.bounds");
    s.resample_limit = j.at("resample_limit").get<int>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw OptError(std::string("state: cmaes settings: ") + e.what());
  }
}

}  // namespace kicklab::opt
