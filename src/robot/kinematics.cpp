#include "robot/kinematics.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace kicklab::robot {

std::vector<std::size_t> kinematic_order(const RobotModel& model) {
  std::vector<std::size_t> order;
  order.reserve(model.joints.size());
  std::vector<bool> placed(model.bodies.size(), false);
  std::vector<bool> used(model.joints.size(), false);
  if (!placed.empty()) placed[0] = true;
  // Repeated passes: at most depth-of-tree passes; the Nao's perceptor order already is a valid order,
  // so the first pass places every joint.
  for (bool progress = true; progress && order.size() < model.joints.size();) {
    progress = false;
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      if (used[j] || !placed[model.joints[j].parent]) continue;
      used[j] = true;
      placed[model.joints[j].child] = true;
      order.push_back(j);
      progress = true;
    }
  }
  if (order.size() != model.joints.size()) {
    throw std::invalid_argument("robot model '" + model.name +
                                "': joints do not form a tree rooted at the torso");
  }
  return order;
}

void forward_kinematics(const RobotModel& model, std::span<const double> joint_angles, BodyPoses& poses) {
  if (joint_angles.size() != model.joints.size()) {
    throw std::invalid_argument("forward_kinematics: " + std::to_string(joint_angles.size()) +
                                " angles for " + std::to_string(model.joints.size()) + " joints of '" +
                                model.name + "'");
  }
  // First poses[b] holds the motion of body b: the map from zero-posture robot coordinates to current ones
  // for points fixed to b. The child of a joint moves as its parent, then turns about the (zero-posture)
  // anchor and axis. Then each motion is applied to the body's zero-posture centre.
  std::vector<Eigen::Isometry3d>& motion = poses;
  motion.assign(model.bodies.size(), Eigen::Isometry3d::Identity());
  for (const std::size_t j : kinematic_order(model)) {
    const JointSpec& joint = model.joints[j];
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.rotate(Eigen::AngleAxisd(joint_angles[j], joint.axis));
    turn.pretranslate(joint.anchor - turn.linear() * joint.anchor);  // about the anchor
    motion[joint.child] = motion[joint.parent] * turn;
  }
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    poses[b] = motion[b] * Eigen::Translation3d(model.bodies[b].position);
  }
}

BodyPoses forward_kinematics(const RobotModel& model, std::span<const double> joint_angles) {
  BodyPoses poses;
  forward_kinematics(model, joint_angles, poses);
  return poses;
}

JointFrame joint_frame(const RobotModel& model, const BodyPoses& poses, std::size_t joint) {
  const JointSpec& j = model.joints.at(joint);
  const Eigen::Isometry3d& child = poses.at(j.child);
  const Eigen::Vector3d& centre = model.bodies[j.child].position;
  return JointFrame{child * (j.anchor - centre), child.linear() * j.axis};
}

double lowest_collider_z(const RobotModel& model, const BodyPoses& poses) {
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const BodySpec& body = model.bodies[b];
    if (!body.has_collider) continue;
    const Eigen::Isometry3d& pose = poses.at(b);
    switch (body.shape.kind) {
      case ShapeKind::Box: {
        const Eigen::Vector3d half = body.shape.box_size / 2;
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d p((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                                  (corner & 4 ? 1 : -1) * half.z());
          lowest = std::min(lowest, (pose * p).z());
        }
        break;
      }
      case ShapeKind::Sphere:
        lowest = std::min(lowest, pose.translation().z() - body.shape.radius);
        break;
      case ShapeKind::Capsule: {
        const Eigen::Vector3d half_axis = pose.linear() * Eigen::Vector3d(0, 0, body.shape.length / 2);
        lowest = std::min(lowest, pose.translation().z() - std::abs(half_axis.z()) - body.shape.radius);
        break;
      }
    }
  }
  return lowest;
}

}  // namespace kicklab::robot
