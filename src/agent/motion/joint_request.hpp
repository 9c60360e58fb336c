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
  void resize(std::size_t joints) {
    target.resize(joints, 0.0);
    scale.resize(joints, 1.0);
    active.resize(joints, false);
  }
};

}  // namespace kicklab::agent
