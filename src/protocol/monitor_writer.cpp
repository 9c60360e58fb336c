#include "protocol/monitor_writer.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace kicklab::protocol {
namespace {

// SparkMonitor sends an SLT in an update only when some entry moved by more than this.
constexpr double kSltPrecision = 0.005;

// rcssserver3d streams floats with the default precision of 6 significant digits: printf's %.6g of the
// float value. std::to_chars with chars_format::general and precision 6 is specified to give the same text.
void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(static_cast<float>(v)),
                               std::chars_format::general, 6);
  out.append(buf, r.ptr);
}

void append_numbers(std::string& out, const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ' ';
    append_number(out, v[i]);
  }
}

void append_int_pred(std::string& out, const char* name, int v) {
  out += '(';
  out += name;
  out += ' ';
  out += std::to_string(v);
  out += ')';
}

void append_name_pred(std::string& out, const char* name, const std::string& v) {
  out += '(';
  out += name;
  out += ' ';
  out += v;
  out += ')';
}

void append_number_pred(std::string& out, const char* name, double v) {
  out += '(';
  out += name;
  out += ' ';
  append_number(out, v);
  out += ')';
}

void append_fouls(std::string& out, const MonitorGameState& s) {
  for (const MonitorFoul& f : s.new_fouls) {
    out += "(foul " + std::to_string(f.index) + ' ' + std::to_string(f.type) + ' ' + std::to_string(f.team) +
           ' ' + std::to_string(f.unum) + ')';
  }
}

void append_pass_mode(std::string& out, const MonitorGameState& s) {
  if (s.pass_mode_score_wait_left)
    append_number_pred(out, "pass_mode_score_wait_left", *s.pass_mode_score_wait_left);
  if (s.pass_mode_score_wait_right)
    append_number_pred(out, "pass_mode_score_wait_right", *s.pass_mode_score_wait_right);
}

void append_slt(std::string& out, const MonitorMatrix& m) {
  out += "(SLT ";
  append_numbers(out, m.data(), m.size());
  out += ')';
}

void append_color(std::string& out, const char* name, const std::array<double, 4>& c) {
  out += '(';
  out += name;
  out += ' ';
  append_numbers(out, c.data(), c.size());
  out += ')';
}

bool moved(const MonitorMatrix& a, const MonitorMatrix& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > kSltPrecision) return true;
  return false;
}

std::size_t count_nodes(const std::vector<MonitorSceneNode>& nodes) {
  std::size_t n = 0;
  for (const auto& c : nodes) n += 1 + count_nodes(c.children);
  return n;
}

}  // namespace

std::string monitor_number(double v) {
  std::string out;
  append_number(out, v);
  return out;
}

void MonitorWriter::write_full(std::string& out, const MonitorSceneNode& node) {
  sent_.push_back(Sent{node.kind, node.matrix});
  switch (node.kind) {
    case MonitorSceneNode::Kind::Transform:
      out += "(nd TRF ";
      append_slt(out, node.matrix);
      for (const auto& c : node.children) write_full(out, c);
      out += ')';
      break;
    case MonitorSceneNode::Kind::Light:
      out += "(nd Light ";
      append_color(out, "setDiffuse", node.light.diffuse);
      out += ' ';
      append_color(out, "setAmbient", node.light.ambient);
      out += ' ';
      append_color(out, "setSpecular", node.light.specular);
      out += ')';
      break;
    case MonitorSceneNode::Kind::Mesh: {
      const MonitorMesh& m = node.mesh;
      out += m.single_material ? "(nd SMN" : "(nd StaticMesh";
      out += m.visible ? " (setVisible 1)" : " (setVisible 0)";
      if (m.transparent) out += " (setTransparent)";
      out += " (load";
      for (const auto& a : m.load) {
        out += ' ';
        out += a;
      }
      out += ") (sSc ";
      append_numbers(out, m.scale.data(), 3);
      out += ')';
      if (m.single_material) {
        out += " (sMat";
        for (const auto& a : m.materials) {
          out += ' ';
          out += a;
        }
        out += ')';
      } else {
        out += "(resetMaterials";
        for (const auto& a : m.materials) {
          out += ' ';
          out += a;
        }
        out += ')';
      }
      out += ')';
      break;
    }
  }
}

bool MonitorWriter::same_shape(const std::vector<MonitorSceneNode>& nodes, std::size_t& index) const {
  for (const auto& n : nodes) {
    if (index >= sent_.size() || sent_[index].kind != n.kind) return false;
    ++index;
    if (!same_shape(n.children, index)) return false;
  }
  return true;
}

void MonitorWriter::write_update(std::string& out, const MonitorSceneNode& node, std::size_t& index) {
  Sent& sent = sent_[index++];
  switch (node.kind) {
    case MonitorSceneNode::Kind::Transform:
      out += "(nd";
      if (moved(sent.matrix, node.matrix)) {
        out += ' ';
        append_slt(out, node.matrix);
        sent.matrix = node.matrix;
      }
      for (const auto& c : node.children) write_update(out, c, index);
      out += ')';
      break;
    case MonitorSceneNode::Kind::Light:
      out += "(nd)";
      break;
    case MonitorSceneNode::Kind::Mesh:
      out += node.mesh.single_material ? "(nd SMN" : "(nd StaticMesh";
      if (node.mesh.visibility_changed) out += node.mesh.visible ? " (setVisible 1)" : " (setVisible 0)";
      out += ')';
      break;
  }
}

std::string MonitorWriter::full_state(const MonitorGameState& s, const std::vector<MonitorSceneNode>& scene) {
  std::string out;
  out.reserve(4096 + 100 * count_nodes(scene));
  out += '(';
  for (const auto& [name, value] : s.parameters) append_number_pred(out, name.c_str(), value);
  out += "(play_modes";
  for (const auto& m : s.play_modes) {
    out += ' ';
    out += m;
  }
  out += ')';
  append_number_pred(out, "time", s.time);
  if (!s.team_left.empty()) append_name_pred(out, "team_left", s.team_left);
  if (!s.team_right.empty()) append_name_pred(out, "team_right", s.team_right);
  append_int_pred(out, "half", s.half);
  append_int_pred(out, "score_left", s.score_left);
  append_int_pred(out, "score_right", s.score_right);
  append_int_pred(out, "play_mode", s.play_mode);
  append_pass_mode(out, s);
  append_fouls(out, s);
  out += ")(RSG 0 1)(";
  sent_.clear();
  for (const auto& n : scene) write_full(out, n);
  out += ')';
  has_full_ = true;
  half_ = s.half;
  score_left_ = s.score_left;
  score_right_ = s.score_right;
  play_mode_ = s.play_mode;
  team_left_ = s.team_left;
  team_right_ = s.team_right;
  return out;
}

void MonitorWriter::write_changed_predicates(std::string& out, const MonitorGameState& s) {
  append_number_pred(out, "time", s.time);
  if (s.team_left != team_left_ && !s.team_left.empty()) append_name_pred(out, "team_left", s.team_left);
  if (s.team_right != team_right_ && !s.team_right.empty()) append_name_pred(out, "team_right", s.team_right);
  if (s.half != half_) append_int_pred(out, "half", s.half);
  if (s.score_left != score_left_) append_int_pred(out, "score_left", s.score_left);
  if (s.score_right != score_right_) append_int_pred(out, "score_right", s.score_right);
  if (s.play_mode != play_mode_) append_int_pred(out, "play_mode", s.play_mode);
  append_pass_mode(out, s);
  append_fouls(out, s);
  half_ = s.half;
  score_left_ = s.score_left;
  score_right_ = s.score_right;
  play_mode_ = s.play_mode;
  team_left_ = s.team_left;
  team_right_ = s.team_right;
}

std::string MonitorWriter::update(const MonitorGameState& s, const std::vector<MonitorSceneNode>& scene) {
  if (!has_full_) throw std::logic_error("monitor update before any full state");
  std::string out;
  out.reserve(16 * sent_.size() + 64);
  out += '(';
  // Check the shape first so a mismatch leaves the writer's state untouched.
  std::size_t index = 0;
  if (!same_shape(scene, index) || index != sent_.size())
    throw std::logic_error("monitor update: the scene does not have the shape of the last full state");
  write_changed_predicates(out, s);
  out += ")(RDS 0 1)(";
  index = 0;
  for (const auto& n : scene) write_update(out, n, index);
  out += ')';
  return out;
}

}  // namespace kicklab::protocol
