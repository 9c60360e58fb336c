#pragma once
// Synthetic perceptions for the world model's unit tests: an upright robot (every joint 0 but the head
// yaw) at a known team-frame pose of the left team, with rcssserver3d's vision computed by the simulator's
// own vision code (sim/vision.hpp, noise off unless asked), so the tests check the agent's geometry against
// the server's.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include "agent/core/parameters.hpp"
#include "protocol/perception.hpp"
#include "robot/kinematics.hpp"
#include "robot/model.hpp"
#include "sim/spec.hpp"
#include "sim/vision.hpp"

namespace kicklab::agent_test {

struct SyntheticPose {
  double x = 0.0, y = 0.0, heading = 0.0;  // team frame (left team: the field frame), rad
  double head_yaw = 0.0;                    // hj1, rad
  double pitch = 0.0, roll = 0.0;           // torso tilt about its x (right) and y (forward) axes, rad
};

class SyntheticWorld {
 public:
  explicit SyntheticWorld(int type = 0, bool noise = false, std::uint64_t seed = 1)
      : model_(robot::load_nao(type)), spec_(sim::default_sim_spec()), rng_(seed) {
    spec_.vision.noise = noise;
    perceptor_ = noise ? sim::VisionPerceptor(spec_.vision, rng_) : sim::VisionPerceptor(spec_.vision);
  }
  const robot::RobotModel& model() const { return model_; }

  // The camera's world pose for a pose (the torso upright on the ground).
  Eigen::Isometry3d camera(const SyntheticPose& pose) const {
    std::vector<double> q(model_.joints.size(), 0.0);
    q[model_.joint_by_perceptor("hj1")] = pose.head_yaw;
    const robot::BodyPoses poses = robot::forward_kinematics(model_, q);
    const Eigen::Matrix3d r = rotation(pose);
    // Standing on the lower sole centre (the point the agent measures its height from).
    double lowest = 0.0;
    for (const char* foot : {"lfoot", "rfoot"}) {
      const std::size_t b = model_.body_by_name(foot);
      const double half = model_.bodies[b].shape.box_size.z() / 2.0;
      lowest = std::min(lowest, (r * (poses[b] * Eigen::Vector3d(0.0, 0.0, -half))).z());
    }
    const Eigen::Isometry3d torso = Eigen::Translation3d(pose.x, pose.y, -lowest) * Eigen::Isometry3d(r);
    return torso * poses[model_.camera_body];
  }

  // The torso's world rotation: heading, then pitch about its right axis and roll about its forward axis.
  static Eigen::Matrix3d rotation(const SyntheticPose& pose) {
    return (Eigen::AngleAxisd(pose.heading - std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pose.pitch, Eigen::Vector3d::UnitX()) *
            Eigen::AngleAxisd(pose.roll, Eigen::Vector3d::UnitY()))
        .toRotationMatrix();
  }

  // One perception at server time `time`, with vision when `see`, the ball at `ball` (field frame).
  protocol::Perception perceive(const SyntheticPose& pose, double time, bool see = true,
                                std::optional<Eigen::Vector3d> ball = std::nullopt) {
    protocol::Perception p;
    p.time = time;
    protocol::GameStatePercept gs;
    if (first_) {
      gs.unum = 1;
      gs.team = protocol::Side::Left;
      first_ = false;
    }
    gs.play_mode = "PlayOn";
    gs.game_time = time;
    p.game_state = gs;
    p.gyro = protocol::VectorPercept{"torso", Eigen::Vector3d::Zero()};
    p.accel = protocol::VectorPercept{"torso", rotation(pose).transpose() * Eigen::Vector3d(0.0, 0.0, 9.81)};
    for (const robot::JointSpec& j : model_.joints) {
      const double a = j.perceptor == "hj1" ? pose.head_yaw * 180.0 / std::numbers::pi : 0.0;
      p.joints.push_back({j.perceptor, a});
    }
    if (see) {
      sim::VisionScene scene;
      for (const sim::NamedPoint& f : spec_.field.flags) scene.objects.push_back({f.name, f.position});
      if (ball) scene.objects.push_back({"B", *ball});
      scene.lines = spec_.field.lines;
      p.see = perceptor_.see(camera(pose), scene, rng_);
    }
    return p;
  }

 private:
  robot::RobotModel model_;
  sim::SimSpec spec_;
  std::mt19937_64 rng_;
  sim::VisionPerceptor perceptor_{sim::VisionSpec{}};
  bool first_ = true;
};

// The world model's own parameter file alone (other concerns' files are not needed here).
inline agent::Parameters world_parameters() {
  agent::Parameters p;
  p.declare_file(agent::agent_data_dir() / "defaults" / "world.toml");
  return p;
}

}  // namespace kicklab::agent_test
