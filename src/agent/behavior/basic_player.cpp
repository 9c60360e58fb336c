#include "agent/behavior/basic_player.hpp"

#include <utility>

#include "agent/motion/skill.hpp"

namespace kicklab::agent {

std::string_view getup_skill_for(FallState fall, bool has_side_getup) {
  switch (fall) {
    case FallState::Upright:
      return {};
    case FallState::Front:
      return "getup_front";
    case FallState::Back:
      return "getup_back";
    case FallState::Left:
    case FallState::Right:
      return has_side_getup ? "getup_side" : "getup_back";
  }
  return {};
}

bool beam_allowed(std::string_view play_mode) {
  return play_mode == "BeforeKickOff" || play_mode == "Goal_Left" || play_mode == "Goal_Right";
}

BasicPlayer::BasicPlayer(KickoffFormation formation, const Parameters& params, const SkillLibrary& skills,
                         int configured_unum)
    : formation_(std::move(formation)),
      has_side_getup_(skills.has("getup_side")),
      configured_unum_(configured_unum),
      getup_delay_(params.get("behavior.getup_delay_s")),
      getup_settle_(params.get("behavior.getup_settle_s")) {}

bool BasicPlayer::execute(const BehaviorInput& in, BehaviorOutput& out) {
  out = BehaviorOutput{};

  // Beam once per stretch of a beamable play mode, after the server has placed us on a side (the GS that
  // confirms init); a second beam in the same stretch would only add the server's beam noise again.
  if (in.game.play_mode != last_mode_) {
    last_mode_ = in.game.play_mode;
    beamed_in_mode_ = false;
  }
  const int unum = in.game.unum > 0 ? in.game.unum : configured_unum_;
  if (beam_allowed(in.game.play_mode) && !beamed_in_mode_ && in.game.side != protocol::Side::None &&
      unum > 0) {
    const KickoffSpot& s = formation_.spot(unum);
    out.beam = BehaviorOutput::Beam{s.x, s.y, s.rot_deg};
    beamed_in_mode_ = true;
    ++beams_;
  }

  // A get-up runs to its end (the motion layer would not cut it short anyway).
  if (!getting_up_.empty() && in.motion.busy) {
    out.motion.kind = MotionRequest::Kind::Skill;
    out.motion.skill = getting_up_;
    return false;
  }
  if (!getting_up_.empty()) settle_until_ = in.game.server_time + getup_settle_;  // a get-up just ended
  getting_up_.clear();
  const std::string_view getup = getup_skill_for(in.body.fall, has_side_getup_);
  if (!getup.empty() && in.body.fallen_for >= getup_delay_) {
    getting_up_ = std::string(getup);
    out.motion.kind = MotionRequest::Kind::Skill;
    out.motion.skill = getting_up_;
    return false;
  }
  if (getup.empty() && in.game.server_time < settle_until_) {
    // Just up: stand still a moment before walking, or the first steps topple the robot again.
    out.motion.kind = MotionRequest::Kind::Stand;
    out.motion.head_scan = true;
    return false;
  }
  if (task_ && task_->is_ready(in)) {
    BehaviorOutput decided;  // the task decides motion and speech; beaming stays ours
    task_->execute(in, decided);
    out.motion = std::move(decided.motion);
    out.say = std::move(decided.say);
    out.roles = decided.roles;
    return false;
  }
  out.motion.kind = MotionRequest::Kind::Stand;
  out.motion.head_scan = true;
  return false;
}

}  // namespace kicklab::agent
