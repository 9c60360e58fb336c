#pragma once
// Forward kinematics of a RobotModel: the pose of every body for given joint angles, in the robot frame
// (the torso's frame: x = right, y = forward, z = up, origin at the torso centre). The agent uses it to
// know where its feet and camera are; the simulator uses it to build a robot in a posture.
//
// Angle convention = ODE's dJointGetHingeAngle with body1 = the child: a positive angle turns the child
// about the joint axis (right-hand rule) relative to the parent. So hj1 > 0 turns the head to the left,
// rlj3 > 0 swings the thigh forward and rlj4 < 0 bends the knee (rcssserver3d's ranges).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

#include "robot/model.hpp"

namespace kicklab::robot {

// Pose of one body: a point p given in the body's local frame (origin at the body centre, axes parallel
// to the robot frame when every joint is 0) is at pose * p in the robot frame.
using BodyPoses = std::vector<Eigen::Isometry3d>;

// Joints ordered so that each joint's parent body is the torso or the child of an earlier joint.
// load_robot_model guarantees such an order exists (the bodies form a tree rooted at the torso).
std::vector<std::size_t> kinematic_order(const RobotModel& model);

// Poses of every body (model.bodies order) for joint angles in rad (model.joints order; must have
// model.joints.size() entries). The torso's pose is the identity.
BodyPoses forward_kinematics(const RobotModel& model, std::span<const double> joint_angles);
// The same into `poses` (resized; its storage is reused from call to call).
void forward_kinematics(const RobotModel& model, std::span<const double> joint_angles, BodyPoses& poses);

// Anchor and axis of a joint in the robot frame for the given body poses.
struct JointFrame {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
};
JointFrame joint_frame(const RobotModel& model, const BodyPoses& poses, std::size_t joint);

// The lowest z (robot frame) of any collider shape for the given poses: -0.385 for type 0 at zero
// angles (the soles). Placing the torso at -lowest_collider_z puts the robot on the ground.
double lowest_collider_z(const RobotModel& model, const BodyPoses& poses);

}  // namespace kicklab::robot
