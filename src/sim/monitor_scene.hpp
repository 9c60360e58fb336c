#pragma once
// The monitor's view of the world with the structure rcssserver3d's SparkMonitor gives it (rcssserver3d.md
// 7.2): the static field (lights, field and sky meshes, goals, walls, flags, lines) as data, then the ball,
// then one subtree per robot: a top-level TRF (identity) holding a TRF per body with the body's world pose
// and that body's meshes (data/monitor/nao.toml). It produces the stream's messages: a full state when the
// scene changed (a robot added or removed, a team assigned) or one was requested, an update otherwise.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "protocol/monitor_writer.hpp"
#include "protocol/side.hpp"
#include "robot/model.hpp"

namespace kicklab::sim {

class World;

// One child of a body's TRF: a mesh, optionally under an extra TRF with a fixed local matrix.
struct MonitorVisual {
  std::optional<protocol::MonitorMatrix> transform;
  protocol::MonitorMesh mesh;  // "{type}" in load atoms and materials stands for the robot type
};

struct MonitorBodyVisuals {
  std::string body;        // robot::BodySpec::name
  std::vector<int> types;  // robot types this entry is for; empty = every type
  std::vector<MonitorVisual> visuals;
};

struct MonitorSceneData {
  std::vector<std::pair<std::string, double>> parameters;  // the full state's soccer parameters
  std::vector<std::string> play_modes;
  std::vector<protocol::MonitorSceneNode> field;  // top-level static nodes, the ball's TRF among them
  std::size_t ball = 0;                           // index in `field` of the ball's TRF
  std::vector<MonitorBodyVisuals> robot;          // in rcssserver3d's body order
};

class MonitorDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads the field scene (data/monitor/field.toml) and the robot visuals (data/monitor/nao.toml).
MonitorSceneData load_monitor_scene_data(const std::filesystem::path& field_file,
                                         const std::filesystem::path& robot_file);
// The files under KICKLAB_DATA_DIR/monitor (or data_dir when given).
MonitorSceneData default_monitor_scene_data(const std::filesystem::path& data_dir = {});

class MonitorScene {
 public:
  using RobotId = std::size_t;  // sim::RobotId
  // World pose of body `body` of robot `id`.
  using BodyPose = std::function<Eigen::Isometry3d(RobotId id, std::size_t body)>;

  explicit MonitorScene(MonitorSceneData data);

  // Robots, in the order they are added (rcssserver3d appends each new agent). Each change makes the next
  // message a full state.
  // An agent that connected but has no body yet (before its scene effector ran): rcssserver3d shows an
  // empty top-level TRF for it. Optional: add_robot alone is fine.
  void add_agent(RobotId id);
  // The robot's body (fills the agent's TRF when add_agent came first).
  void add_robot(RobotId id, const robot::RobotModel& model);
  // After init: the meshes' matNum/matTeam become matNum<unum> and matLeft/matRight.
  void set_robot_team(RobotId id, protocol::Side side, int unum);
  void remove_robot(RobotId id);
  bool has_robot(RobotId id) const;  // an agent without body counts
  // The trainer's selected player: its selection marker (the matSelect cylinder) becomes visible; an
  // update announces the change once. nullopt clears the selection.
  void select_robot(std::optional<RobotId> id);
  std::size_t robot_count() const { return robots_.size(); }

  // The game predicates (time, half, scores, play mode index, team names, pass-mode waits, new fouls).
  // The parameters and play_modes lists come from the data. new_fouls are cleared after each message.
  protocol::MonitorGameState& game() { return game_; }
  const protocol::MonitorGameState& game() const { return game_; }

  void request_full_state() { full_pending_ = true; }
  bool full_state_pending() const { return full_pending_; }

  // The next message for the poses given: a full state when pending, else an update.
  std::string next_message(const Eigen::Isometry3d& ball, const BodyPose& pose);
  // Same, with the poses of a World.
  std::string next_message(const World& world);

  // The scene as it would be written now (for tests and tools).
  const std::vector<protocol::MonitorSceneNode>& scene() const { return scene_; }

 private:
  struct Robot {
    RobotId id = 0;
    int type = 0;
    protocol::Side side = protocol::Side::None;
    int unum = 0;
    bool has_body = false;
    bool selected = false;
    bool selection_changed = false;
    std::vector<std::size_t> bodies;          // model body index of each body TRF, in order
    std::vector<MonitorBodyVisuals> visuals;  // the entries of this type, with {type} substituted
    bool announce = true;  // its meshes still owe rcssserver3d's first (setVisible v) in an update
  };
  void rebuild();
  protocol::MonitorSceneNode robot_node(const Robot& r) const;
  void set_poses(const Eigen::Isometry3d& ball, const BodyPose& pose);
  void flag_visibility(bool static_part, bool robots);

  MonitorSceneData data_;
  protocol::MonitorGameState game_;
  std::vector<Robot> robots_;
  std::vector<protocol::MonitorSceneNode> scene_;
  protocol::MonitorWriter writer_;
  bool full_pending_ = true;
  bool announce_static_ = true;
};

}  // namespace kicklab::sim
