// Loads data/sim/rcssserver3d.toml into SimSpec. Missing keys keep the base's values (see spec.hpp), so
// the struct defaults and the data file must agree; tests/sim/spec_test.cpp checks the file against the
// reference numbers.
#include "sim/spec.hpp"

#include <fmt/format.h>

#include "robot/toml_reader.hpp"

namespace kicklab::sim {
namespace {

using robot::TomlReader;

void read_surface(TomlReader& r, ContactSurface& s) {
  r.get("bounce_enabled", s.bounce_enabled);
  r.get("bounce", s.bounce);
  r.get("bounce_vel", s.bounce_vel);
  r.get("soft_erp_enabled", s.soft_erp_enabled);
  r.get("soft_erp", s.soft_erp);
  r.get("soft_cfm_enabled", s.soft_cfm_enabled);
  r.get("soft_cfm", s.soft_cfm);
  r.get("slip_enabled", s.slip_enabled);
  r.get("slip", s.slip);
}

void read_physics(TomlReader& r, PhysicsSpec& p) {
  r.get("cycle", p.cycle);
  if (p.cycle <= 0.0) r.fail("cycle", "must be positive");
  r.get("gravity", p.gravity);
  r.get("world_cfm", p.world_cfm);
  r.get("world_erp", p.world_erp);
  r.get("contact_surface_layer", p.contact_surface_layer);
  r.get("auto_disable", p.auto_disable);
  r.get("max_contacts", p.max_contacts);
  if (p.max_contacts < 1) r.fail("max_contacts", "must be at least 1");
  if (r.has("mode")) {
    std::string mode;
    r.get("mode", mode);
    if (mode == "exact") {
      p.mode = PhysicsMode::Exact;
    } else if (mode == "fast") {
      p.mode = PhysicsMode::Fast;
    } else {
      r.fail("mode", fmt::format("must be \"exact\" or \"fast\", not \"{}\"", mode));
    }
  }
  r.get("fast_iterations", p.fast_iterations);
  if (p.fast_iterations < 1) r.fail("fast_iterations", "must be at least 1");
  r.get("fast_substeps", p.fast_substeps);
  if (p.fast_substeps < 1) r.fail("fast_substeps", "must be at least 1");
  r.get("fast_unbounded_motors", p.fast_unbounded_motors);
}

void read_ball(TomlReader& r, BallSpec& b) {
  r.get("radius", b.radius);
  if (b.radius <= 0.0) r.fail("radius", "must be positive");
  r.get("mass", b.mass);
  if (b.mass <= 0.0) r.fail("mass", "must be positive");
  r.get("linear_drag", b.linear_drag);
  r.get("angular_drag", b.angular_drag);
  r.table("surface", [&](TomlReader& s) { read_surface(s, b.surface); });
}

void read_box(TomlReader& r, BoxSpec& box) {
  r.require("name", box.name);
  r.require("size", box.size);
  if ((box.size.array() <= 0.0).any()) r.fail("size", "every edge must be positive");
  r.require("position", box.position);
}

void read_boxes(TomlReader& r, std::string_view key, std::vector<BoxSpec>& boxes) {
  if (!r.has(key)) return;
  boxes.clear();
  r.tables(key, [&](TomlReader& t, std::size_t) { read_box(t, boxes.emplace_back()); });
}

void read_field(TomlReader& r, FieldSpec& f) {
  r.get("length", f.length);
  r.get("width", f.width);
  r.get("height", f.height);
  r.get("goal_width", f.goal_width);
  r.get("goal_depth", f.goal_depth);
  r.get("goal_height", f.goal_height);
  r.get("penalty_length", f.penalty_length);
  r.get("penalty_width", f.penalty_width);
  r.get("free_kick_distance", f.free_kick_distance);
  r.get("border_size", f.border_size);
  r.table("ground", [&](TomlReader& s) { read_surface(s, f.ground); });
  r.table("obstacles", [&](TomlReader& s) { read_surface(s, f.obstacles); });
  if (r.has("flags")) {
    f.flags.clear();
    r.tables("flags", [&](TomlReader& t, std::size_t) {
      NamedPoint& p = f.flags.emplace_back();
      t.require("name", p.name);
      t.require("position", p.position);
    });
  }
  if (r.has("lines")) {
    f.lines.clear();
    r.tables("lines", [&](TomlReader& t, std::size_t) {
      LineSegment& l = f.lines.emplace_back();
      t.require("a", l.a);
      t.require("b", l.b);
    });
  }
  r.table("goal", [&](TomlReader& g) {
    g.get("centre_x", f.goal.centre_x);
    g.get("centre_z", f.goal.centre_z);
    read_boxes(g, "colliders", f.goal.colliders);
    g.table("detector", [&](TomlReader& d) { read_box(d, f.goal.detector); });
  });
  read_boxes(r, "walls", f.walls);
}

void read_vision(TomlReader& r, VisionSpec& v) {
  r.get("interval", v.interval);
  if (v.interval < 1) r.fail("interval", "must be at least 1");
  r.get("horizontal_cone_deg", v.horizontal_cone_deg);
  r.get("vertical_cone_deg", v.vertical_cone_deg);
  r.get("noise", v.noise);
  r.get("sigma_dist_percent", v.sigma_dist_percent);
  r.get("sigma_theta_deg", v.sigma_theta_deg);
  r.get("sigma_phi_deg", v.sigma_phi_deg);
  r.get("calibration_error", v.calibration_error);
  r.get("min_distance", v.min_distance);
}

void read_agents(TomlReader& r, AgentRulesSpec& a) {
  r.get("agent_radius", a.agent_radius);
  r.get("beam_noise_xy", a.beam_noise_xy);
  r.get("beam_noise_angle_deg", a.beam_noise_angle_deg);
  r.get("max_say_length", a.max_say_length);
  r.get("audio_cut_distance", a.audio_cut_distance);
}

}  // namespace

SimSpec load_sim_spec(const std::filesystem::path& file, const SimSpec& base) {
  SimSpec spec = base;
  try {
    const toml::table root = robot::parse_toml_file(file);
    TomlReader r(root, file.string());
    r.table("physics", [&](TomlReader& t) { read_physics(t, spec.physics); });
    r.table("robot_surface", [&](TomlReader& t) { read_surface(t, spec.robot_surface); });
    r.table("ball", [&](TomlReader& t) { read_ball(t, spec.ball); });
    r.table("field", [&](TomlReader& t) { read_field(t, spec.field); });
    r.table("vision", [&](TomlReader& t) { read_vision(t, spec.vision); });
    r.table("agents", [&](TomlReader& t) { read_agents(t, spec.agents); });
    r.finish();
  } catch (const robot::TomlError& e) {
    throw SpecError(e.what());
  }
  return spec;
}

SimSpec load_sim_spec(const std::filesystem::path& file) { return load_sim_spec(file, SimSpec{}); }

SimSpec default_sim_spec() {
  return load_sim_spec(std::filesystem::path(KICKLAB_DATA_DIR) / "sim" / "rcssserver3d.toml");
}

}  // namespace kicklab::sim
