#include "agent/motion/skill_player.hpp"

#include <algorithm>

#include "robot/leg_ik.hpp"

namespace kicklab::agent {

namespace {

// Keyframe ends are sums of waits; a cycle that lands on one within this much counts as reaching it, so
// 0.02 s steps through a 0.3 s wait take 15 cycles, not 16 (UT Austin Villa's skill.cc uses the same 1e-4).
constexpr double kTimeEpsilon = 1e-4;

// A curve follows the ball until this far through it (the release's Curve: re-anchored while t < 0.8).
constexpr double kReanchorUntil = 0.8;

}  // namespace

void SkillPlayer::start(const Skill& skill, const std::vector<double>& angles, JointRequest& request) {
  request.resize(angles.size());
  for (std::size_t j = 0; j < angles.size(); ++j) {
    request.target[j] = angles[j];
    request.scale[j] = 1.0;
    request.active[j] = true;
  }
  skill_ = &skill;
  elapsed_ = 0.0;
  keyframe_end_ = 0.0;
  done_ = skill.keyframes.empty();
  curve_on_ = false;
  if (!done_) enter(0, request);
}

void SkillPlayer::enter(std::size_t k, JointRequest& request) {
  keyframe_ = k;
  const Keyframe& frame = skill_->keyframes[k];
  for (const SkillOp& op : frame.ops) {
    if (op.joint >= request.target.size())
      continue;  // a skill of another robot type: never on the same model
    switch (op.kind) {
      case SkillOp::Kind::SetTarget:
        request.target[op.joint] = op.value;
        break;
      case SkillOp::Kind::IncTarget:
        request.target[op.joint] += op.value;
        break;
      case SkillOp::Kind::SetScale:
        request.scale[op.joint] = op.value;
        break;
      case SkillOp::Kind::Reset:
        request.target[op.joint] = 0.0;
        request.scale[op.joint] = 1.0;
        break;
    }
    request.active[op.joint] = true;
  }
  keyframe_end_ += frame.wait;
  curve_on_ = false;
  if (frame.curve && ball_ && skill_->model != nullptr) {
    const robot::LegSide support =
        frame.curve->leg == robot::LegSide::Left ? robot::LegSide::Right : robot::LegSide::Left;
    std::array<double, 6> support_angles{};
    const auto joints = robot::leg_joints(*skill_->model, support);
    for (std::size_t i = 0; i < joints.size(); ++i) support_angles[i] = request.target[joints[i]];
    ground_ = ik_kick::ground_in_torso(*skill_->model, support, support_angles);
    anchor_ = *ball_;
    curve_on_ = true;
    follow_curve(request);
  }
}

void SkillPlayer::follow_curve(JointRequest& request) {
  if (!curve_on_) return;
  const Keyframe& frame = skill_->keyframes[keyframe_];
  const double start = keyframe_end_ - frame.wait;
  const double t = std::clamp((elapsed_ - start) / frame.wait, 0.0, 1.0);
  if (t < kReanchorUntil && ball_) anchor_ = *ball_;
  curve_target_ = frame.curve->curve.in_torso(t, ground_, anchor_);
  // Out of reach: the nearest solution within the joint limits, as a joint target clamps anyway.
  const robot::LegIkResult ik = robot::solve_leg_ik(*skill_->model, frame.curve->leg, curve_target_);
  const auto joints = robot::leg_joints(*skill_->model, frame.curve->leg);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    request.target[joints[i]] = ik.angles[i];
    request.active[joints[i]] = true;
  }
}

bool SkillPlayer::execute(double dt, JointRequest& request) {
  if (skill_ == nullptr || done_) return false;
  elapsed_ += dt;
  // Every keyframe whose start falls within this step runs its macros now, in order (waits of 0 included).
  while (elapsed_ + kTimeEpsilon >= keyframe_end_) {
    if (keyframe_ + 1 >= skill_->keyframes.size()) {
      done_ = true;
      return false;
    }
    enter(keyframe_ + 1, request);
  }
  follow_curve(request);
  return true;
}

}  // namespace kicklab::agent
