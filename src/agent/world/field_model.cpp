#include "agent/world/field_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "robot/toml_reader.hpp"

namespace kicklab::agent {

const FieldLandmark* FieldModel::landmark(std::string_view name) const {
  for (const FieldLandmark& l : landmarks) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

namespace {

constexpr int kCircleChords = 10;  // rcssserver3d draws the centre circle as 10 chords

void derive(FieldModel& f) {
  const double hx = f.length / 2.0, hy = f.width / 2.0, gy = f.goal_width / 2.0;
  f.landmarks = {{"F1L", {-hx, hy, 0.0}},         {"F2L", {-hx, -hy, 0.0}},
                 {"F1R", {hx, hy, 0.0}},          {"F2R", {hx, -hy, 0.0}},
                 {"G1L", {-hx, gy, f.goal_height}}, {"G2L", {-hx, -gy, f.goal_height}},
                 {"G1R", {hx, gy, f.goal_height}},  {"G2R", {hx, -gy, f.goal_height}}};
  using V = Eigen::Vector2d;
  f.lines = {{V(0, -hy), V(0, hy)},   {V(hx, -hy), V(hx, hy)},   {V(-hx, -hy), V(-hx, hy)},
             {V(hx, hy), V(-hx, hy)}, {V(hx, -hy), V(-hx, -hy)}};
  const double px = hx - f.penalty_length, py = f.penalty_width / 2.0;
  for (const double sx : {1.0, -1.0}) {
    f.lines.push_back({V(sx * px, py), V(sx * px, -py)});
    f.lines.push_back({V(sx * px, py), V(sx * hx, py)});
    f.lines.push_back({V(sx * px, -py), V(sx * hx, -py)});
  }
  for (int i = 0; i < kCircleChords; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / kCircleChords;
    const double a1 = 2.0 * std::numbers::pi * (i + 1) / kCircleChords;
    f.lines.push_back({f.center_radius * V(std::cos(a0), std::sin(a0)),
                       f.center_radius * V(std::cos(a1), std::sin(a1))});
  }
}

}  // namespace

FieldModel load_field_model(const std::filesystem::path& file) {
  FieldModel f;
  try {
    const toml::table table = robot::parse_toml_file(file);
    robot::TomlReader r(table, file.string());
    r.table("field", [&](robot::TomlReader& t) {
      t.require("length", f.length);
      t.require("width", f.width);
      t.require("goal_width", f.goal_width);
      t.require("goal_height", f.goal_height);
      t.require("penalty_length", f.penalty_length);
      t.require("penalty_width", f.penalty_width);
      t.require("center_radius", f.center_radius);
      t.require("ball_radius", f.ball_radius);
      for (const auto& [key, value] : std::initializer_list<std::pair<const char*, double>>{
               {"length", f.length}, {"width", f.width}, {"goal_width", f.goal_width},
               {"penalty_length", f.penalty_length}, {"penalty_width", f.penalty_width},
               {"center_radius", f.center_radius}, {"ball_radius", f.ball_radius}}) {
        if (!(value > 0.0)) t.fail(key, "must be positive");
      }
    });
    if (!r.has("field")) r.fail("field", "missing required table");
    r.finish();
  } catch (const robot::TomlError& e) {
    throw std::runtime_error(e.what());
  }
  derive(f);
  return f;
}

FieldModel load_default_field_model(const std::filesystem::path& data_dir) {
  const std::filesystem::path dir = data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir;
  return load_field_model(dir / "agent" / "field.toml");
}

}  // namespace kicklab::agent
