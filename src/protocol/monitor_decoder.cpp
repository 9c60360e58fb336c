#include "protocol/monitor_decoder.hpp"

#include <Eigen/Geometry>

#include "sexp/number.hpp"
#include "sexp/reader.hpp"

namespace kicklab::protocol {

namespace {

using sexp::Value;

// The scene graph of a Nao nests about 12 deep; leave room for richer scenes.
constexpr std::size_t kMaxDepth = 256;

[[noreturn]] void fail(const Value& at, const std::string& what) { throw ParseError(at.offset(), what); }

double number(const Value& v, std::string_view what) {
  const auto d = v.is_atom() ? sexp::to_double(v.atom()) : std::nullopt;
  if (!d) fail(v, std::string(what) + ": not a number");
  return *d;
}

int integer(const Value& v, std::string_view what) {
  const auto i = v.is_atom() ? sexp::to_int(v.atom()) : std::nullopt;
  if (!i) fail(v, std::string(what) + ": not an integer");
  return *i;
}

// "(<key> <value>)" -> value, checked to have exactly one.
Value single(const Value& item) {
  if (item.size() != 2) fail(item, "(" + std::string(item.head()) + " <value>) expected");
  return item[1];
}

void read_slt(const Value& slt, std::array<double, 16>& m) {
  if (slt.size() != 17) fail(slt, "SLT: expected 16 numbers");
  std::size_t i = 0;
  for (Value v = slt.first().next(); v.valid(); v = v.next()) m[i++] = number(v, "SLT");
}

// Applies the predicate list; `full` tells a full state (which lists the soccer parameters).
void read_predicates(const Value& list, MonitorPredicates& p, bool full) {
  p.pass_mode_score_wait_left.reset();
  p.pass_mode_score_wait_right.reset();
  p.fouls.clear();
  if (full) p.parameters.clear();
  for (Value item = list.first(); item.valid(); item = item.next()) {
    if (!item.is_list()) fail(item, "predicates: expected (<name> ...)");
    const std::string_view key = item.head();
    if (key.empty()) fail(item, "predicates: item without a name");
    if (key == "time") {
      p.time = number(single(item), "time");
    } else if (key == "half") {
      p.half = integer(single(item), "half");
    } else if (key == "score_left") {
      p.score_left = integer(single(item), "score_left");
    } else if (key == "score_right") {
      p.score_right = integer(single(item), "score_right");
    } else if (key == "play_mode") {
      p.play_mode = integer(single(item), "play_mode");
    } else if (key == "team_left") {
      const Value v = single(item);
      if (!v.is_atom()) fail(v, "team_left: expected a name");
      p.team_left = v.atom();
    } else if (key == "team_right") {
      const Value v = single(item);
      if (!v.is_atom()) fail(v, "team_right: expected a name");
      p.team_right = v.atom();
    } else if (key == "play_modes") {
      p.play_modes.clear();
      for (Value m = item.first().next(); m.valid(); m = m.next()) {
        if (!m.is_atom()) fail(m, "play_modes: expected names");
        p.play_modes.emplace_back(m.atom());
      }
    } else if (key == "pass_mode_score_wait_left") {
      p.pass_mode_score_wait_left = number(single(item), "pass_mode_score_wait_left");
    } else if (key == "pass_mode_score_wait_right") {
      p.pass_mode_score_wait_right = number(single(item), "pass_mode_score_wait_right");
    } else if (key == "foul") {
      if (item.size() != 5) fail(item, "foul: expected (foul index type team unum)");
      p.fouls.push_back(MonitorFoul{integer(item[1], "foul"), integer(item[2], "foul"),
                                    integer(item[3], "foul"), integer(item[4], "foul")});
    } else {
      // A soccer parameter (FieldLength 30). Kept in order; a repeated one is updated in place.
      const double v = number(single(item), key);
      bool found = false;
      for (auto& [name, value] : p.parameters) {
        if (name == key) {
          value = v;
          found = true;
          break;
        }
      }
      if (!found) p.parameters.emplace_back(std::string(key), v);
    }
  }
}

// Pre-order walk of a full-state scene graph: every (nd ...) becomes a node. Iterative, so no recursion
// depth is involved beyond the reader's own cap.
void read_full_tree(const Value& graph, std::vector<MonitorNode>& nodes) {
  struct Frame {
    Value next;  // next sibling to visit at this level
    int parent;
  };
  std::vector<Frame> stack;
  stack.push_back(Frame{graph.first(), -1});
  while (!stack.empty()) {
    Frame& f = stack.back();
    if (!f.next.valid()) {
      stack.pop_back();
      continue;
    }
    const Value nd = f.next;
    f.next = nd.next();
    const int parent = f.parent;
    if (!nd.is_list() || nd.head() != "nd") fail(nd, "scene: expected (nd ...)");
    MonitorNode node;
    node.parent = parent;
    node.depth = parent < 0 ? 0 : nodes[static_cast<std::size_t>(parent)].depth + 1;
    const int index = static_cast<int>(nodes.size());
    Value child = nd.first().next();
    if (child.valid() && child.is_atom()) {
      node.type = child.atom();
      child = child.next();
    }
    Value first_sub;  // first child node
    for (Value v = child; v.valid(); v = v.next()) {
      if (!v.is_list()) fail(v, "scene: expected a list inside (nd ...)");
      const std::string_view key = v.head();
      if (key == "nd") {
        if (!first_sub.valid()) first_sub = v;
        continue;
      }
      if (first_sub.valid()) fail(v, "scene: node property after a child node");
      if (key == "SLT") {
        read_slt(v, node.slt);
        node.has_slt = true;
      } else if (key == "load") {
        for (Value a = v.first().next(); a.valid(); a = a.next()) {
          if (!a.is_atom()) fail(a, "load: expected atoms");
          node.load.emplace_back(a.atom());
        }
      } else if (key == "resetMaterials" || key == "sMat") {
        for (Value a = v.first().next(); a.valid(); a = a.next()) {
          if (!a.is_atom()) fail(a, "materials: expected names");
          node.materials.emplace_back(a.atom());
        }
      } else if (key == "sSc") {
        if (v.size() != 4) fail(v, "sSc: expected 3 numbers");
        node.scale = Eigen::Vector3d(number(v[1], "sSc"), number(v[2], "sSc"), number(v[3], "sSc"));
      } else if (key == "setVisible") {
        node.visible = integer(single(v), "setVisible") != 0;
      } else if (key == "setTransparent") {
        node.transparent = true;
      }
      // Other properties (Light colours) are not needed to follow a game.
    }
    nodes.push_back(std::move(node));
    if (first_sub.valid()) stack.push_back(Frame{first_sub, index});
  }
}

// Walks an update tree in the same pre-order, checking its shape against the stored nodes, and collects
// the changes; they are applied only once the whole message has been read.
struct Change {
  std::size_t node;
  std::optional<std::array<double, 16>> slt;
  std::optional<bool> visible;
};

void read_update_tree(const Value& graph, const std::vector<MonitorNode>& nodes,
                      std::vector<Change>& changes) {
  struct Frame {
    Value next;
    int parent;
  };
  std::vector<Frame> stack;
  stack.push_back(Frame{graph.first(), -1});
  std::size_t index = 0;
  while (!stack.empty()) {
    Frame& f = stack.back();
    if (!f.next.valid()) {
      stack.pop_back();
      continue;
    }
    const Value nd = f.next;
    f.next = nd.next();
    if (!nd.is_list() || nd.head() != "nd") fail(nd, "scene: expected (nd ...)");
    if (index >= nodes.size()) fail(nd, "update: more nodes than the full state");
    if (nodes[index].parent != f.parent) fail(nd, "update: tree shape differs from the full state");
    Change change{index, std::nullopt, std::nullopt};
    Value child = nd.first().next();
    if (child.valid() && child.is_atom()) child = child.next();  // (nd StaticMesh ...)
    Value first_sub;
    for (Value v = child; v.valid(); v = v.next()) {
      if (!v.is_list()) fail(v, "scene: expected a list inside (nd ...)");
      const std::string_view key = v.head();
      if (key == "nd") {
        if (!first_sub.valid()) first_sub = v;
        continue;
      }
      if (key == "SLT") {
        std::array<double, 16> m{};
        read_slt(v, m);
        change.slt = m;
      } else if (key == "setVisible") {
        change.visible = integer(single(v), "setVisible") != 0;
      }
    }
    if (change.slt || change.visible) changes.push_back(change);
    const int me = static_cast<int>(index);
    ++index;
    if (first_sub.valid()) stack.push_back(Frame{first_sub, me});
  }
  if (index != nodes.size()) fail(graph, "update: fewer nodes than the full state");
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

}  // namespace

const double* MonitorPredicates::parameter(std::string_view name) const {
  for (const auto& [n, v] : parameters)
    if (n == name) return &v;
  return nullptr;
}

std::string_view MonitorPredicates::play_mode_name() const {
  if (play_mode < 0 || static_cast<std::size_t>(play_mode) >= play_modes.size()) return {};
  return play_modes[static_cast<std::size_t>(play_mode)];
}

Eigen::Matrix4d MonitorNode::local() const { return Eigen::Map<const Eigen::Matrix4d>(slt.data()); }

MonitorDecoder::Kind MonitorDecoder::apply(std::string_view message) {
  sexp::Document doc;
  sexp::Options opts;
  opts.max_depth = kMaxDepth;
  if (const sexp::Error e = doc.parse(message, opts))
    throw ParseError(e.offset, std::string(sexp::error_name(e.code)));
  if (doc.root_count() != 3)
    throw ParseError(0, "monitor message: expected (predicates)(RSG|RDS 0 1)(scene)");
  const Value preds = doc.first_root();
  const Value header = preds.next();
  const Value graph = header.next();
  if (!preds.is_list() || !header.is_list() || !graph.is_list())
    fail(preds, "monitor message: expected three lists");
  const std::string_view kind = header.head();
  if ((kind != "RSG" && kind != "RDS") || header.size() != 3) fail(header, "expected (RSG 0 1) or (RDS 0 1)");
  // Scene graph of a full state or an update: a list of (nd ...), or the empty graph written as "()" which
  // the reader rejects anyway; a graph here always has nodes.
  if (kind == "RSG") {
    MonitorPredicates p = predicates_;
    read_predicates(preds, p, true);
    std::vector<MonitorNode> nodes;
    nodes.reserve(nodes_.size());
    read_full_tree(graph, nodes);
    predicates_ = std::move(p);
    nodes_ = std::move(nodes);
    ++full_states_;
    return Kind::FullState;
  }
  if (nodes_.empty()) fail(header, "update before any full state");
  MonitorPredicates p = predicates_;
  read_predicates(preds, p, false);
  std::vector<Change> changes;
  read_update_tree(graph, nodes_, changes);
  for (const Change& c : changes) {
    if (c.slt) nodes_[c.node].slt = *c.slt;
    if (c.visible) nodes_[c.node].visible = *c.visible;
  }
  predicates_ = std::move(p);
  ++updates_;
  return Kind::Update;
}

Eigen::Matrix4d MonitorDecoder::world(int node) const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int i = node; i >= 0 && static_cast<std::size_t>(i) < nodes_.size();
       i = nodes_[static_cast<std::size_t>(i)].parent)
    m = nodes_[static_cast<std::size_t>(i)].local() * m;
  return m;
}

std::optional<Eigen::Vector3d> MonitorDecoder::ball_position() const {
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const MonitorNode& n = nodes_[i];
    if (n.type == "StaticMesh" && !n.load.empty() && n.load[0] == "models/soccerball.obj" && n.parent >= 0) {
      const Eigen::Matrix4d w = world(n.parent);
      return Eigen::Vector3d(w(0, 3), w(1, 3), w(2, 3));
    }
  }
  return std::nullopt;
}

std::vector<MonitorAgent> MonitorDecoder::agents() const {
  std::vector<MonitorAgent> out;
  constexpr std::string_view kBody = "models/naobody";
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const MonitorNode& n = nodes_[i];
    if (n.load.empty() || !starts_with(n.load[0], kBody)) continue;
    // mesh -> its TRF (the fixed (-90, 0, 180) rotation) -> the AgentAspect TRF = torso pose.
    const int mesh_trf = n.parent;
    const int torso = mesh_trf >= 0 ? nodes_[static_cast<std::size_t>(mesh_trf)].parent : -1;
    if (torso < 0) continue;
    MonitorAgent a;
    a.node = torso;
    const std::string_view rest = std::string_view(n.load[0]).substr(kBody.size());  // "0.obj"
    if (const auto t = sexp::to_int(rest.substr(0, rest.find('.')))) a.robot_type = *t;
    for (const std::string& m : n.materials) {
      if (m == "matLeft") a.side = Side::Left;
      if (m == "matRight") a.side = Side::Right;
      if (starts_with(m, "matNum") && m.size() > 6) {
        if (const auto u = sexp::to_int(std::string_view(m).substr(6))) a.unum = *u;
      }
    }
    a.torso = world(torso);
    out.push_back(a);
  }
  return out;
}

}  // namespace kicklab::protocol
