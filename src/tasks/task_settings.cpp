#include "tasks/task_settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace kicklab::tasks::settings {

namespace {
std::string where(const toml::node& n, const std::string& origin) {
  return origin + ":" + std::to_string(n.source().begin.line);
}
}  // namespace

void check_keys(const toml::table& t, const std::set<std::string>& keys, const std::string& task,
                const std::string& origin) {
  for (const auto& [key, value] : t) {
    if (!keys.contains(std::string(key.str()))) {
      throw opt::OptError(where(value, origin) + ": unknown key settings." + std::string(key.str()) + " for the " +
                          task + " task");
    }
  }
}

const toml::node& required(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node* n = t.get(key);
  if (n == nullptr) throw opt::OptError(origin + ": [settings] misses '" + key + "'");
  return *n;
}

double number(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node& n = required(t, key, origin);
  const auto v = n.value<double>();
  if (!v || !std::isfinite(*v)) throw opt::OptError(where(n, origin) + ": settings." + key + " must be a number");
  return *v;
}

double at_least(const toml::table& t, const std::string& key, double min, const std::string& origin) {
  const double v = number(t, key, origin);
  if (v < min) throw opt::OptError(origin + ": settings." + key + " must be >= " + fmt::format("{}", min));
  return v;
}

int robot_type(const toml::table& t, const std::string& origin) {
  const double type = number(t, "robot_type", origin);
  if (type != std::floor(type) || type < 0 || type > 4) throw opt::OptError(origin + ": settings.robot_type must be 0..4");
  return static_cast<int>(type);
}

bool boolean(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node& n = required(t, key, origin);
  if (!n.is_boolean()) throw opt::OptError(where(n, origin) + ": settings." + key + " must be true or false");
  return *n.value<bool>();
}

std::string text(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node& n = required(t, key, origin);
  if (!n.is_string()) throw opt::OptError(where(n, origin) + ": settings." + key + " must be a string");
  return *n.value<std::string>();
}

std::vector<std::string> texts(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node& n = required(t, key, origin);
  const toml::array* list = n.as_array();
  std::vector<std::string> out;
  if (list != nullptr) {
    for (const toml::node& e : *list) {
      if (!e.is_string()) break;
      out.push_back(*e.value<std::string>());
    }
  }
  if (list == nullptr || list->empty() || out.size() != list->size()) {
    throw opt::OptError(where(n, origin) + ": settings." + key + " must be a list of names");
  }
  return out;
}

std::array<double, 2> range(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node& n = required(t, key, origin);
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != 2 || !(*a)[0].value<double>() || !(*a)[1].value<double>()) {
    throw opt::OptError(where(n, origin) + ": settings." + key + " must be [min, max]");
  }
  const std::array<double, 2> r = {*(*a)[0].value<double>(), *(*a)[1].value<double>()};
  if (!(r[0] > 0.0) || r[1] < r[0]) {
    throw opt::OptError(where(n, origin) + ": settings." + key + " must be [min, max] with 0 < min <= max");
  }
  return r;
}

std::map<std::string, std::string> held_layers(const toml::table& t, const std::vector<std::string>& walk_sets,
                                               const std::string& learned_set, const std::string& origin) {
  std::map<std::string, std::string> layers;
  const toml::node* n = t.get("held_layers");
  if (n == nullptr) return layers;
  const toml::table* table = n->as_table();
  if (table == nullptr) {
    throw opt::OptError(where(*n, origin) + ": settings.held_layers must be a table of set name = TOML text");
  }
  for (const auto& [key, value] : *table) {
    const std::string set(key.str());
    if (!value.is_string()) {
      throw opt::OptError(where(value, origin) + ": settings.held_layers." + set + " must be a string (TOML text)");
    }
    if (set == learned_set) {
      throw opt::OptError(where(value, origin) + ": settings.held_layers names the learned set '" + set +
                          "' (its values are the searched parameters)");
    }
    if (std::find(walk_sets.begin(), walk_sets.end(), set) == walk_sets.end()) {
      throw opt::OptError(where(value, origin) + ": settings.held_layers names '" + set +
                          "', not one of settings.walk_sets");
    }
    layers[set] = *value.value<std::string>();
  }
  return layers;
}

}  // namespace kicklab::tasks::settings
