#pragma once
// Plays one Skill into a JointRequest (semantics in skill.hpp). Uniform behaviour contract: start(),
// execute() each cycle, is_ready() (nothing playing, or the current skill is done).
#include <cstddef>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "agent/motion/joint_request.hpp"
#include "agent/motion/skill.hpp"

namespace kicklab::agent {

class SkillPlayer {
 public:
  // Starts `skill` (which must outlive its playing) from the current joint angles (rad, model order).
  void start(const Skill& skill, const std::vector<double>& angles, JointRequest& request);
  // Advances by dt seconds, running the macros of every keyframe that starts within it. Returns true while
  // the skill is still playing.
  bool execute(double dt, JointRequest& request);
  bool is_ready() const { return skill_ == nullptr || done_; }
  void stop() { skill_ = nullptr; }
  const Skill* current() const { return skill_; }
  std::size_t keyframe() const { return keyframe_; }
  double elapsed() const { return elapsed_; }
  // The ball relative to the robot on the ground this cycle (MotionRequest::ball): the reference of IK
  // kick curves. Set before every start() and execute().
  void set_ball(const std::optional<Eigen::Vector2d>& ball) { ball_ = ball; }
  // The current keyframe's curve is being followed (it has one and a ball was known when it started).
  bool following_curve() const { return curve_on_; }
  // The foot target of the curve this cycle (torso frame), valid while following_curve().
  const Eigen::Isometry3d& curve_target() const { return curve_target_; }

 private:
  void enter(std::size_t k, JointRequest& request);
  void follow_curve(JointRequest& request);
  const Skill* skill_ = nullptr;
  std::size_t keyframe_ = 0;
  double keyframe_end_ = 0.0;
  double elapsed_ = 0.0;
  bool done_ = false;
  std::optional<Eigen::Vector2d> ball_;
  // The curve of the current keyframe: the ground frame in the torso frame (from the support leg's targets
  // when it started) and the ball it is anchored to (ground frame).
  bool curve_on_ = false;
  Eigen::Isometry3d ground_ = Eigen::Isometry3d::Identity();
  Eigen::Vector2d anchor_ = Eigen::Vector2d::Zero();
  Eigen::Isometry3d curve_target_ = Eigen::Isometry3d::Identity();
};

}  // namespace kicklab::agent
