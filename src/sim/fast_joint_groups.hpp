#pragma once
// PhysicsMode::Fast builds the robot with fewer ODE bodies and constraint rows where that is physically
// equivalent: a chain of hinges through mass-only spheres that all turn about one centre (hip yaw-pitch,
// roll, pitch; shoulder pitch, roll; elbow yaw, roll) becomes one joint between the chain's first parent and
// last child (ODE ball for three hinges, universal for two) plus an angular motor, with the spheres' mass
// lumped into the child. The spheres sit exactly on the joint centre, so lumping them moves no mass; only
// their ~3e-6 kg m^2 of rotational inertia changes owner. ODE's dWorldStep cost grows about with the cube of
// the rows per island: 6 rows replace 18 (hip) and 12 (shoulder, elbow).
//
// This file holds the ODE-free part: which hinges form a group, and the kinematics that turn the relative
// rotation of the two ends back into the hinge angles rcssserver3d's HJ perceptors report.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "robot/model.hpp"

namespace kicklab::sim {

struct JointGroupPlan {
  std::vector<std::size_t> joints;  // model joint indices, parent end first (2 or 3)
  std::size_t parent = 0;           // body the first hinge hangs from
  std::size_t child = 0;            // body the last hinge moves
  std::vector<std::size_t> lumped;  // the mass-only bodies between them, parent end first
};

// Groups of 2 hinges with perpendicular axes, or 3 with the middle axis perpendicular to both others,
// sharing one anchor through mass-only spheres centred on it (the ankle's, 5 mm apart, count as one: the
// merged joint turns about the first hinge's anchor). Hinges in no group stay hinges.
std::vector<JointGroupPlan> plan_joint_groups(const robot::RobotModel& model);

// Hinge angles of a group from R = R_parent^T R_child = Rot(a0, q0) Rot(a1, q1) [Rot(a2, q2)], axes in the
// robot frame (every body has the same orientation at the zero pose). For three axes the middle angle has
// two solutions; the one nearest `previous` is taken (the joint limits keep them ~90 degrees apart).
void group_angles(const Eigen::Matrix3d& r, const std::vector<Eigen::Vector3d>& axes, const double* previous,
                  double* out);

// World axes of the group's hinges at angles q: the first is fixed in the parent, the last in the child.
void group_world_axes(const Eigen::Matrix3d& parent_rotation, const std::vector<Eigen::Vector3d>& axes,
                      const double* q, Eigen::Vector3d* out);

// The dual basis b_j (b_j . a_k = delta_jk, b_j in the span of the a's): a relative angular velocity w has
// hinge rates q_j' = w . b_j, and a torque sum(lambda_j b_j) has generalized hinge torques lambda_j. A motor
// row along b_j therefore drives and limits exactly one hinge, as the hinge chain's own motor does.
void dual_basis(const Eigen::Vector3d* a, std::size_t k, Eigen::Vector3d* b);

}  // namespace kicklab::sim
