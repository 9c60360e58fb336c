#pragma once
// Strict reading of TOML data files (robot models, simulator spec): every key a loader does not ask for is
// an error, and so is a value of the wrong type. Each error names the file, the key path
// ("field.flags[2].position") and, where toml++ knows it, the line. Shared by robot/ and sim/ so both
// report errors the same way.
#include <toml++/toml.h>

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace kicklab::robot {

// Thrown by TomlReader; loaders rethrow it as their own error type (ModelError, sim::SpecError).
class TomlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses a file; a syntax error names the file, line and column.
toml::table parse_toml_file(const std::filesystem::path& file);

// A view of one TOML table that records which keys were read. finish() (called by the owner, and by
// table()/tables() for nested ones) throws on the first key nobody read.
// get() leaves `out` untouched when the key is absent (the caller's default stays); require() throws.
class TomlReader {
 public:
  TomlReader(const toml::table& table, std::string file, std::string path = {});

  bool has(std::string_view key) const;

  void get(std::string_view key, double& out);  // accepts integers too (30 reads as 30.0)
  void get(std::string_view key, int& out);
  void get(std::string_view key, bool& out);
  void get(std::string_view key, std::string& out);
  void get(std::string_view key, Eigen::Vector3d& out);  // an array of 3 numbers

  template <typename T>
  void require(std::string_view key, T& out) {
    if (!has(key)) fail(key, "missing required key");
    get(key, out);
  }

  // Calls f(TomlReader&) on the sub-table `key` if present, then checks it for unknown keys.
  template <typename F>
  void table(std::string_view key, F&& f) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    const toml::table* sub = node->as_table();
    if (sub == nullptr) fail(key, "must be a table");
    TomlReader reader(*sub, file_, child_path(key));
    f(reader);
    reader.finish();
  }

  // Calls f(TomlReader&, index) for each table of the array of tables `key` ([[key]]), if present.
  template <typename F>
  void tables(std::string_view key, F&& f) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    const toml::array* array = node->as_array();
    if (array == nullptr) fail(key, "must be an array of tables");
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::table* sub = (*array)[i].as_table();
      const std::string path = child_path(key) + "[" + std::to_string(i) + "]";
      if (sub == nullptr) throw TomlError(message(path, "must be a table", &(*array)[i]));
      TomlReader reader(*sub, file_, path);
      f(reader, i);
      reader.finish();
    }
  }

  // Calls f(string, index) for each element of an array of strings `key`, if present.
  template <typename F>
  void strings(std::string_view key, F&& f) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    const toml::array* array = node->as_array();
    if (array == nullptr) fail(key, "must be an array of strings");
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto value = (*array)[i].value_exact<std::string>();
      const std::string path = child_path(key) + "[" + std::to_string(i) + "]";
      if (!value) throw TomlError(message(path, "must be a string", &(*array)[i]));
      f(*value, i);
    }
  }

  // The raw node of `key` (nullptr if absent), marked as read: for shapes the helpers above do not cover.
  const toml::node* node(std::string_view key) { return find(key); }

  // Throws naming the first key that was never read.
  void finish() const;

  // An error about `key` of this table (e.g. a value out of range, an unknown body name).
  [[noreturn]] void fail(std::string_view key, std::string_view what) const;
  // Same, for an element of an array (`key[index]`).
  [[noreturn]] void fail(std::string_view key, std::size_t index, std::string_view what) const;

  const std::string& file() const { return file_; }
  std::string child_path(std::string_view key) const;

 private:
  const toml::node* find(std::string_view key);  // marks the key as read
  std::string message(const std::string& path, std::string_view what, const toml::node* node) const;

  const toml::table& table_;
  std::string file_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
};

}  // namespace kicklab::robot
