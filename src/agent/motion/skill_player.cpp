#include "agent/motion/skill_player.hpp"

namespace kicklab::agent {

namespace {

// Keyframe ends are sums of waits; a cycle that lands on one within this much counts as reaching it, so
// 0.02 s steps through a 0.3 s wait take 15 cycles, not 16 (UT Austin Villa's skill.cc uses the same 1e-4).
constexpr double kTimeEpsilon = 1e-4;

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
  return true;
}

}  // namespace kicklab::agent
