#pragma once
// What the behaviour asks of the motion layer this cycle.
#include <string>
#include <string_view>

namespace kicklab::agent {

// Walk velocities as fractions of the parameter set's maximum step sizes (the release's
// percentage_speed), robot frame: forward, left, counter-clockwise. All zero: stop (finish the step).
struct WalkCommand {
  double forward = 0.0;  // [-1, 1]
  double side = 0.0;     // [-1, 1], + = left
  double turn = 0.0;     // [-1, 1], + = counter-clockwise
  std::string set = "initial";  // parameter set (data/params/walk/<set>.toml)
  bool stopped() const { return forward == 0.0 && side == 0.0 && turn == 0.0; }
};

struct MotionRequest {
  static constexpr std::string_view kName = "MotionRequest";
  enum class Kind { Stand, Skill, Walk } kind = Kind::Stand;
  std::string skill;  // Kind::Skill: a SkillLibrary name ("getup_front", "dive_left", ...)
  WalkCommand walk;   // Kind::Walk
  // Head: scan left and right (for localization), or hold the given angles (rad; he1 yaw, he2 pitch).
  bool head_scan = true;
  double head_yaw = 0.0;
  double head_pitch = 0.0;
};

}  // namespace kicklab::agent
