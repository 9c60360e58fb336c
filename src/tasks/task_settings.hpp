#pragma once
// Reading a task file's [settings] for the walk tasks: each value checked, an error an OptError naming the
// file (and the line where toml++ knows it) and the key.
#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "opt/task_file.hpp"

namespace kicklab::tasks::settings {

// OptError for a key of `t` that is not in `keys` ("for the <task> task").
void check_keys(const toml::table& t, const std::set<std::string>& keys, const std::string& task,
                const std::string& origin);
const toml::node& required(const toml::table& t, const std::string& key, const std::string& origin);
double number(const toml::table& t, const std::string& key, const std::string& origin);
double at_least(const toml::table& t, const std::string& key, double min, const std::string& origin);
int robot_type(const toml::table& t, const std::string& origin);  // 0..4
bool boolean(const toml::table& t, const std::string& key, const std::string& origin);
std::string text(const toml::table& t, const std::string& key, const std::string& origin);
std::vector<std::string> texts(const toml::table& t, const std::string& key, const std::string& origin);  // non-empty
// [min, max] with 0 < min <= max.
std::array<double, 2> range(const toml::table& t, const std::string& key, const std::string& origin);
// The optional settings.held_layers of a walk task: set name -> TOML text layered last on that held set
// (the sets an earlier stage of walk-progression learned), e.g.
//   [settings.held_layers]
//   initial = """max_step_size_x = 180.0 ..."""
// Each name must be one of `walk_sets` and not the learned set (its values are the searched ones); the
// text is checked where the sets are loaded. Empty when the key is absent.
std::map<std::string, std::string> held_layers(const toml::table& t, const std::vector<std::string>& walk_sets,
                                               const std::string& learned_set, const std::string& origin);

}  // namespace kicklab::tasks::settings
