#pragma once
// The fixed boxes that collide with the default contact surface (spec section 5), from FieldSpec: both
// goals' posts, back walls and crossbars, and the four outer walls. The ground plane is separate.
#include <Eigen/Core>
#include <vector>

#include "sim/spec.hpp"

namespace kicklab::sim {

struct ObstacleBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world frame, axis-aligned
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    // full edges
};

std::vector<ObstacleBox> field_obstacle_boxes(const FieldSpec& field);

}  // namespace kicklab::sim
