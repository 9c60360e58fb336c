#include "agent/core/parameters.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace kicklab::agent {

namespace {

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ParameterError(fmt::format("{}: cannot open the parameter file", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string where(std::string_view origin, const toml::node& node) {
  const auto& src = node.source();
  if (src.begin.line == 0) return std::string(origin);
  return fmt::format("{}:{}", origin, src.begin.line);
}

// Calls f(dotted name, value node) for every leaf of the table.
template <typename F>
void for_each_leaf(const toml::table& table, const std::string& prefix, F&& f) {
  for (const auto& [key, node] : table) {
    const std::string name = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      for_each_leaf(*sub, name, f);
    } else {
      f(name, node);
    }
  }
}

std::vector<std::filesystem::path> toml_files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

Parameters Parameters::load(std::span<const std::filesystem::path> bases,
                            std::span<const std::filesystem::path> overlays) {
  Parameters p;
  for (const auto& b : bases) p.declare_file(b);
  for (const auto& o : overlays) p.overlay_file(o);
  return p;
}

void Parameters::declare_file(const std::filesystem::path& file) { read(read_file(file), file.string(), true); }
void Parameters::overlay_file(const std::filesystem::path& file) { read(read_file(file), file.string(), false); }
void Parameters::declare_text(std::string_view toml, std::string_view origin) { read(toml, origin, true); }
void Parameters::overlay_text(std::string_view toml, std::string_view origin) { read(toml, origin, false); }

void Parameters::read(std::string_view text, std::string_view origin, bool declaring) {
  toml::table table;
  try {
    table = toml::parse(text, std::string(origin));
  } catch (const toml::parse_error& e) {
    throw ParameterError(fmt::format("{}:{}:{}: {}", origin, e.source().begin.line, e.source().begin.column,
                                     e.description()));
  }
  // Check everything first, so a bad file changes nothing.
  std::vector<std::pair<std::string, double>> values;
  for_each_leaf(table, "", [&](const std::string& name, const toml::node& node) {
    double value = 0.0;
    if (auto d = node.value_exact<double>()) {
      value = *d;
    } else if (auto i = node.value_exact<std::int64_t>()) {
      value = static_cast<double>(*i);
    } else if (auto b = node.value_exact<bool>()) {
      value = *b ? 1.0 : 0.0;
    } else {
      throw ParameterError(fmt::format("{}: parameter '{}' must be a number or a boolean", where(origin, node), name));
    }
    const bool known = values_.contains(name);
    if (declaring && known)
      throw ParameterError(fmt::format("{}: parameter '{}' is already declared in {}", where(origin, node), name,
                                       origins_.find(name)->second));
    if (!declaring && !known)
      throw ParameterError(fmt::format("{}: unknown parameter '{}' (the base files do not declare it)",
                                       where(origin, node), name));
    values.emplace_back(name, value);
  });
  for (auto& [name, value] : values) {
    origins_[name] = std::string(origin);
    values_[std::move(name)] = value;
  }
}

void Parameters::declare(std::string_view name, double value) {
  if (values_.contains(name)) throw ParameterError(fmt::format("parameter '{}' is already declared", name));
  values_.emplace(std::string(name), value);
  origins_[std::string(name)] = "code";
}

void Parameters::set(std::string_view name, double value) {
  auto it = values_.find(name);
  if (it == values_.end()) throw ParameterError(fmt::format("unknown parameter '{}'", name));
  it->second = value;
  origins_[std::string(name)] = "set";
}

bool Parameters::has(std::string_view name) const { return values_.contains(name); }

double Parameters::get(std::string_view name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw ParameterError(fmt::format("unknown parameter '{}'", name));
  return it->second;
}

double Parameters::get_positive(std::string_view name) const {
  const double v = get(name);
  if (!(v > 0.0)) throw ParameterError(fmt::format("{} must be positive, is {} ({})", name, v, origin(name)));
  return v;
}

double Parameters::get_fraction(std::string_view name) const {
  const double v = get(name);
  if (!(v >= 0.0 && v <= 1.0)) {
    throw ParameterError(fmt::format("{} must be in [0, 1], is {} ({})", name, v, origin(name)));
  }
  return v;
}

std::string Parameters::origin(std::string_view name) const {
  auto it = origins_.find(name);
  return it == origins_.end() ? std::string() : it->second;
}

std::filesystem::path agent_data_dir(const std::filesystem::path& data_dir) {
  return (data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir) / "agent";
}

Parameters load_agent_parameters(int type, std::span<const std::filesystem::path> user_files,
                                 const std::filesystem::path& data_dir) {
  const auto dir = agent_data_dir(data_dir);
  const auto bases = toml_files_in(dir / "defaults");
  if (bases.empty())
    throw ParameterError(fmt::format("{}: no parameter files (*.toml) found", (dir / "defaults").string()));
  Parameters p = Parameters::load(bases);
  for (const auto& f : toml_files_in(dir / fmt::format("type{}", type))) p.overlay_file(f);
  for (const auto& f : user_files) p.overlay_file(f);
  return p;
}

}  // namespace kicklab::agent
