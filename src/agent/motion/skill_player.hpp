#pragma once
// Plays one Skill into a JointRequest (semantics in skill.hpp). Uniform behaviour contract: start(),
// execute() each cycle, is_ready() (nothing playing, or the current skill is done).
#include <cstddef>
#include <optional>

#include <Eigen/Core>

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

 private:
  void enter(std::size_t k, JointRequest& request);
  const Skill* skill_ = nullptr;
  std::size_t keyframe_ = 0;
  double keyframe_end_ = 0.0;
  double elapsed_ = 0.0;
  bool done_ = false;
  std::optional<Eigen::Vector2d> ball_;
};

}  // namespace kicklab::agent
