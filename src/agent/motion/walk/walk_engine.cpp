#include "agent/motion/walk/walk_engine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot/leg_ik.hpp"

namespace kicklab::agent::walk {
namespace {

constexpr double kGravity = 9.80665;  // m/s^2, the pendulum's (and the simulator's) g

// 0 before `start`, 1 after start + length, a raised cosine between: starts and ends with zero velocity.
double raised_cosine(double tau, double start, double length) {
  const double u = std::clamp((tau - start) / length, 0.0, 1.0);
  return 0.5 * (1.0 - std::cos(std::numbers::pi * u));
}

// The swing's progress over its window [start, start + length]: a blend of the raised cosine (shape 0) and
// constant speed (shape 1); 0 before the window, 1 after it.
double swing_progress(double tau, double start, double length, double shape) {
  const double u = std::clamp((tau - start) / length, 0.0, 1.0);
  return (1.0 - shape) * raised_cosine(tau, start, length) + shape * u;
}

// The pendulum's lean toward the stance foot as a fraction of shift_amount: (cosh(kT/2) - cosh(ks)) /
// (cosh(kT/2) - 1), written with sinh products so that a small kT does not cancel to 0/0.
double pendulum_lean(double tau, double phase_length, double walk_height) {
  const double k = std::sqrt(kGravity / walk_height);
  const double s = (tau - 0.5) * phase_length;
  const double half = 0.5 * phase_length;
  const double a = std::sinh(0.5 * k * (half + s));
  const double b = std::sinh(0.5 * k * (half - s));
  const double c = std::sinh(0.25 * k * phase_length);
  return a * b / (c * c);
}

double crop(double value, double limit) {
  const double bound = std::abs(limit);
  return std::clamp(value, -bound, bound);
}

}  // namespace

WalkGeometry walk_geometry(const robot::RobotModel& model) {
  const auto joints = robot::leg_joints(model, robot::LegSide::Left);
  constexpr std::size_t kHipPitch = 2;  // le3
  constexpr std::size_t kAnkleRoll = 5;  // le6, whose child is the foot
  WalkGeometry geometry;
  geometry.hip_x = std::abs(model.joints[joints[kHipPitch]].anchor.x());
  geometry.hip_z = model.joints[joints[kHipPitch]].anchor.z();
  geometry.foot_y = model.bodies[model.joints[joints[kAnkleRoll]].child].position.y();
  return geometry;
}

WalkEngine::WalkEngine(const WalkParams& params, const WalkGeometry& geometry) : geometry_(geometry) {
  set_params(params);
}

void WalkEngine::set_params(const WalkParams& params) {
  validate_walk_params(params, "WalkEngine");
  params_ = params;
}

void WalkEngine::smooth_steps(const WalkRequest& request) {
  // Spec 2.3: slow down as the COM error goes from the normal to the acceptable limit.
  const double e = std::clamp((std::abs(request.com_error) - params_.max_normal_com_error) /
                                  (params_.max_acceptable_com_error - params_.max_normal_com_error),
                              0.0, 1.0);
  const double slow = 1.0 - 2.0 * e / (1.0 + e);
  const double target_forward = std::clamp(request.forward, -1.0, 1.0) * params_.max_step_size_x * slow;
  const double target_side = std::clamp(request.side, -1.0, 1.0) * params_.max_step_size_y * slow;
  const double target_turn = std::clamp(request.turn, -1.0, 1.0) * params_.max_step_size_angle * slow;
  step_forward_ = crop(step_forward_ + params_.pid_step_size_x * (target_forward - step_forward_),
                       params_.max_step_size_x);
  step_side_ = crop(step_side_ + params_.pid_step_size_y * (target_side - step_side_), params_.max_step_size_y);
  step_turn_ = crop(step_turn_ + params_.pid_step_size_rot * (target_turn - step_turn_),
                    params_.max_step_size_angle);
}

bool WalkEngine::steps_small() const {
  const double f = params_.stop_step_fraction;
  return std::abs(step_forward_) <= f * std::abs(params_.max_step_size_x) &&
         std::abs(step_side_) <= f * std::abs(params_.max_step_size_y) &&
         std::abs(step_turn_) <= f * std::abs(params_.max_step_size_angle);
}

void WalkEngine::start_phase() {
  swing_start_ = left_swing_ ? left_ : right_;
  stance_start_ = left_swing_ ? right_ : left_;
}

Eigen::Isometry3d WalkEngine::foot_pose(const Foot& foot, bool left, double lift, double pitch,
                                        double shift) const {
  const double side = left ? -0.5 * params_.foot_separation : 0.5 * params_.foot_separation;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(
      side - foot.left + shift,
      geometry_.foot_y + foot.forward + params_.fwd_offset - step_forward_ * params_.fwd_offset_factor,
      geometry_.hip_z - params_.walk_height + lift);
  // The leg's side angle (its hip roll): the pitch is about the x axis rolled by it.
  const Eigen::Vector3d& at = pose.translation();
  const double hip_x = left ? -geometry_.hip_x : geometry_.hip_x;
  const double leg_roll = std::atan2(hip_x - at.x(), geometry_.hip_z - at.z());
  const Eigen::AngleAxisd roll(leg_roll, Eigen::Vector3d::UnitY());
  pose.linear() = (Eigen::AngleAxisd(foot.yaw, Eigen::Vector3d::UnitZ()) * roll *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) * roll.inverse())
                      .toRotationMatrix();
  return pose;
}

WalkOutput WalkEngine::step(const WalkRequest& request, double dt) {
  const bool zero_request = request.forward == 0.0 && request.side == 0.0 && request.turn == 0.0;
  WalkOutput out;
  const auto stand = [&] {
    walking_ = false;
    tau_ = 0.0;
    step_forward_ = step_side_ = step_turn_ = 0.0;
    left_ = right_ = Foot{};
    out.left_foot = foot_pose(left_, true, 0.0, 0.0, 0.0);
    out.right_foot = foot_pose(right_, false, 0.0, 0.0, 0.0);
    return out;
  };
  if (!walking_) {
    if (zero_request) return stand();
    walking_ = true;
    tau_ = 0.0;
    // The first swing leg is the one that leads: the turning side, else the side stepped to, else left.
    left_swing_ = request.turn != 0.0 ? request.turn > 0.0 : request.side >= 0.0;
    start_phase();
  }
  smooth_steps(request);
  const double advance = dt / params_.phase_length;
  tau_ += advance;
  if (tau_ >= 1.0) {
    tau_ = std::fmod(tau_, 1.0);
    if (zero_request && steps_small()) return stand();
    left_swing_ = !left_swing_;
    start_phase();
  }
  Foot& swing = left_swing_ ? left_ : right_;
  Foot& stance = left_swing_ ? right_ : left_;

  // Stance: the torso moves over it by one step per phase; its yaw relaxes to 0, turning the torso.
  stance.forward -= step_forward_ * advance;
  stance.left -= step_side_ * advance;
  const double moving = swing_progress(tau_, params_.fraction_still, params_.fraction_moving, params_.swing_shape);
  const double old_yaw = stance.yaw;
  stance.yaw = stance_start_.yaw * (1.0 - moving);

  // Swing: forward to half a step ahead; sideways out by a step if it leads, else back to its place; yaw
  // open by the turn step if it is the turning side, else closed.
  const bool leads_side = left_swing_ ? step_side_ > 0.0 : step_side_ < 0.0;
  const bool turning_side = left_swing_ ? step_turn_ > 0.0 : step_turn_ < 0.0;
  const Foot target{0.5 * step_forward_, leads_side ? step_side_ : 0.0, turning_side ? step_turn_ : 0.0};
  swing.forward = swing_start_.forward + (target.forward - swing_start_.forward) * moving;
  swing.left = swing_start_.left + (target.left - swing_start_.left) * moving;
  swing.yaw = swing_start_.yaw + (target.yaw - swing_start_.yaw) * moving;

  const double in_air = std::clamp((tau_ - params_.fraction_on_ground) / params_.fraction_in_air, 0.0, 1.0);
  const double lift = params_.step_height * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * in_air));
  const double pitch = params_.swing_ankle_offset * std::sin(std::numbers::pi * in_air);

  // The torso leans toward the stance foot: the feet move the other way relative to it.
  const double lean = params_.shift_amount * pendulum_lean(tau_, params_.phase_length, params_.walk_height);
  const double feet_dx = left_swing_ ? -lean : lean;  // left stance = torso toward -x = feet toward +x

  out.left_foot = foot_pose(left_, true, left_swing_ ? lift : 0.0, left_swing_ ? pitch : 0.0, feet_dx);
  out.right_foot = foot_pose(right_, false, left_swing_ ? 0.0 : lift, left_swing_ ? 0.0 : pitch, feet_dx);
  out.groin = -std::max(std::max(left_.yaw, 0.0), std::max(-right_.yaw, 0.0));
  out.odometry_translation = Eigen::Vector2d(-step_side_ * advance, step_forward_ * advance);
  out.odometry_rotation = old_yaw - stance.yaw;
  out.walking = true;
  out.left_swing = left_swing_;
  out.phase = tau_;
  out.step_forward = step_forward_;
  out.step_side = step_side_;
  out.step_turn = step_turn_;
  out.shift = lean;
  out.swing_height = lift;
  return out;
}

}  // namespace kicklab::agent::walk
