#include "sim/field_obstacles.hpp"

namespace kicklab::sim {

std::vector<ObstacleBox> field_obstacle_boxes(const FieldSpec& f) {
  // goal.rsg, in the goal-local frame (origin at the goal centre, +x through the opening into the field):
  // posts 0.04 thick beside the opening, a back wall 0.04 thick, a crossbar 0.04 thick on top.
  constexpr double t = 0.04;
  const double d = f.goal_depth, w = f.goal_width, h = f.goal_height;
  const std::vector<ObstacleBox> local = {
      {{0.0, w / 2 + t / 2, 0.0}, {d, t, h}},
      {{0.0, -(w / 2 + t / 2), 0.0}, {d, t, h}},
      {{-(d / 2 - t / 2), 0.0, 0.0}, {t, w, h}},
      {{0.0, 0.0, h / 2 + t / 2}, {d, w + 2 * t, t}},
  };
  std::vector<ObstacleBox> boxes;
  const double centre_x = f.length / 2 + d / 2;  // 15.3
  for (double side : {-1.0, 1.0}) {  // the right goal is the left one turned by 180 degrees
    for (const ObstacleBox& b : local) {
      boxes.push_back({{side * centre_x - side * b.centre.x(), -side * b.centre.y(), h / 2 + b.centre.z()},
                       b.size});
    }
  }
  // Outer walls (naosoccersim.rb): 1 m thick at x = +-(length/2 + 9.99), y = +-(width/2 + 15); long enough to
  // close the area, 1 m high.
  const double wx = f.length / 2 + 9.99, wy = f.width / 2 + 15.0;
  boxes.push_back({{wx, 0.0, 0.5}, {1.0, 2 * wy + 1.0, 1.0}});
  boxes.push_back({{-wx, 0.0, 0.5}, {1.0, 2 * wy + 1.0, 1.0}});
  boxes.push_back({{0.0, wy, 0.5}, {2 * wx + 1.0, 1.0, 1.0}});
  boxes.push_back({{0.0, -wy, 0.5}, {2 * wx + 1.0, 1.0, 1.0}});
  return boxes;
}

}  // namespace kicklab::sim
