#pragma once
// What the motion layer asks of the joints each cycle: a target angle and a speed scale per joint (model
// order). The joint controller turns it into hinge velocities.
#include <string_view>
#include <vector>

namespace kicklab::agent {

struct JointRequest {
  static constexpr std::string_view kName = "JointRequest";
  std::vector<double> target;  // rad, RobotModel::joints order
  std::vector<double> scale;   // multiplies the controller's gains (skill files' setscale); 1 by default
  std::vector<bool> active;    // false: the joint gets velocity 0 (held by its motor)
  // Feed-forward velocity added to the controller's output (rad/s): a trajectory's own rate (the walk's);
  // 0 for skills and the stand.
  std::vector<double> velocity;
  void resize(std::size_t joints) {
    velocity.resize(joints, 0.0);
    target.resize(joints, 0.0);
    scale.resize(joints, 1.0);
    active.resize(joints, false);
  }
};

}  // namespace kicklab::agent
