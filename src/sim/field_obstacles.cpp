#include "sim/field_obstacles.hpp"

namespace kicklab::sim {

std::vector<ObstacleBox> field_obstacle_boxes(const FieldSpec& f) {
  std::vector<ObstacleBox> boxes;
  // The left goal sits at (-centre_x, 0, centre_z) as given; the right one is it turned by 180 degrees about
  // z.
  for (double side : {-1.0, 1.0}) {
    for (const BoxSpec& b : f.goal.colliders) {
      const Eigen::Vector3d c(side * f.goal.centre_x - side * b.position.x(), -side * b.position.y(),
                              f.goal.centre_z + b.position.z());
      boxes.push_back({c, b.size});  // axis-aligned either way: a half turn keeps the edge lengths
    }
  }
  for (const BoxSpec& w : f.walls) boxes.push_back({w.position, w.size});
  return boxes;
}

}  // namespace kicklab::sim
