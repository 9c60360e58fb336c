#pragma once
// The physical world: ODE bodies for the field, goals, ball and robots, stepped one 20 ms cycle at a time.
// It knows nothing of teams, play modes or the network: the server and the referee drive it. Robot models
// come from robot::RobotModel (immutable); this class holds only state.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "robot/model.hpp"
#include "sim/spec.hpp"

namespace kicklab::sim {

using RobotId = std::size_t;  // stable for a robot's lifetime; ids are not reused within one World

struct ForceReading {
  // FRP is sent only while in contact. While the robot is asleep (auto-disabled) and the body still touches
  // the ground or a goal/wall, touching stays true with the last awake force and centre, as rcssserver3d.
  bool touching = false;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // force-weighted contact centre, body-local frame
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // summed contact force (N), body-local frame
};

// What a robot's perceptors read after a step, in SI units (the protocol layer converts to degrees).
struct RobotSensors {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // torso angular velocity, torso-local, rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // (v - v_prev)/dt - g, torso-local, m/s^2
  std::vector<double> joint_angles;                 // rad, in the model's joint order
  std::vector<ForceReading> forces;                 // in the model's force_sensors order
};

// A contact seen in the last step that the referee cares about.
struct ContactEvent {
  enum class Other { Ball, Robot, Ground, Obstacle } other = Other::Ground;
  RobotId robot = 0;
  std::size_t body = 0;
  RobotId other_robot = 0;  // when other == Robot
};

class World {
 public:
  World(SimSpec spec, std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const SimSpec& spec() const;
  double time() const;  // simulated seconds since construction

  // Robots. A new robot is built upright with every joint at 0 and its torso at torso_position, facing
  // yaw (rad about world z; 0 = the robot's forward axis +y along world +y, as rcssserver3d's RSG builds it).
  // Its accelerometer reads 0 after the first step (no previous velocity yet). rcssserver3d builds the robot
  // (at (0, -1, 1.5)) one cycle before the agent's first percept; reproducing types.txt's ACC 0.00 0.01
  // 29.42 0.00 9.81 needs that step, then init = place_robot(BeforeAccelSample), beam = AfterAccelSample
  // (tests/sim/types_test.cpp does exactly this).
  RobotId add_robot(const robot::RobotModel& model, const Eigen::Vector3d& torso_position, double yaw = 0.0);
  void remove_robot(RobotId id);
  bool has_robot(RobotId id) const;
  std::vector<RobotId> robots() const;
  const robot::RobotModel& model(RobotId id) const;

  // Hinge effector: target velocity in rad/s, clamped to +-max_speed; ignored (returns false) when the joint
  // angle is not strictly inside its stops, as rcssserver3d does. Persists until changed. An accepted command
  // (zero too) wakes the joint's two bodies if ODE had auto-disabled them.
  bool set_joint_velocity(RobotId id, std::size_t joint, double rad_per_s);

  // beam / trainer move: the whole robot is moved rigidly, torso upright with absolute yaw (rad about world
  // z, same convention as add_robot), all velocities zeroed. A sleeping robot is not woken (it hangs where
  // it is put, as in rcssserver3d).
  void place_robot(RobotId id, const Eigen::Vector3d& torso_position, double yaw);
  // rcssserver3d samples the accelerometer ((v - v_prev)/dt - g) at the start of each step, in
  // PrePhysicsUpdate. A trainer command or an init move happens before that sample, so the next ACC already
  // sees the zeroed velocity (BeforeAccelSample, what place_robot does). A queued beam runs after the
  // sample, so the next ACC still sees the old velocity and the one after it sees the jump
  // (AfterAccelSample): free fall -> beam gives 0.00, then 9.81... as recorded in types.txt.
  enum class MoveTiming { BeforeAccelSample, AfterAccelSample };
  void place_robot(RobotId id, const Eigen::Vector3d& torso_position, double yaw, MoveTiming timing);
  // trainer pos: translate rigidly keeping the orientation, zero velocities, do not wake a sleeping robot.
  void translate_robot(RobotId id, const Eigen::Vector3d& torso_position);

  Eigen::Isometry3d body_pose(RobotId id, std::size_t body) const;  // world frame
  Eigen::Isometry3d torso_pose(RobotId id) const;
  Eigen::Vector3d torso_velocity(RobotId id) const;
  bool robot_enabled(RobotId id) const;  // false while every body of it is auto-disabled (asleep)
  double joint_angle(RobotId id, std::size_t joint) const;  // rad, now (not as of the last step)
  const RobotSensors& sensors(RobotId id) const;            // as of the last step

  // Ball.
  void set_ball_position(const Eigen::Vector3d& p);  // wakes it; velocities unchanged (trainer ball pos)
  void set_ball_velocity(const Eigen::Vector3d& v);  // also zeroes the angular velocity; does not wake it
  void set_ball_angular_velocity(const Eigen::Vector3d& w);
  Eigen::Vector3d ball_angular_velocity() const;
  bool ball_enabled() const;  // false while ODE has it auto-disabled (asleep)
  Eigen::Vector3d ball_position() const;
  Eigen::Vector3d ball_velocity() const;
  Eigen::Isometry3d ball_pose() const;

  // One cycle: accelerometer sample, drag, collision, dWorldStep, then the other sensors. PhysicsMode::Fast
  // steps the same way, with each robot built from fewer ODE bodies and constraint rows (hinge chains that
  // turn about one centre merged into one joint with per-hinge motors, mass-only spheres lumped; see
  // fast_joint_groups.hpp) and motor torque bounds dropped while far from them (redone if one overshoots):
  // joint angles, stops, effector rules and body poses per model body as in Exact.
  void step();
  const std::vector<ContactEvent>& contacts() const;  // of the last step

  // Wall-clock seconds spent inside ODE's step function (dWorldStep) since construction.
  double ode_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kicklab::sim
