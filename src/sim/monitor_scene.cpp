#include "sim/monitor_scene.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "robot/toml_reader.hpp"
#include "sim/world.hpp"

namespace kicklab::sim {
namespace {

using protocol::MonitorMatrix;
using protocol::MonitorMesh;
using protocol::MonitorSceneNode;
using robot::TomlReader;

// An array of exactly N numbers (integers accepted).
template <std::size_t N>
std::array<double, N> numbers(TomlReader& r, std::string_view key) {
  const toml::node* node = r.node(key);
  if (node == nullptr) r.fail(key, "missing required key");
  const toml::array* a = node->as_array();
  if (a == nullptr || a->size() != N) r.fail(key, fmt::format("must be an array of {} numbers", N));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    const toml::node& e = (*a)[i];
    if (const auto d = e.value_exact<double>()) {
      out[i] = *d;
    } else if (const auto n = e.value_exact<std::int64_t>()) {
      out[i] = static_cast<double>(*n);
    } else {
      r.fail(key, i, "must be a number");
    }
  }
  return out;
}

std::vector<std::string> strings(TomlReader& r, std::string_view key) {
  std::vector<std::string> out;
  if (!r.has(key)) r.fail(key, "missing required key");
  r.strings(key, [&](const std::string& s, std::size_t) { out.push_back(s); });
  return out;
}

void read_mesh(TomlReader& r, const std::string& kind, MonitorMesh& m) {
  if (kind == "SMN") {
    m.single_material = true;
  } else if (kind != "StaticMesh") {
    r.fail("kind", fmt::format("must be \"TRF\", \"Light\", \"StaticMesh\" or \"SMN\", not \"{}\"", kind));
  }
  r.get("visible", m.visible);
  r.get("transparent", m.transparent);
  m.load = strings(r, "load");
  if (m.load.empty()) r.fail("load", "must name what to load");
  const auto s = numbers<3>(r, "scale");
  m.scale = Eigen::Vector3d(s[0], s[1], s[2]);
  m.materials = strings(r, "materials");
  if (m.single_material && m.materials.size() != 1) r.fail("materials", "an SMN has exactly one material");
}

void read_field(const std::filesystem::path& file, MonitorSceneData& d) {
  toml::table table;
  try {
    table = robot::parse_toml_file(file);
  } catch (const robot::TomlError& e) {
    throw MonitorDataError(e.what());
  }
  try {
    TomlReader r(table, file.string());
    d.play_modes = strings(r, "play_modes");
    r.tables("parameter", [&](TomlReader& p, std::size_t) {
      std::string name;
      double value = 0.0;
      p.require("name", name);
      p.require("value", value);
      d.parameters.emplace_back(name, value);
    });
    // Pre-order list with depths -> tree. stack[k] = the node being filled at depth k.
    std::vector<MonitorSceneNode*> stack;
    bool ball_found = false;
    r.tables("node", [&](TomlReader& n, std::size_t index) {
      int depth = 0;
      std::string kind;
      n.require("depth", depth);
      n.require("kind", kind);
      if (depth < 0 || static_cast<std::size_t>(depth) > stack.size())
        n.fail("depth", fmt::format("{} does not follow the previous node (node {})", depth, index));
      stack.resize(static_cast<std::size_t>(depth));
      if (depth > 0 && stack.back()->kind != MonitorSceneNode::Kind::Transform)
        n.fail("depth", "only a TRF can have children");
      std::vector<MonitorSceneNode>& siblings = depth == 0 ? d.field : stack.back()->children;
      MonitorSceneNode& node = siblings.emplace_back();
      if (kind == "TRF") {
        node.kind = MonitorSceneNode::Kind::Transform;
        node.matrix = numbers<16>(n, "matrix");
        if (n.has("role")) {
          std::string role;
          n.get("role", role);
          if (role != "ball") n.fail("role", fmt::format("unknown role \"{}\" (only \"ball\")", role));
          if (depth != 0) n.fail("role", "the ball's TRF must be at the top level");
          if (ball_found) n.fail("role", "a second ball");
          d.ball = d.field.size() - 1;
          ball_found = true;
        }
      } else if (kind == "Light") {
        node.kind = MonitorSceneNode::Kind::Light;
        node.light.diffuse = numbers<4>(n, "diffuse");
        node.light.ambient = numbers<4>(n, "ambient");
        node.light.specular = numbers<4>(n, "specular");
      } else {
        node.kind = MonitorSceneNode::Kind::Mesh;
        read_mesh(n, kind, node.mesh);
      }
      stack.push_back(&node);
    });
    if (!ball_found) r.fail("node", "no TRF with role = \"ball\"");
    r.finish();
  } catch (const robot::TomlError& e) {
    throw MonitorDataError(e.what());
  }
}

void read_robot(const std::filesystem::path& file, MonitorSceneData& d) {
  toml::table table;
  try {
    table = robot::parse_toml_file(file);
  } catch (const robot::TomlError& e) {
    throw MonitorDataError(e.what());
  }
  try {
    TomlReader r(table, file.string());
    r.tables("body", [&](TomlReader& b, std::size_t) {
      MonitorBodyVisuals& body = d.robot.emplace_back();
      b.require("name", body.body);
      if (const toml::node* t = b.node("types")) {
        const toml::array* a = t->as_array();
        if (a == nullptr) b.fail("types", "must be an array of robot types");
        for (std::size_t i = 0; i < a->size(); ++i) {
          const auto v = (*a)[i].value_exact<std::int64_t>();
          if (!v || *v < 0) b.fail("types", i, "must be a robot type (0, 1, ...)");
          body.types.push_back(static_cast<int>(*v));
        }
      }
      b.tables("visual", [&](TomlReader& v, std::size_t) {
        MonitorVisual& vis = body.visuals.emplace_back();
        if (v.has("matrix")) vis.transform = numbers<16>(v, "matrix");
        std::string kind;
        v.require("kind", kind);
        read_mesh(v, kind, vis.mesh);
      });
    });
    r.finish();
  } catch (const robot::TomlError& e) {
    throw MonitorDataError(e.what());
  }
}

std::string substitute(std::string s, std::string_view key, std::string_view value) {
  for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
    s.replace(at, key.size(), value);
  return s;
}

MonitorMatrix to_matrix(const Eigen::Isometry3d& pose) {
  MonitorMatrix m;
  const Eigen::Matrix4d& a = pose.matrix();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[static_cast<std::size_t>(c * 4 + r)] = a(r, c);
  return m;
}

void set_visibility_flags(std::vector<MonitorSceneNode>& nodes, bool value) {
  for (auto& n : nodes) {
    if (n.kind == MonitorSceneNode::Kind::Mesh) n.mesh.visibility_changed = value;
    set_visibility_flags(n.children, value);
  }
}

}  // namespace

MonitorSceneData load_monitor_scene_data(const std::filesystem::path& field_file,
                                         const std::filesystem::path& robot_file) {
  MonitorSceneData d;
  read_field(field_file, d);
  read_robot(robot_file, d);
  return d;
}

MonitorSceneData default_monitor_scene_data(const std::filesystem::path& data_dir) {
  const std::filesystem::path dir = data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir;
  return load_monitor_scene_data(dir / "monitor" / "field.toml", dir / "monitor" / "nao.toml");
}

MonitorScene::MonitorScene(MonitorSceneData data) : data_(std::move(data)) {
  game_.parameters = data_.parameters;
  game_.play_modes = data_.play_modes;
  rebuild();
}

void MonitorScene::add_agent(RobotId id) {
  if (has_robot(id)) throw std::invalid_argument(fmt::format("monitor scene: agent {} added twice", id));
  Robot r;
  r.id = id;
  robots_.push_back(std::move(r));
  full_pending_ = true;
  rebuild();
}

void MonitorScene::add_robot(RobotId id, const robot::RobotModel& model) {
  auto it = std::find_if(robots_.begin(), robots_.end(), [&](const Robot& r) { return r.id == id; });
  if (it != robots_.end() && it->has_body)
    throw std::invalid_argument(fmt::format("monitor scene: robot {} added twice", id));
  Robot r;
  r.id = id;
  r.type = model.type;
  r.has_body = true;
  const std::string type = std::to_string(model.type);
  for (const MonitorBodyVisuals& entry : data_.robot) {
    if (!entry.types.empty() &&
        std::find(entry.types.begin(), entry.types.end(), model.type) == entry.types.end())
      continue;
    const std::size_t body = model.body_by_name(entry.body);
    if (body == robot::RobotModel::npos)
      throw std::invalid_argument(fmt::format(
          "monitor scene: model {} has no body \"{}\" for its monitor meshes", model.name, entry.body));
    MonitorBodyVisuals v = entry;
    for (MonitorVisual& vis : v.visuals) {
      for (std::string& a : vis.mesh.load) a = substitute(a, "{type}", type);
      for (std::string& m : vis.mesh.materials) m = substitute(m, "{type}", type);
    }
    r.bodies.push_back(body);
    r.visuals.push_back(std::move(v));
  }
  if (it != robots_.end()) {
    r.side = it->side;
    r.unum = it->unum;
    *it = std::move(r);
  } else {
    robots_.push_back(std::move(r));
  }
  full_pending_ = true;
  rebuild();
}

void MonitorScene::select_robot(std::optional<RobotId> id) {
  bool changed = false;
  for (Robot& r : robots_) {
    const bool sel = id && *id == r.id;
    if (sel == r.selected) continue;
    r.selected = sel;
    r.selection_changed = true;
    changed = true;
  }
  if (changed) rebuild();
}

void MonitorScene::set_robot_team(RobotId id, protocol::Side side, int unum) {
  for (Robot& r : robots_) {
    if (r.id != id) continue;
    if (r.side == side && r.unum == unum) return;
    r.side = side;
    r.unum = unum;
    full_pending_ = true;
    rebuild();
    return;
  }
  throw std::invalid_argument(fmt::format("monitor scene: no robot {}", id));
}

void MonitorScene::remove_robot(RobotId id) {
  const auto it = std::find_if(robots_.begin(), robots_.end(), [&](const Robot& r) { return r.id == id; });
  if (it == robots_.end()) return;
  robots_.erase(it);
  full_pending_ = true;
  rebuild();
}

bool MonitorScene::has_robot(RobotId id) const {
  return std::any_of(robots_.begin(), robots_.end(), [&](const Robot& r) { return r.id == id; });
}

MonitorSceneNode MonitorScene::robot_node(const Robot& r) const {
  // rcssserver3d's StaticMeshInitEffector renames the team and number materials after init.
  const std::string num = r.unum > 0 ? "matNum" + std::to_string(r.unum) : "matNum";
  const std::string team = r.side == protocol::Side::Left    ? "matLeft"
                           : r.side == protocol::Side::Right ? "matRight"
                                                             : "matTeam";
  MonitorSceneNode top;  // the agent's top-level TRF, identity
  for (const MonitorBodyVisuals& body : r.visuals) {
    MonitorSceneNode& b = top.children.emplace_back();
    for (const MonitorVisual& vis : body.visuals) {
      MonitorSceneNode mesh;
      mesh.kind = MonitorSceneNode::Kind::Mesh;
      mesh.mesh = vis.mesh;
      for (std::string& m : mesh.mesh.materials) {
        if (m == "matNum") m = num;
        if (m == "matTeam") m = team;
      }
      mesh.mesh.visibility_changed = r.announce;
      // rcssserver3d's selection marker: hidden unless the trainer selected this player.
      if (mesh.mesh.materials.size() == 1 && mesh.mesh.materials[0] == "matSelect") {
        mesh.mesh.visible = r.selected;
        mesh.mesh.visibility_changed = r.announce || r.selection_changed;
      }
      if (vis.transform) {
        MonitorSceneNode& t = b.children.emplace_back();
        t.matrix = *vis.transform;
        t.children.push_back(std::move(mesh));
      } else {
        b.children.push_back(std::move(mesh));
      }
    }
  }
  return top;
}

void MonitorScene::rebuild() {
  // Poses are filled in before each message, so carrying over the old ones is not needed.
  scene_ = data_.field;
  set_visibility_flags(scene_, announce_static_);
  for (const Robot& r : robots_) scene_.push_back(robot_node(r));
}

void MonitorScene::set_poses(const Eigen::Isometry3d& ball, const BodyPose& pose) {
  scene_[data_.ball].matrix = to_matrix(ball);
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    MonitorSceneNode& top = scene_[data_.field.size() + i];
    const Robot& r = robots_[i];
    for (std::size_t b = 0; b < r.bodies.size(); ++b)
      top.children[b].matrix = to_matrix(pose(r.id, r.bodies[b]));
  }
}

std::string MonitorScene::next_message(const Eigen::Isometry3d& ball, const BodyPose& pose) {
  set_poses(ball, pose);
  std::string out;
  if (full_pending_) {
    out = writer_.full_state(game_, scene_);
    full_pending_ = false;
  } else {
    out = writer_.update(game_, scene_);
    // Every mesh announces its visibility in the first update after it appeared (or changed), then not again.
    if (announce_static_ || std::any_of(robots_.begin(), robots_.end(),
                                        [](const Robot& r) { return r.announce || r.selection_changed; })) {
      announce_static_ = false;
      for (Robot& r : robots_) r.announce = r.selection_changed = false;
      set_visibility_flags(scene_, false);
    }
  }
  game_.new_fouls.clear();
  return out;
}

std::string MonitorScene::next_message(const World& world) {
  return next_message(world.ball_pose(),
                      [&world](RobotId id, std::size_t body) { return world.body_pose(id, body); });
}

}  // namespace kicklab::sim
