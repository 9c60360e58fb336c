#pragma once
// A robot model as immutable data (loaded from data/robots/*.toml), separate from any simulation or agent
// state, the way MuJoCo splits mjModel from mjData. The simulator builds ODE bodies from it; the agent uses
// the same model for forward kinematics and inverse kinematics, so there is one copy of the geometry.
//
// Frames: the robot frame is rcssserver3d's: x = right, y = forward, z = up, with the robot upright and
// every joint at 0. Positions are relative to the torso centre.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace kicklab::robot {

enum class ShapeKind { Box, Sphere, Capsule };

// Shape of a body: its collider (if it has one) and the mass distribution ODE derives from it
// (dMassSetBoxTotal / SphereTotal / CapsuleTotal, as rcssserver3d does).
struct Shape {
  ShapeKind kind = ShapeKind::Box;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // Box: full edge lengths x, y, z
  double radius = 0.0;                                 // Sphere, Capsule
  double length = 0.0;                                 // Capsule: cylinder length (axis = z)
};

struct BodySpec {
  std::string name;  // "torso", "neck", "head", "rshoulder", ..., "rfoot", "rtoe"
  Shape shape;
  double mass = 0.0;                                   // kg
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre, relative to the torso centre
  bool has_collider = false;                           // collides with ground, ball, other robots, goals
  // Joints (indices into RobotModel::joints) the referee freezes when this box is in a self-collision
  // (rcssserver3d's addSCFreezeJointEffName: the effectors of the box's limb). Empty for most bodies.
  std::vector<std::size_t> freeze_joints;
};

struct JointSpec {
  std::string perceptor;                             // "hj1", "rlj3", ... (the HJ perceptor name)
  std::string effector;                              // "he1", "rle3", ... (the hinge effector name)
  std::size_t parent = 0;                            // body index
  std::size_t child = 0;                             // body index (ODE body1, as in the RSG files)
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // relative to the torso centre
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   // unit vector in the robot frame
  double min_angle = 0.0;                            // rad
  double max_angle = 0.0;                            // rad
  double max_speed = 0.0;                            // rad/s: effector values are clamped to +-max_speed
  double max_force = 0.0;                            // N m: ODE dParamFMax
};

// Parameters every hinge shares (hingejoint.rsg).
struct HingeParams {
  double cfm = 1e-8;
  double stop_cfm = 1e-8;
  double stop_erp = 0.8;
  double fudge_factor = 1e-5;
  double bounce = 1.0;
};

// A foot (or toe) force-resistance perceptor: FRP rf, lf, rf1, lf1.
struct ForceSensorSpec {
  std::string name;
  std::size_t body = 0;
};

// The order of the joint and force perceptors inside a perception message (after HJ hj1/hj2 comes See,
// then arms, legs with FRP interleaved; see rcssserver3d.md 2.3).
struct PerceptorSlot {
  enum class Kind { Joint, Force, Vision } kind = Kind::Joint;
  std::size_t index = 0;  // into joints or force_sensors (unused for Vision)
};

// A body part other players see in vision: (P (team T) (id N) (head (pol ...)) ...).
struct VisiblePart {
  std::string name;  // "head", "rlowerarm", "llowerarm", "rfoot", "lfoot"
  std::size_t body = 0;
};

struct RobotModel {
  int type = 0;                   // heterogeneous type 0..4
  std::string name;               // e.g. "nao_type0"
  std::vector<BodySpec> bodies;   // bodies[0] is the torso
  std::vector<JointSpec> joints;  // in rcssserver3d's perceptor order
  std::vector<ForceSensorSpec> force_sensors;
  std::vector<PerceptorSlot> message_order;
  std::vector<VisiblePart> visible_parts;
  std::size_t camera_body = 0;  // vision is taken at this body's centre (the head)
  HingeParams hinge;
  // Body pairs the referee's geometric self-collision test skips (thigh-torso, shank-thigh, foot-shank,
  // toe-foot). ODE itself never collides two parts of one robot.
  std::vector<std::array<std::size_t, 2>> no_self_collision;
  double linear_drag = 0.01;   // F = -linear_drag * v on every body, each step
  double angular_drag = 0.01;  // tau = -angular_drag * w

  // Index of a joint by perceptor or effector name; npos when unknown.
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t joint_by_perceptor(std::string_view name) const;
  std::size_t joint_by_effector(std::string_view name) const;
  std::size_t body_by_name(std::string_view name) const;
  // Index of a force sensor (FRP) by name ("rf", "lf1"); npos when unknown.
  std::size_t force_sensor_by_name(std::string_view name) const;
  double total_mass() const;
};

// A model file is wrong: names the file and what is wrong in it (key, value).
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads a model file (TOML, format in data/robots/nao_type0.toml). Unknown keys, values of the wrong type,
// missing required keys and references to unknown bodies, joints or sensors are ModelErrors naming the
// file and the key path ("joints[3].child"). Joint limits are in degrees in the file (min_deg, max_deg)
// and radians here; axes are normalized.
RobotModel load_robot_model(const std::filesystem::path& file);

// The Nao of heterogeneous type 0..4 from data/robots/ (KICKLAB_DATA_DIR unless data_dir is given).
RobotModel load_nao(int type, const std::filesystem::path& data_dir = {});

}  // namespace kicklab::robot
