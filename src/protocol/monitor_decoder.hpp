#pragma once
// Decoder for rcssserver3d's monitor stream (rcssserver3d.md 7.2): a full state
//   (<predicates>)(RSG 0 1)(<scene graph>)
// followed by updates
//   (<predicates>)(RDS 0 1)(<same tree, same pre-order, changed SLTs only>).
// It keeps the game predicates and a flat pre-order copy of the scene graph, so a test (or a tool) can
// follow the ball and every robot torso through a recording, or through kicklab's own monitor output.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "protocol/parse_error.hpp"
#include "protocol/side.hpp"

namespace kicklab::protocol {

// One foul as sent to monitors: (foul <index> <type> <teamIndex 1|2> <unum>).
struct MonitorFoul {
  int index = 0;
  int type = 0;
  int team = 0;  // 1 = left, 2 = right
  int unum = 0;
};

// The predicate part. A full state sets everything it carries; an update changes only what it carries
// (time every time; half, scores, play_mode, team names when they changed).
struct MonitorPredicates {
  // The soccer parameters of the full state in message order, e.g. {"FieldLength", 30}, {"BallRadius",
  // 0.042}.
  std::vector<std::pair<std::string, double>> parameters;
  std::vector<std::string> play_modes;  // (play_modes BeforeKickOff KickOff_Left ...): index -> name
  double time = 0.0;                    // game time
  int half = 1;
  int score_left = 0;
  int score_right = 0;
  int play_mode = 0;      // index into play_modes
  std::string team_left;  // empty until known
  std::string team_right;
  std::optional<double> pass_mode_score_wait_left;  // present only in the message that carried it
  std::optional<double> pass_mode_score_wait_right;
  std::vector<MonitorFoul> fouls;  // the fouls carried by the last message only

  const double* parameter(std::string_view name) const;  // nullptr if absent
  std::string_view play_mode_name() const;               // "" if the index is out of range
};

// One scene-graph node, in pre-order (index = position in the full state's pre-order walk).
struct MonitorNode {
  std::string type;  // "TRF", "StaticMesh", "SMN", "Light", or "" for a node written as bare (nd ...)
  int parent = -1;   // index of the parent node, -1 at the top level
  int depth = 0;     // 0 at the top level
  // Local 4x4 transform of a TRF, column-major as sent (translation in slt[12..14]); identity otherwise.
  std::array<double, 16> slt{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  bool has_slt = false;                  // a TRF that carried an SLT in the full state
  std::vector<std::string> load;         // (load models/naobody0.obj) -> {"models/naobody0.obj"}; all atoms
  std::vector<std::string> materials;    // (resetMaterials a b ...) or (sMat m)
  std::optional<Eigen::Vector3d> scale;  // (sSc x y z)
  bool visible = true;                   // (setVisible 0|1), updated by RDS
  bool transparent = false;              // (setTransparent)

  Eigen::Matrix4d local() const;  // slt as a matrix
};

// A robot found in the scene: its torso (AgentAspect) transform and what its torso mesh says.
struct MonitorAgent {
  int node = -1;            // index of the torso TRF (the AgentAspect, parent of the naobody mesh's TRF)
  int robot_type = 0;       // from models/naobody<type>.obj
  std::optional<int> unum;  // from the material matNum<unum>, absent while it is still "matNum"
  Side side = Side::None;   // from matLeft / matRight
  Eigen::Matrix4d torso = Eigen::Matrix4d::Identity();  // world transform (product of ancestor SLTs)
  Eigen::Vector3d position() const { return torso.block<3, 1>(0, 3); }
};

class MonitorDecoder {
 public:
  enum class Kind { FullState, Update };

  // Decodes one message (without its length prefix) and applies it. Throws ParseError (offset into the
  // message) on malformed text, on an update before any full state, or when an update's tree does not
  // have the shape of the last full state; the stored state is then left unchanged.
  Kind apply(std::string_view message);

  bool has_full_state() const { return !nodes_.empty(); }
  const MonitorPredicates& predicates() const { return predicates_; }
  const std::vector<MonitorNode>& nodes() const { return nodes_; }
  std::size_t full_states() const { return full_states_; }  // counts, for tests
  std::size_t updates() const { return updates_; }

  // World transform of a node: the product of the SLTs of it and all its ancestors.
  Eigen::Matrix4d world(int node) const;
  // The ball centre: world position of the TRF whose StaticMesh loads models/soccerball.obj.
  std::optional<Eigen::Vector3d> ball_position() const;
  // Every robot, in scene order.
  std::vector<MonitorAgent> agents() const;

 private:
  MonitorPredicates predicates_;
  std::vector<MonitorNode> nodes_;
  std::size_t full_states_ = 0;
  std::size_t updates_ = 0;
};

}  // namespace kicklab::protocol
