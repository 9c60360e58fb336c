#include "agent/motion/joint_control.hpp"

#include <algorithm>

namespace kicklab::agent {

namespace {

// The per-joint key when the parameter files declare it, else the shared one.
double gain(const Parameters& params, const std::string& effector, std::string_view term) {
  const std::string specific = "joint_control." + effector + "." + std::string(term);
  if (params.has(specific)) return params.get(specific);
  return params.get("joint_control." + std::string(term));
}

}  // namespace

JointController::JointController(const robot::RobotModel& model, const Parameters& params) : model_(model) {
  const std::size_t n = model.joints.size();
  for (const auto& j : model.joints) {
    kp_.push_back(gain(params, j.effector, "kp"));
    ki_.push_back(gain(params, j.effector, "ki"));
    kd_.push_back(gain(params, j.effector, "kd"));
  }
  integral_.assign(n, 0.0);
  previous_error_.assign(n, 0.0);
  has_previous_.assign(n, false);
  out_.assign(n, 0.0);
}

void JointController::reset() {
  std::fill(integral_.begin(), integral_.end(), 0.0);
  std::fill(previous_error_.begin(), previous_error_.end(), 0.0);
  std::fill(has_previous_.begin(), has_previous_.end(), false);
}

const std::vector<double>& JointController::control(const JointRequest& request,
                                                    const std::vector<double>& angles, double dt) {
  for (std::size_t j = 0; j < out_.size(); ++j) {
    const bool active =
        j < request.active.size() && request.active[j] && j < request.target.size() && j < angles.size();
    if (!active) {
      out_[j] = 0.0;
      integral_[j] = 0.0;
      has_previous_[j] = false;
      continue;
    }
    const auto& spec = model_.joints[j];
    // A target beyond the joint's stop can never be reached: aim at the stop instead of pushing into it.
    const double target = std::clamp(request.target[j], spec.min_angle, spec.max_angle);
    const double e = target - angles[j];
    double derivative = 0.0;
    if (dt > 0.0) {
      integral_[j] += e * dt;
      // Anti-windup: the integral term alone never asks for more than the motor's speed, so a joint held
      // off its target (a leg on the ground) does not store error that later drives it past the target.
      if (ki_[j] > 0.0) {
        const double limit = spec.max_speed / ki_[j];
        integral_[j] = std::clamp(integral_[j], -limit, limit);
      }
      if (has_previous_[j]) derivative = (e - previous_error_[j]) / dt;
    }
    previous_error_[j] = e;
    has_previous_[j] = true;
    const double scale = j < request.scale.size() ? request.scale[j] : 1.0;
    const double feedforward = j < request.velocity.size() ? request.velocity[j] : 0.0;
    const double v = scale * (kp_[j] * e + ki_[j] * integral_[j] + kd_[j] * derivative) + feedforward;
    out_[j] = std::clamp(v, -spec.max_speed, spec.max_speed);
  }
  return out_;
}

}  // namespace kicklab::agent
