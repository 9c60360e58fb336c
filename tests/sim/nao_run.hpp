#pragma once
// A World with one Nao placed the way rcssserver3d beams it: torso at (x, y, AgentRadius), facing +x.
#include <cmath>
#include <numbers>

#include "robot/model.hpp"
#include "sim/world.hpp"

namespace kicklab::sim::testing {

struct NaoRun {
  explicit NaoRun(PhysicsMode mode = PhysicsMode::Exact, int type = 0, Eigen::Vector2d xy = {-5.0, 0.0})
      : spec(make_spec(mode)), world(spec, 1), model(robot::load_nao(type)) {
    // Left team, beam rot 0: facing +x, i.e. yaw -90 degrees from the robot's own +y forward.
    id = world.add_robot(model, {xy.x(), xy.y(), spec.agents.agent_radius}, -std::numbers::pi / 2);
  }
  static SimSpec make_spec(PhysicsMode mode) {
    SimSpec s = default_sim_spec();
    s.physics.mode = mode;
    return s;
  }
  // One cycle with every joint commanded to 0 rad/s except the given ones (as the recording's agent did).
  void step_zero() {
    for (std::size_t j = 0; j < model.joints.size(); ++j) world.set_joint_velocity(id, j, 0.0);
    world.step();
  }
  double torso_z() const { return world.torso_pose(id).translation().z(); }
  // Angle between the torso's z axis and world z, degrees.
  double tilt_deg() const {
    const Eigen::Vector3d z = world.torso_pose(id).linear().col(2);
    return std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
  }

  SimSpec spec;
  World world;
  robot::RobotModel model;
  RobotId id = 0;
};

}  // namespace kicklab::sim::testing
