// Loads robot models from data/robots/*.toml (format: the comments in data/robots/nao_type0.toml).
// Names in the file (bodies, joints, sensors) are resolved to indices here, so the simulator and the
// agent work with indices only.
#include "robot/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "robot/kinematics.hpp"
#include "robot/toml_reader.hpp"

namespace kicklab::robot {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

template <typename T, typename Key>
std::size_t index_by(const std::vector<T>& items, std::string_view name, Key key) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].*key == name) return i;
  }
  return RobotModel::npos;
}

void positive(TomlReader& r, std::string_view key, double value) {
  if (!(value > 0.0)) r.fail(key, "must be positive");
}

void read_shape(TomlReader& r, Shape& shape) {
  std::string kind;
  r.require("shape", kind);
  if (kind == "box") {
    shape.kind = ShapeKind::Box;
    r.require("size", shape.box_size);
    if ((shape.box_size.array() <= 0.0).any()) r.fail("size", "every edge must be positive");
  } else if (kind == "sphere") {
    shape.kind = ShapeKind::Sphere;
    r.require("radius", shape.radius);
    positive(r, "radius", shape.radius);
  } else if (kind == "capsule") {
    shape.kind = ShapeKind::Capsule;
    r.require("radius", shape.radius);
    positive(r, "radius", shape.radius);
    r.require("length", shape.length);
    positive(r, "length", shape.length);
  } else {
    r.fail("shape", fmt::format("must be \"box\", \"sphere\" or \"capsule\", not \"{}\"", kind));
  }
}

// A body referenced by name under `key` (a string value) of table r.
std::size_t body_ref(TomlReader& r, const RobotModel& m, std::string_view key) {
  std::string name;
  r.require(key, name);
  const std::size_t i = m.body_by_name(name);
  if (i == RobotModel::npos) r.fail(key, fmt::format("unknown body \"{}\"", name));
  return i;
}

void read_bodies(TomlReader& root, RobotModel& m, std::vector<std::vector<std::string>>& freeze_names) {
  if (!root.has("bodies")) root.fail("bodies", "missing required key");
  root.tables("bodies", [&](TomlReader& r, std::size_t) {
    BodySpec& b = m.bodies.emplace_back();
    r.require("name", b.name);
    if (std::count_if(m.bodies.begin(), m.bodies.end(), [&](const BodySpec& o) { return o.name == b.name; }) >
        1) {
      r.fail("name", fmt::format("duplicate body \"{}\"", b.name));
    }
    read_shape(r, b.shape);
    r.require("mass", b.mass);
    positive(r, "mass", b.mass);
    r.require("position", b.position);
    r.require("collider", b.has_collider);
    auto& names = freeze_names.emplace_back();
    r.strings("freeze", [&](const std::string& s, std::size_t) { names.push_back(s); });
  });
  if (m.bodies.empty()) root.fail("bodies", "must list at least the torso");
}

void read_joints(TomlReader& root, RobotModel& m) {
  if (!root.has("joints")) root.fail("joints", "missing required key");
  root.tables("joints", [&](TomlReader& r, std::size_t) {
    JointSpec& j = m.joints.emplace_back();
    r.require("perceptor", j.perceptor);
    r.require("effector", j.effector);
    if (m.joint_by_perceptor(j.perceptor) != m.joints.size() - 1) {
      r.fail("perceptor", fmt::format("duplicate joint perceptor \"{}\"", j.perceptor));
    }
    if (m.joint_by_effector(j.effector) != m.joints.size() - 1) {
      r.fail("effector", fmt::format("duplicate joint effector \"{}\"", j.effector));
    }
    j.child = body_ref(r, m, "child");
    j.parent = body_ref(r, m, "parent");
    if (j.child == j.parent) r.fail("parent", "must differ from child");
    r.require("anchor", j.anchor);
    r.require("axis", j.axis);
    const double norm = j.axis.norm();
    if (norm < 1e-9) r.fail("axis", "must not be zero");
    j.axis /= norm;
    double min_deg = 0.0;
    double max_deg = 0.0;
    r.require("min_deg", min_deg);
    r.require("max_deg", max_deg);
    if (min_deg > max_deg) r.fail("max_deg", "must not be below min_deg");
    j.min_angle = min_deg * kDegToRad;
    j.max_angle = max_deg * kDegToRad;
    r.require("max_speed", j.max_speed);
    positive(r, "max_speed", j.max_speed);
    r.require("max_force", j.max_force);
    positive(r, "max_force", j.max_force);
  });
  // Every body but the torso hangs from exactly one joint: the model is a tree rooted at bodies[0].
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const auto n =
        std::count_if(m.joints.begin(), m.joints.end(), [&](const JointSpec& j) { return j.child == b; });
    if (n != 1) {
      root.fail("joints", fmt::format("body \"{}\" must be the child of exactly one joint, is of {}",
                                      m.bodies[b].name, n));
    }
  }
  if (std::any_of(m.joints.begin(), m.joints.end(), [](const JointSpec& j) { return j.child == 0; })) {
    root.fail("joints", "the torso (bodies[0]) cannot be a joint's child");
  }
  try {
    kinematic_order(m);  // every body reachable from the torso: no loops, no detached parts
  } catch (const std::invalid_argument&) {
    root.fail("joints", "the joints do not connect every body to the torso (a loop?)");
  }
}

void read_message_order(TomlReader& root, RobotModel& m) {
  if (!root.has("message_order")) root.fail("message_order", "missing required key");
  std::set<std::string> seen;
  root.strings("message_order", [&](const std::string& entry, std::size_t i) {
    if (!seen.insert(entry).second)
      root.fail("message_order", i, fmt::format("\"{}\" is listed twice", entry));
    PerceptorSlot slot;
    if (entry == "See") {
      slot.kind = PerceptorSlot::Kind::Vision;
    } else if (entry.rfind("HJ ", 0) == 0) {
      slot.kind = PerceptorSlot::Kind::Joint;
      slot.index = m.joint_by_perceptor(entry.substr(3));
      if (slot.index == RobotModel::npos)
        root.fail("message_order", i, fmt::format("unknown joint in \"{}\"", entry));
    } else if (entry.rfind("FRP ", 0) == 0) {
      slot.kind = PerceptorSlot::Kind::Force;
      slot.index = m.force_sensor_by_name(entry.substr(4));
      if (slot.index == RobotModel::npos) {
        root.fail("message_order", i, fmt::format("unknown force sensor in \"{}\"", entry));
      }
    } else {
      root.fail("message_order", i,
                fmt::format("\"{}\" is not \"See\", \"HJ <name>\" or \"FRP <name>\"", entry));
    }
    m.message_order.push_back(slot);
  });
  // Each perceptor must have its place, or the server would silently leave it out.
  const auto count = [&](PerceptorSlot::Kind kind) {
    return std::count_if(m.message_order.begin(), m.message_order.end(),
                         [&](const PerceptorSlot& s) { return s.kind == kind; });
  };
  if (static_cast<std::size_t>(count(PerceptorSlot::Kind::Joint)) != m.joints.size() ||
      static_cast<std::size_t>(count(PerceptorSlot::Kind::Force)) != m.force_sensors.size() ||
      count(PerceptorSlot::Kind::Vision) != 1) {
    root.fail("message_order", "must list every joint (HJ), every force sensor (FRP) and See exactly once");
  }
}

}  // namespace

std::size_t RobotModel::joint_by_perceptor(std::string_view name) const {
  return index_by(joints, name, &JointSpec::perceptor);
}
std::size_t RobotModel::joint_by_effector(std::string_view name) const {
  return index_by(joints, name, &JointSpec::effector);
}
std::size_t RobotModel::body_by_name(std::string_view name) const {
  return index_by(bodies, name, &BodySpec::name);
}
std::size_t RobotModel::force_sensor_by_name(std::string_view name) const {
  return index_by(force_sensors, name, &ForceSensorSpec::name);
}

double RobotModel::total_mass() const {
  double sum = 0.0;
  for (const BodySpec& b : bodies) sum += b.mass;
  return sum;
}

RobotModel load_robot_model(const std::filesystem::path& file) {
  RobotModel m;
  try {
    const toml::table table = parse_toml_file(file);
    TomlReader root(table, file.string());
    root.require("type", m.type);
    root.require("name", m.name);
    std::vector<std::vector<std::string>> freeze_names;
    read_bodies(root, m, freeze_names);
    read_joints(root, m);
    for (std::size_t b = 0; b < m.bodies.size(); ++b) {
      for (const std::string& effector : freeze_names[b]) {
        const std::size_t j = m.joint_by_effector(effector);
        if (j == RobotModel::npos) {
          throw TomlError(fmt::format("{}: key 'bodies[{}].freeze': unknown joint effector \"{}\"",
                                      file.string(), b, effector));
        }
        m.bodies[b].freeze_joints.push_back(j);
      }
    }
    root.tables("force_sensors", [&](TomlReader& r, std::size_t) {
      ForceSensorSpec& s = m.force_sensors.emplace_back();
      r.require("name", s.name);
      if (m.force_sensor_by_name(s.name) != m.force_sensors.size() - 1) {
        r.fail("name", fmt::format("duplicate force sensor \"{}\"", s.name));
      }
      s.body = body_ref(r, m, "body");
    });
    read_message_order(root, m);
    root.strings("visible_parts", [&](const std::string& name, std::size_t i) {
      const std::size_t b = m.body_by_name(name);
      if (b == RobotModel::npos) root.fail("visible_parts", i, fmt::format("unknown body \"{}\"", name));
      m.visible_parts.push_back(VisiblePart{name, b});
    });
    m.camera_body = body_ref(root, m, "camera_body");
    root.table("hinge", [&](TomlReader& r) {
      r.get("cfm", m.hinge.cfm);
      r.get("stop_cfm", m.hinge.stop_cfm);
      r.get("stop_erp", m.hinge.stop_erp);
      r.get("fudge_factor", m.hinge.fudge_factor);
      r.get("bounce", m.hinge.bounce);
    });
    if (root.has("no_self_collision")) {
      // An array of [body, body] name pairs; read by hand because TomlReader has no nested-array helper.
      const toml::array* pairs = root.node("no_self_collision")->as_array();
      if (pairs == nullptr) root.fail("no_self_collision", "must be an array of [body, body] pairs");
      for (std::size_t i = 0; i < pairs->size(); ++i) {
        const toml::array* pair = (*pairs)[i].as_array();
        if (pair == nullptr || pair->size() != 2)
          root.fail("no_self_collision", i, "must be a [body, body] pair");
        std::array<std::size_t, 2> ids{};
        for (std::size_t k = 0; k < 2; ++k) {
          const auto name = (*pair)[k].value_exact<std::string>();
          if (!name) root.fail("no_self_collision", i, "body names must be strings");
          ids[k] = m.body_by_name(*name);
          if (ids[k] == RobotModel::npos)
            root.fail("no_self_collision", i, fmt::format("unknown body \"{}\"", *name));
        }
        m.no_self_collision.push_back(ids);
      }
    }
    root.get("linear_drag", m.linear_drag);
    root.get("angular_drag", m.angular_drag);
    root.finish();
  } catch (const TomlError& e) {
    throw ModelError(e.what());
  }
  return m;
}

RobotModel load_nao(int type, const std::filesystem::path& data_dir) {
  if (type < 0 || type > 4) throw ModelError(fmt::format("Nao type {} does not exist (0..4)", type));
  const std::filesystem::path dir = data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir;
  const std::filesystem::path file = dir / "robots" / fmt::format("nao_type{}.toml", type);
  RobotModel m = load_robot_model(file);
  if (m.type != type) {
    throw ModelError(
        fmt::format("{}: key 'type': is {}, but the file is loaded as type {}", file.string(), m.type, type));
  }
  return m;
}

}  // namespace kicklab::robot
