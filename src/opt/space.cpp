#include "opt/space.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace kicklab::opt {

SearchSpace::SearchSpace(std::vector<Parameter> parameters) : parameters_(std::move(parameters)) {
  if (parameters_.empty()) throw OptError("search space: no parameter");
  std::set<std::string> seen;
  for (const Parameter& p : parameters_) {
    if (p.name.empty()) throw OptError("search space: a parameter without a name");
    if (!seen.insert(p.name).second) throw OptError("search space: parameter '" + p.name + "' given twice");
    if (!std::isfinite(p.min) || !std::isfinite(p.max) || !(p.min < p.max)) {
      throw OptError("search space: parameter '" + p.name + "' needs finite min < max");
    }
    if (!(p.initial >= p.min && p.initial <= p.max)) {
      throw OptError("search space: parameter '" + p.name + "': initial value outside [min, max]");
    }
  }
}

namespace {

double number(const toml::table& t, const std::string& key, const std::string& where) {
  const toml::node* n = t.get(key);
  if (!n) throw OptError(where + ": missing key '" + key + "'");
  if (auto v = n->value<double>()) return *v;
  throw OptError(where + ": key '" + key + "' must be a number");
}

}  // namespace

SearchSpace SearchSpace::from_toml(const toml::table& task, const std::string& origin) {
  const toml::node* node = task.get("parameter");
  if (!node) throw OptError(origin + ": no [[parameter]] entries");
  const toml::array* list = node->as_array();
  if (!list || !list->is_array_of_tables()) throw OptError(origin + ": 'parameter' must be [[parameter]] tables");
  std::vector<Parameter> params;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const toml::table& t = *list->get(i)->as_table();
    const auto line = t.source().begin.line;
    std::string where = origin + ":" + std::to_string(line) + ": [[parameter]] #" + std::to_string(i + 1);
    for (const auto& [key, value] : t) {
      const std::string k(key.str());
      if (k != "name" && k != "min" && k != "max" && k != "initial") {
        throw OptError(where + ": unknown key '" + k + "' (name, min, max, initial)");
      }
    }
    Parameter p;
    const toml::node* name = t.get("name");
    if (!name || !name->is_string()) throw OptError(where + ": 'name' must be a string");
    p.name = name->value<std::string>().value();
    where += " (" + p.name + ")";
    p.min = number(t, "min", where);
    p.max = number(t, "max", where);
    p.initial = number(t, "initial", where);
    params.push_back(std::move(p));
  }
  try {
    return SearchSpace(std::move(params));
  } catch (const OptError& e) {
    throw OptError(origin + ": " + e.what());
  }
}

std::vector<std::string> SearchSpace::names() const {
  std::vector<std::string> out;
  for (const Parameter& p : parameters_) out.push_back(p.name);
  return out;
}

std::vector<double> SearchSpace::initial() const {
  std::vector<double> out;
  for (const Parameter& p : parameters_) out.push_back(p.initial);
  return out;
}

std::vector<double> SearchSpace::to_unit(const std::vector<double>& x) const {
  if (x.size() != size()) throw OptError("search space: a point of the wrong dimension");
  std::vector<double> u(size());
  for (std::size_t i = 0; i < size(); ++i) {
    const Parameter& p = parameters_[i];
    u[i] = -1.0 + 2.0 * (x[i] - p.min) / (p.max - p.min);
  }
  return u;
}

std::vector<double> SearchSpace::from_unit(const std::vector<double>& u) const {
  if (u.size() != size()) throw OptError("search space: a point of the wrong dimension");
  std::vector<double> x(size());
  for (std::size_t i = 0; i < size(); ++i) {
    const Parameter& p = parameters_[i];
    x[i] = p.min + (u[i] + 1.0) * 0.5 * (p.max - p.min);
  }
  return x;
}

std::vector<double> SearchSpace::clip(const std::vector<double>& x) const {
  if (x.size() != size()) throw OptError("search space: a point of the wrong dimension");
  std::vector<double> out(size());
  for (std::size_t i = 0; i < size(); ++i) out[i] = std::clamp(x[i], parameters_[i].min, parameters_[i].max);
  return out;
}

bool SearchSpace::contains(const std::vector<double>& x) const {
  if (x.size() != size()) return false;
  for (std::size_t i = 0; i < size(); ++i) {
    if (!(x[i] >= parameters_[i].min && x[i] <= parameters_[i].max)) return false;
  }
  return true;
}

}  // namespace kicklab::opt
