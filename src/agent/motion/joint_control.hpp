#pragma once
// Per-joint PID control: target angle -> hinge velocity command (rad/s), the hinge effector's value
// (rcssserver3d.md 2.5: the value is ODE's motor target velocity, clamped to the joint's max speed).
//   e = target - angle (rad);  v = scale * (kp * e + ki * sum(e * dt) + kd * (e - e_prev) / dt) + velocity
// (velocity: the request's feed-forward, the target's own rate, so a moving target is tracked without the
// P term's lag)
// clamped to +-max_speed of the model's joint. The target is first clamped to the joint's range (a stop
// cannot be passed, so the error is measured to the stop) and the integral to +-max_speed / ki. Gains from
// Parameters: "joint_control.kp", ".ki",
// ".kd" for every joint, overridden per joint by "joint_control.<effector>.kp" etc. when declared (e.g. the
// head). UT Austin Villa's P = 0.15 per degree is kp = 8.6 per radian.
#include <cstddef>
#include <string>
#include <vector>

#include "agent/core/parameters.hpp"
#include "agent/motion/joint_request.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

class JointController {
 public:
  JointController(const robot::RobotModel& model, const Parameters& params);
  // Velocities (rad/s, model order) for this cycle; `dt` = time since the previous call (0.02 s, more
  // when cycles were lost). Inactive joints get 0 and their integral is cleared.
  const std::vector<double>& control(const JointRequest& request, const std::vector<double>& angles,
                                     double dt);
  void reset();  // clears integrals and previous errors
  double kp(std::size_t joint) const { return kp_[joint]; }

 private:
  const robot::RobotModel& model_;
  std::vector<double> kp_, ki_, kd_;
  std::vector<double> integral_, previous_error_, out_;
  std::vector<bool> has_previous_;  // no derivative on a joint's first active cycle (no previous error)
};

}  // namespace kicklab::agent
