#include "opt/task_file.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

namespace kicklab::opt {

namespace {

const std::set<std::string>& known_keys() {
  static const std::set<std::string> keys = {"task", "trials", "optimizer", "settings", "optimizer_settings",
                                             "parameter", "subsets", "subset"};
  return keys;
}

std::string required_string(const toml::table& t, const std::string& key, const std::string& origin) {
  const toml::node* n = t.get(key);
  if (!n) throw OptError(origin + ": missing key '" + key + "'");
  if (!n->is_string() || n->value<std::string>()->empty()) {
    throw OptError(origin + ":" + std::to_string(n->source().begin.line) + ": '" + key +
                   "' must be a non-empty string");
  }
  return *n->value<std::string>();
}

// Moved out of the parsed root, not copied: toml++ copies drop the source regions, and the optimizers'
// and tasks' settings parsers name the line of a bad key from them.
toml::table optional_table(toml::table& t, const std::string& key, const std::string& origin) {
  toml::node* n = t.get(key);
  if (!n) return {};
  if (!n->is_table()) {
    throw OptError(origin + ":" + std::to_string(n->source().begin.line) + ": '" + key + "' must be a table");
  }
  return std::move(*n->as_table());
}

void read_subsets(toml::table& root, const std::string& origin, TaskFile& file) {
  const toml::table subsets = optional_table(root, "subsets", origin);
  for (const auto& [name, value] : subsets) {
    const std::string where = origin + ":" + std::to_string(value.source().begin.line) + ": subsets." +
                              std::string(name.str());
    const toml::array* names = value.as_array();
    if (names == nullptr || names->empty()) throw OptError(where + " must be a non-empty list of parameter names");
    std::vector<std::string>& list = file.subsets[std::string(name.str())];
    for (const toml::node& n : *names) {
      const auto s = n.value<std::string>();
      if (!n.is_string() || !s) throw OptError(where + " must be a list of parameter names");
      const std::vector<std::string> known = file.space.names();
      if (std::find(known.begin(), known.end(), *s) == known.end()) throw OptError(where + ": '" + *s + "' is not a [[parameter]]");
      if (std::find(list.begin(), list.end(), *s) != list.end()) throw OptError(where + ": '" + *s + "' twice");
      list.push_back(*s);
    }
  }
  if (const toml::node* n = root.get("subset")) {
    const auto s = n->value<std::string>();
    if (!n->is_string() || !s || !file.subsets.contains(*s)) {
      throw OptError(origin + ":" + std::to_string(n->source().begin.line) +
                     ": 'subset' must name one of the [subsets]");
    }
    file.subset = *s;
  }
}

}  // namespace

TaskFile parse_task_file(const std::string& text, const std::string& origin) {
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw OptError(origin + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  for (const auto& [key, value] : root) {
    if (!known_keys().contains(std::string(key.str()))) {
      throw OptError(origin + ":" + std::to_string(value.source().begin.line) + ": unknown key '" +
                     std::string(key.str()) + "' (task, trials, optimizer, settings, optimizer_settings, subsets, subset, parameter)");
    }
  }
  TaskFile file;
  file.path = origin;
  file.task = required_string(root, "task", origin);
  file.optimizer = required_string(root, "optimizer", origin);
  const toml::node* trials = root.get("trials");
  if (!trials) throw OptError(origin + ": missing key 'trials'");
  const auto k = trials->value<std::int64_t>();
  if (!trials->is_integer() || !k || *k < 1 || *k > 100000) {
    throw OptError(origin + ":" + std::to_string(trials->source().begin.line) +
                   ": 'trials' must be a whole number from 1");
  }
  file.trials = static_cast<int>(*k);
  file.settings = optional_table(root, "settings", origin);
  file.optimizer_settings = optional_table(root, "optimizer_settings", origin);
  for (const auto& [name, value] : file.optimizer_settings) {
    if (!value.is_table()) {
      throw OptError(origin + ":" + std::to_string(value.source().begin.line) + ": optimizer_settings." +
                     std::string(name.str()) + " must be a table");
    }
  }
  file.space = SearchSpace::from_toml(root, origin);
  read_subsets(root, origin, file);
  return file;
}

TaskFile load_task_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw OptError(path.string() + ": cannot read the task file");
  std::ostringstream text;
  text << in.rdbuf();
  TaskFile file = parse_task_file(text.str(), path.string());
  file.path = path;
  return file;
}

}  // namespace kicklab::opt
