#include "robot/toml_reader.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <limits>

namespace kicklab::robot {

toml::table parse_toml_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw TomlError(fmt::format("{}: cannot open file", file.string()));
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw TomlError(fmt::format("{}:{}:{}: TOML syntax error: {}", file.string(), where.line, where.column,
                                e.description()));
  }
}

TomlReader::TomlReader(const toml::table& table, std::string file, std::string path)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {}

bool TomlReader::has(std::string_view key) const { return table_.contains(key); }

std::string TomlReader::child_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const toml::node* TomlReader::find(std::string_view key) {
  const toml::node* node = table_.get(key);
  if (node != nullptr) read_.emplace(key);
  return node;
}

std::string TomlReader::message(const std::string& path, std::string_view what,
                                const toml::node* node) const {
  if (node != nullptr && node->source().begin.line > 0) {
    return fmt::format("{}:{}: key '{}': {}", file_, node->source().begin.line, path, what);
  }
  return fmt::format("{}: key '{}': {}", file_, path, what);
}

void TomlReader::fail(std::string_view key, std::string_view what) const {
  throw TomlError(message(child_path(key), what, table_.get(key)));
}

void TomlReader::fail(std::string_view key, std::size_t index, std::string_view what) const {
  const toml::node* node = table_.get(key);
  const toml::node* element = nullptr;
  if (node != nullptr && node->as_array() != nullptr && index < node->as_array()->size()) {
    element = node->as_array()->get(index);
  }
  throw TomlError(message(child_path(key) + "[" + std::to_string(index) + "]", what, element));
}

void TomlReader::get(std::string_view key, double& out) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  if (const auto d = node->value_exact<double>()) {
    out = *d;
  } else if (const auto i = node->value_exact<std::int64_t>()) {
    out = static_cast<double>(*i);
  } else {
    fail(key, "must be a number");
  }
}

void TomlReader::get(std::string_view key, int& out) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const auto i = node->value_exact<std::int64_t>();
  if (!i) fail(key, "must be an integer");
  if (*i < std::numeric_limits<int>::min() || *i > std::numeric_limits<int>::max()) fail(key, "out of range");
  out = static_cast<int>(*i);
}

void TomlReader::get(std::string_view key, bool& out) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const auto b = node->value_exact<bool>();
  if (!b) fail(key, "must be true or false");
  out = *b;
}

void TomlReader::get(std::string_view key, std::string& out) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const auto s = node->value_exact<std::string>();
  if (!s) fail(key, "must be a string");
  out = *s;
}

void TomlReader::get(std::string_view key, Eigen::Vector3d& out) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  const toml::array* array = node->as_array();
  if (array == nullptr || array->size() != 3) fail(key, "must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = (*array)[i];
    if (const auto d = e.value_exact<double>()) {
      v[static_cast<Eigen::Index>(i)] = *d;
    } else if (const auto n = e.value_exact<std::int64_t>()) {
      v[static_cast<Eigen::Index>(i)] = static_cast<double>(*n);
    } else {
      fail(key, "must be an array of 3 numbers");
    }
  }
  out = v;
}

void TomlReader::finish() const {
  for (const auto& [key, node] : table_) {
    if (read_.find(key.str()) == read_.end()) {
      throw TomlError(message(child_path(key.str()), "unknown key", &node));
    }
  }
}

}  // namespace kicklab::robot
