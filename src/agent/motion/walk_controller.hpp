#pragma once
// The walk engine's integration into the motion layer (paper 001 section 4.1, spec
// ut-austin-villa-release.md 2.3-2.4): each cycle the walk engine's foot targets, corrected by balance
// feedback, become leg joint targets through the leg IK; the arms hold a fixed posture (plus the COM
// feedback's offsets); the joint controller then drives them with the set's joint_scale.
//
// Posture: the set's torso_pitch leans the torso forward over the feet (both foot targets rotated about
// the torso), standing and walking alike.
// Balance feedback (gains from the active WalkParams):
// - tilt/roll: the torso's measured pitch and roll (BodyState::up) rotate both foot targets about the torso
//   by pid_tilt * pitch and pid_roll * roll toward where they would be under a level torso (1 = the legs
//   keep their world-frame posture whatever the torso's lean; 0 = no feedback);
// - COM: the sensed centre of mass (FK of the measured angles, levelled by the IMU) minus the expected one
//   (FK of the targets sent one cycle earlier, the release's com_measurement_delay), less
//   default_com_pos_x forward. Its forward component averaged over the last 20 cycles slows the steps
//   (WalkRequest::com_error); the last error times pid_com_x / pid_com_y moves the feet under it; times
//   pid_arm_x / pid_arm_y (degrees per mm, the release's units) offsets shoulder pitch / roll;
// - joints (the release's "HTWK closed loop", its balance_* keys): after the IK, both legs' hip pitch and
//   knee get balance_hip_pitch / balance_knee_pitch times the torso's pitch, their hip roll and ankle roll
//   balance_hip_roll / balance_ankle_roll times its roll (rad per rad; the two legs' axes are parallel).
//
// Parameter sets: the command names one (walk_sets.hpp); a change blends the parameters from the values in
// use to the new set's over "walk.set_blend_s" seconds (a raised cosine), so the gait never jumps.
#include <array>
#include <cstddef>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "agent/core/parameters.hpp"
#include "agent/motion/joint_request.hpp"
#include "agent/motion/motion_request.hpp"
#include "agent/motion/walk/walk_engine.hpp"
#include "agent/motion/walk/walk_sets.hpp"
#include "agent/world/representations.hpp"
#include "robot/kinematics.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

class WalkController {
 public:
  // `model` must outlive the controller. Throws ParameterError for a missing walk.* parameter and
  // WalkParamsError when `sets` has no "initial".
  WalkController(const robot::RobotModel& model, const Parameters& params, walk::WalkSets sets);

  // One cycle toward `command` (all zero: finish the step and stand). Writes the legs' and arms' targets
  // and scales into `request` (other joints untouched). An unknown set name is an error (std::out_of_range
  // naming it and the known sets).
  void update(const WalkCommand& command, const BodyState& body, double dt, JointRequest& request);
  // Back to a standstill at once (a skill took over): steps zero, the feet at their standing place.
  void reset();

  bool walking() const { return output_.walking; }
  const walk::WalkOutput& output() const { return output_; }
  const Odometry& odometry() const { return odometry_; }
  std::string_view set() const { return set_; }
  const walk::WalkParams& params() const { return engine_.params(); }
  bool has_set(std::string_view name) const { return sets_.find(name) != sets_.end(); }
  std::vector<std::string> set_names() const;
  Eigen::Vector2d com_error() const { return com_error_; }  // m, level frame: x right, y forward
  long unreachable_cycles() const { return unreachable_cycles_; }  // cycles a foot target was out of reach
  // The largest distance (m) between a foot target and where the IK's nearest solution puts the foot: how
  // far out of reach the gait's unreachable targets were (the joints get that nearest solution).
  double max_ik_error() const { return max_ik_error_; }

 private:
  void select_set(const std::string& name, double dt);
  Eigen::Vector3d centre_of_mass(const std::vector<double>& angles);
  void measure_com(const BodyState& body);

  const robot::RobotModel& model_;
  walk::WalkSets sets_;
  walk::WalkEngine engine_;
  walk::WalkOutput output_;
  Odometry odometry_;
  std::string set_ = "initial";
  walk::WalkParams blend_from_;
  double blend_time_ = 0.0;  // s, 0: no blend running
  double set_blend_ = 0.0;   // s
  std::array<std::size_t, 6> left_leg_{}, right_leg_{};
  std::array<std::size_t, 4> left_arm_{}, right_arm_{};
  std::array<double, 4> arm_pose_{};      // rad, left arm; the right one mirrored
  std::array<double, 4> right_arm_sign_{};  // mirror signs of the right arm's joints
  std::vector<double> expected_angles_;   // the targets sent last cycle (all joints)
  bool have_expected_ = false;
  std::deque<double> com_history_;        // m, forward COM error of the last cycles
  Eigen::Vector2d com_error_ = Eigen::Vector2d::Zero();
  robot::BodyPoses poses_;
  long unreachable_cycles_ = 0;
  double max_ik_error_ = 0.0;
};

}  // namespace kicklab::agent
