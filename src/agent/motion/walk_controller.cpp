#include "agent/motion/walk_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "agent/motion/skill.hpp"
#include "robot/leg_ik.hpp"

namespace kicklab::agent {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kMmPerM = 1000.0;
// The release averages the COM error over a 20-frame ring buffer before the slow-down.
constexpr std::size_t kComHistory = 20;
constexpr std::array<const char*, 4> kLeftArm = {"lae1", "lae2", "lae3", "lae4"};

std::size_t joint(const robot::RobotModel& model, std::string_view effector) {
  const std::size_t j = model.joint_by_effector(effector);
  if (j == robot::RobotModel::npos) {
    throw std::invalid_argument(model.name + ": the walk needs joint '" + std::string(effector) + "'");
  }
  return j;
}

walk::WalkParams initial_set(const walk::WalkSets& sets) {
  const auto it = sets.find("initial");
  if (it == sets.end()) throw walk::WalkParamsError("walk sets: no 'initial' set");
  return it->second;
}

}  // namespace

WalkController::WalkController(const robot::RobotModel& model, const Parameters& params, walk::WalkSets sets)
    : model_(model),
      sets_(std::move(sets)),
      engine_(initial_set(sets_), walk::walk_geometry(model)),
      set_blend_(params.get("walk.set_blend_s")),
      left_leg_(robot::leg_joints(model, robot::LegSide::Left)),
      right_leg_(robot::leg_joints(model, robot::LegSide::Right)) {
  const std::array<std::string, 4> arm_keys = {"walk.arm.shoulder_pitch_deg", "walk.arm.shoulder_roll_deg",
                                               "walk.arm.elbow_yaw_deg", "walk.arm.elbow_roll_deg"};
  for (std::size_t i = 0; i < kLeftArm.size(); ++i) {
    left_arm_[i] = joint(model, kLeftArm[i]);
    const MirroredJoint mirrored = mirror_joint(model, left_arm_[i]);
    right_arm_[i] = mirrored.joint;
    right_arm_sign_[i] = mirrored.sign;
    arm_pose_[i] = params.get(arm_keys[i]) * kRadPerDeg;
  }
  expected_angles_.assign(model.joints.size(), 0.0);
  blend_from_ = engine_.params();
}

std::vector<std::string> WalkController::set_names() const {
  std::vector<std::string> names;
  for (const auto& [name, params] : sets_) names.push_back(name);
  return names;
}

void WalkController::reset() {
  engine_ = walk::WalkEngine(engine_.params(), walk::walk_geometry(model_));
  output_ = walk::WalkOutput{};
  odometry_ = Odometry{};
  com_history_.clear();
  com_error_ = Eigen::Vector2d::Zero();
  have_expected_ = false;
}

void WalkController::select_set(const std::string& name, double dt) {
  const auto it = sets_.find(name);
  if (it == sets_.end()) {
    std::string known;
    for (const auto& [n, p] : sets_) known += (known.empty() ? "" : ", ") + n;
    throw std::out_of_range("walk: unknown parameter set '" + name + "' (known: " + known + ")");
  }
  if (name != set_) {
    // A new blend starts from the values in use (which may be mid-blend themselves).
    blend_from_ = engine_.params();
    blend_time_ = set_blend_ > 0.0 ? dt : set_blend_;
    set_ = name;
  } else if (blend_time_ > 0.0) {
    blend_time_ += dt;
  }
  if (blend_time_ > 0.0 && blend_time_ < set_blend_) {
    const double w = 0.5 * (1.0 - std::cos(std::numbers::pi * blend_time_ / set_blend_));
    engine_.set_params(walk::blend_walk_params(blend_from_, it->second, w));
  } else {
    blend_time_ = 0.0;
    engine_.set_params(it->second);
  }
}

Eigen::Vector3d WalkController::centre_of_mass(const std::vector<double>& angles) {
  robot::forward_kinematics(model_, angles, poses_);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < model_.bodies.size(); ++b) sum += model_.bodies[b].mass * poses_[b].translation();
  return sum / model_.total_mass();
}

void WalkController::measure_com(const BodyState& body) {
  if (!have_expected_ || body.joint_angles.size() != model_.joints.size()) {
    com_error_ = Eigen::Vector2d::Zero();
    return;
  }
  const Eigen::Vector3d sensed = body.tilt * centre_of_mass(body.joint_angles);
  const Eigen::Vector3d expected = centre_of_mass(expected_angles_);
  com_error_ = Eigen::Vector2d(sensed.x() - expected.x(),
                               sensed.y() - expected.y() - engine_.params().default_com_pos_x);
  com_history_.push_back(com_error_.y());
  if (com_history_.size() > kComHistory) com_history_.pop_front();
}

void WalkController::update(const WalkCommand& command, const BodyState& body, double dt,
                            JointRequest& request) {
  select_set(command.set, dt);
  const walk::WalkParams& p = engine_.params();
  measure_com(body);
  double average_error = 0.0;
  for (const double e : com_history_) average_error += e;
  if (!com_history_.empty()) average_error /= static_cast<double>(com_history_.size());

  walk::WalkRequest walk_request{command.forward, command.side, command.turn, average_error};
  if (command.stopped()) walk_request = walk::WalkRequest{};
  output_ = engine_.step(walk_request, dt);
  odometry_.translation = output_.odometry_translation;
  odometry_.rotation = output_.odometry_rotation;

  // Balance: the torso's lean rotates the foot targets toward their level-torso place; the COM error
  // moves them under it. Both only while stepping (a standing engine holds its posture).
  const Eigen::Vector3d& up = body.up;
  const double pitch = std::atan2(-up.y(), up.z());  // + = leaning forward
  const double roll = std::atan2(-up.x(), up.z());   // + = leaning right
  // The constant lean: feet back under a forward-leaning torso (a rotation about x by -torso_pitch).
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  correction.linear() = Eigen::AngleAxisd(-p.torso_pitch, Eigen::Vector3d::UnitX()).toRotationMatrix();
  if (output_.walking) {
    correction.linear() = correction.linear() *
                          (Eigen::AngleAxisd(p.pid_tilt * pitch, Eigen::Vector3d::UnitX()) *
                           Eigen::AngleAxisd(-p.pid_roll * roll, Eigen::Vector3d::UnitY()))
                              .toRotationMatrix();
    correction.translation() = Eigen::Vector3d(p.pid_com_x * com_error_.x(), p.pid_com_y * com_error_.y(), 0.0);
  }
  const Eigen::Isometry3d left_foot = correction * output_.left_foot;
  const Eigen::Isometry3d right_foot = correction * output_.right_foot;

  // Each walk joint: its target, the set's gain scale, and the feed-forward share of the target's rate.
  const auto drive = [&](std::size_t j, double target) {
    request.target[j] = target;
    request.scale[j] = p.joint_scale;
    request.active[j] = true;
    const bool has_rate = have_expected_ && dt > 0.0;
    request.velocity[j] = has_rate ? p.joint_feedforward * (target - expected_angles_[j]) / dt : 0.0;
  };
  bool unreachable = false;
  const auto set_leg = [&](robot::LegSide side, const Eigen::Isometry3d& foot,
                           const std::array<std::size_t, 6>& joints) {
    const robot::LegIkResult ik = robot::solve_leg_ik_with_yaw_pitch(model_, side, foot, output_.groin);
    unreachable = unreachable || !ik.reachable;
    max_ik_error_ = std::max(max_ik_error_, ik.position_error);
    std::array<double, 6> angles = ik.angles;
    if (output_.walking) {
      // Leg joint order (robot/leg_ik.hpp): yaw-pitch, hip roll, hip pitch, knee, ankle pitch, ankle roll.
      angles[1] += p.balance_hip_roll * roll;
      angles[2] += p.balance_hip_pitch * pitch;
      angles[3] += p.balance_knee_pitch * pitch;
      angles[5] += p.balance_ankle_roll * roll;
    }
    for (std::size_t i = 0; i < joints.size(); ++i) drive(joints[i], angles[i]);
  };
  set_leg(robot::LegSide::Left, left_foot, left_leg_);
  set_leg(robot::LegSide::Right, right_foot, right_leg_);
  if (unreachable) ++unreachable_cycles_;

  // Arms: the fixed posture, shoulder pitch and roll offset by the COM error (degrees per mm).
  std::array<double, 4> arm = arm_pose_;
  if (output_.walking) {
    arm[0] += p.pid_arm_x * com_error_.y() * kMmPerM * kRadPerDeg;
    arm[1] += p.pid_arm_y * com_error_.x() * kMmPerM * kRadPerDeg;
  }
  for (std::size_t i = 0; i < arm.size(); ++i) {
    drive(left_arm_[i], arm[i]);
    drive(right_arm_[i], right_arm_sign_[i] * arm[i]);
  }
  expected_angles_ = request.target;
  have_expected_ = true;
}

}  // namespace kicklab::agent
