#include "agent/motion/walk/walk_params.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "robot/toml_reader.hpp"

namespace kicklab::agent::walk {
namespace {

// Files use the release's units: lengths in mm, converted to m here.
constexpr double kMillimetre = 0.001;

struct Key {
  std::string_view name;
  double WalkParams::*field;
  double to_si;  // file value * to_si = SI value
};

constexpr double kUnit = 1.0;

const std::array<Key, 37> kKeys = {{
    {"max_step_size_angle", &WalkParams::max_step_size_angle, kUnit},
    {"max_step_size_x", &WalkParams::max_step_size_x, kMillimetre},
    {"max_step_size_y", &WalkParams::max_step_size_y, kMillimetre},
    {"shift_amount", &WalkParams::shift_amount, kMillimetre},
    {"walk_height", &WalkParams::walk_height, kMillimetre},
    {"step_height", &WalkParams::step_height, kMillimetre},
    {"fraction_still", &WalkParams::fraction_still, kUnit},
    {"fraction_on_ground", &WalkParams::fraction_on_ground, kUnit},
    {"fraction_moving", &WalkParams::fraction_moving, kUnit},
    {"fraction_in_air", &WalkParams::fraction_in_air, kUnit},
    {"phase_length", &WalkParams::phase_length, kUnit},
    {"default_com_pos_x", &WalkParams::default_com_pos_x, kMillimetre},
    {"pid_step_size_x", &WalkParams::pid_step_size_x, kUnit},
    {"pid_step_size_y", &WalkParams::pid_step_size_y, kUnit},
    {"pid_step_size_rot", &WalkParams::pid_step_size_rot, kUnit},
    {"max_normal_com_error", &WalkParams::max_normal_com_error, kMillimetre},
    {"max_acceptable_com_error", &WalkParams::max_acceptable_com_error, kMillimetre},
    {"fwd_offset", &WalkParams::fwd_offset, kMillimetre},
    {"fwd_offset_factor", &WalkParams::fwd_offset_factor, kUnit},
    {"swing_ankle_offset", &WalkParams::swing_ankle_offset, kUnit},
    {"pid_tilt", &WalkParams::pid_tilt, kUnit},
    {"pid_roll", &WalkParams::pid_roll, kUnit},
    {"pid_com_x", &WalkParams::pid_com_x, kUnit},
    {"pid_com_y", &WalkParams::pid_com_y, kUnit},
    {"pid_com_z", &WalkParams::pid_com_z, kUnit},
    {"pid_arm_x", &WalkParams::pid_arm_x, kUnit},
    {"pid_arm_y", &WalkParams::pid_arm_y, kUnit},
    {"balance_hip_pitch", &WalkParams::balance_hip_pitch, kUnit},
    {"balance_knee_pitch", &WalkParams::balance_knee_pitch, kUnit},
    {"balance_hip_roll", &WalkParams::balance_hip_roll, kUnit},
    {"balance_ankle_roll", &WalkParams::balance_ankle_roll, kUnit},
    {"foot_separation", &WalkParams::foot_separation, kMillimetre},
    {"joint_scale", &WalkParams::joint_scale, kUnit},
    {"joint_feedforward", &WalkParams::joint_feedforward, kUnit},
    {"torso_pitch", &WalkParams::torso_pitch, kUnit},
    {"swing_shape", &WalkParams::swing_shape, kUnit},
    {"stop_step_fraction", &WalkParams::stop_step_fraction, kUnit},
}};

[[noreturn]] void fail(const std::string& origin, std::string_view key, std::string_view what) {
  throw WalkParamsError(origin + ": " + std::string(key) + ": " + std::string(what));
}

}  // namespace

void validate_walk_params(const WalkParams& p, const std::string& origin) {
  if (!(p.walk_height > 0.0)) fail(origin, "walk_height", "must be > 0 (the pendulum's k = sqrt(g / h))");
  if (!(p.phase_length > 0.0)) fail(origin, "phase_length", "must be > 0 (the phase advances by dt / it)");
  if (!(p.fraction_moving > 0.0)) fail(origin, "fraction_moving", "must be > 0 (the swing divides by it)");
  if (!(p.fraction_in_air > 0.0)) fail(origin, "fraction_in_air", "must be > 0 (the lift divides by it)");
  if (!(p.stop_step_fraction > 0.0)) {
    fail(origin, "stop_step_fraction", "must be > 0 (decayed steps never reach 0: the walk would not stop)");
  }
  if (!(p.joint_scale > 0.0)) fail(origin, "joint_scale", "must be > 0 (it scales the joints' gains)");
  if (p.max_acceptable_com_error == p.max_normal_com_error) {
    fail(origin, "max_acceptable_com_error", "must differ from max_normal_com_error (slow-down divides by it)");
  }
}

WalkParams load_walk_params(const std::vector<std::filesystem::path>& files) { return load_walk_params(files, {}); }

WalkParams load_walk_params(const std::vector<std::filesystem::path>& files, const std::vector<WalkTextLayer>& texts) {
  if (files.empty()) throw WalkParamsError("load_walk_params: no parameter file given");
  std::array<std::optional<double>, kKeys.size()> values;
  std::string origin;
  const auto layer = [&](const toml::table& table, const std::string& name) {
    if (!origin.empty()) origin += " + ";
    origin += name;
    try {
      robot::TomlReader reader(table, name);
      for (std::size_t i = 0; i < kKeys.size(); ++i) {
        if (!reader.has(kKeys[i].name)) continue;
        double value = 0.0;
        reader.get(kKeys[i].name, value);
        values[i] = value * kKeys[i].to_si;
      }
      reader.finish();  // an unknown key (a typo) is an error naming the file and the key
    } catch (const robot::TomlError& error) {
      throw WalkParamsError(error.what());
    }
  };
  for (const auto& file : files) {
    toml::table table;
    try {
      table = robot::parse_toml_file(file);
    } catch (const robot::TomlError& error) {
      throw WalkParamsError(error.what());
    }
    layer(table, file.string());
  }
  for (const WalkTextLayer& text : texts) {
    toml::table table;
    try {
      table = toml::parse(text.text, text.origin);
    } catch (const toml::parse_error& e) {
      throw WalkParamsError(text.origin + ":" + std::to_string(e.source().begin.line) + ": " +
                            std::string(e.description()));
    }
    layer(table, text.origin);
  }
  WalkParams params;
  for (std::size_t i = 0; i < kKeys.size(); ++i) {
    if (!values[i]) fail(origin, kKeys[i].name, "missing (no file names it)");
    params.*kKeys[i].field = *values[i];
  }
  validate_walk_params(params, origin);
  return params;
}

WalkParams blend_walk_params(const WalkParams& a, const WalkParams& b, double w) {
  WalkParams out;
  for (const Key& key : kKeys) out.*key.field = (1.0 - w) * (a.*key.field) + w * (b.*key.field);
  return out;
}

std::filesystem::path walk_params_file(const std::string& name) {
  return std::filesystem::path(KICKLAB_DATA_DIR) / "params" / "walk" / (name + ".toml");
}

}  // namespace kicklab::agent::walk
