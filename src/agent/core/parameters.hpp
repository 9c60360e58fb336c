#pragma once
// Layered parameter files: every number a skill, filter or controller uses comes from here, so tuning (by
// hand or by an optimizer) is writing a file, never editing code (UT Austin Villa's paramfiles, without
// their flaw of unchecked keys).
//
// A file is TOML; nested tables flatten to dotted names: `[pid] kp = 0.15` is the parameter "pid.kp". The
// base files (data/agent/defaults/*.toml) declare every parameter; a later file (a robot
// type's overlay, a user's --params, an optimizer's candidate) may only change parameters the base
// declared: a key the base does not have is an error naming the file and the key, so a typo never goes
// unnoticed. Values are numbers (integers read as doubles) or booleans (1/0).
#include <filesystem>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace kicklab::agent {

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Parameters {
 public:
  Parameters() = default;
  // Base files (declaring), then overlays in order (see above). Throws ParameterError naming file, line
  // and key.
  static Parameters load(std::span<const std::filesystem::path> bases,
                         std::span<const std::filesystem::path> overlays = {});

  // Declares parameters from a base file (new keys allowed; a key declared twice is an error).
  void declare_file(const std::filesystem::path& file);
  // Overrides declared parameters from a file (unknown key: error naming the file and the key).
  void overlay_file(const std::filesystem::path& file);
  // The same from TOML text (`origin` names it in errors), for tests and optimizers.
  void declare_text(std::string_view toml, std::string_view origin);
  void overlay_text(std::string_view toml, std::string_view origin);

  void declare(std::string_view name, double value);  // throws if already declared
  void set(std::string_view name, double value);      // throws if not declared

  bool has(std::string_view name) const;
  // The value; throws ParameterError "unknown parameter 'name'" when it was never declared.
  double get(std::string_view name) const;
  // The value, checked: > 0, or within [0, 1]; a ParameterError names it, its value and its file otherwise.
  double get_positive(std::string_view name) const;
  double get_fraction(std::string_view name) const;
  // All parameters, sorted by name.
  const std::map<std::string, double, std::less<>>& all() const { return values_; }
  // Where each value came from ("data/agent/defaults.toml", "candidate.toml"), for reports.
  std::string origin(std::string_view name) const;

 private:
  void read(std::string_view toml, std::string_view origin, bool declaring);
  std::map<std::string, double, std::less<>> values_;
  std::map<std::string, std::string, std::less<>> origins_;
};

// data_dir/agent (KICKLAB_DATA_DIR/agent when data_dir is empty).
std::filesystem::path agent_data_dir(const std::filesystem::path& data_dir = {});

// The parameters an agent of robot type `type` runs with: every data/agent/defaults/*.toml declares (one
// file per concern: world.toml, joint_control.toml, getup.toml, ...; name order), then every
// data/agent/type<type>/*.toml overlays (name order; the folder may be absent), then each of `user_files`.
Parameters load_agent_parameters(int type, std::span<const std::filesystem::path> user_files = {},
                                 const std::filesystem::path& data_dir = {});

}  // namespace kicklab::agent
