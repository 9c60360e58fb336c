#pragma once
// Writer for rcssserver3d's monitor stream (rcssserver3d.md 7.2), the inverse of MonitorDecoder:
//   full state  (<predicates>)(RSG 0 1)(<scene graph>)
//   update      (<predicates>)(RDS 0 1)(<same tree, same pre-order>)
// with SparkMonitor's exact text: node layout and spacing, numbers in default C++ stream format (%g, six
// significant digits: "6.35999", "-8.74228e-08", "-0"), an update's TRF carrying its SLT only when some
// entry moved by more than 0.005 since the value last sent, meshes as (nd StaticMesh) / (nd SMN) with
// (setVisible v) only when flagged, lights as (nd).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "protocol/monitor_decoder.hpp"

namespace kicklab::protocol {

using MonitorMatrix = std::array<double, 16>;  // column-major 4x4 (translation in 12..14)
inline constexpr MonitorMatrix kMonitorIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

struct MonitorMesh {
  bool single_material = false;  // SMN (one material, sMat) instead of StaticMesh (resetMaterials)
  bool visible = true;
  bool transparent = false;
  std::vector<std::string>
      load;  // the atoms of (load ...): "models/naobody0.obj" or "StdCapsule" "0.015" "0.08"
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  std::vector<std::string> materials;
  // An update writes (setVisible v) for this mesh (rcssserver3d does so once for every new mesh and after
  // a visibility change). The owner of the scene sets and clears it.
  bool visibility_changed = false;
};

struct MonitorLight {
  std::array<double, 4> diffuse{1, 1, 1, 1};
  std::array<double, 4> ambient{0, 0, 0, 1};
  std::array<double, 4> specular{0, 0, 0, 1};
};

struct MonitorSceneNode {
  enum class Kind { Transform, Mesh, Light };
  Kind kind = Kind::Transform;
  MonitorMatrix matrix = kMonitorIdentity;  // Transform: local matrix
  MonitorMesh mesh;                         // Mesh
  MonitorLight light;                       // Light
  std::vector<MonitorSceneNode> children;   // Transform only
};

// The predicate part. Full states carry everything; updates carry time always and the rest when it
// differs from what the writer sent last.
struct MonitorGameState {
  std::vector<std::pair<std::string, double>> parameters;  // (FieldLength 30) ... in order
  std::vector<std::string> play_modes;
  double time = 0.0;  // game time
  int half = 1;
  int score_left = 0;
  int score_right = 0;
  int play_mode = 0;
  std::string team_left;  // written once known
  std::string team_right;
  std::optional<double> pass_mode_score_wait_left;  // written while set
  std::optional<double> pass_mode_score_wait_right;
  std::vector<MonitorFoul> new_fouls;  // written by the next message only (the caller clears them)
};

// rcssserver3d's number text: default std::ostream formatting of a float (%g, precision 6).
std::string monitor_number(double v);

class MonitorWriter {
 public:
  // A full state of `scene`; it becomes the base of later updates.
  std::string full_state(const MonitorGameState& state, const std::vector<MonitorSceneNode>& scene);
  // An update against what was sent last. The scene must have the shape of the last full state
  // (throws std::logic_error otherwise, or when there was no full state yet).
  std::string update(const MonitorGameState& state, const std::vector<MonitorSceneNode>& scene);

  // Number of scene nodes (pre-order) of the last full state.
  std::size_t node_count() const { return sent_.size(); }

 private:
  struct Sent {
    MonitorSceneNode::Kind kind = MonitorSceneNode::Kind::Transform;
    MonitorMatrix matrix = kMonitorIdentity;
  };
  void write_full(std::string& out, const MonitorSceneNode& node);
  void write_update(std::string& out, const MonitorSceneNode& node, std::size_t& index);
  bool same_shape(const std::vector<MonitorSceneNode>& nodes, std::size_t& index) const;
  void write_changed_predicates(std::string& out, const MonitorGameState& state);

  std::vector<Sent> sent_;  // per pre-order node
  bool has_full_ = false;
  int half_ = 1, score_left_ = 0, score_right_ = 0, play_mode_ = 0;
  std::string team_left_, team_right_;
};

}  // namespace kicklab::protocol
