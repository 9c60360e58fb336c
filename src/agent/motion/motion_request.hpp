#pragma once
// What the behaviour asks of the motion layer this cycle.
#include <string>
#include <string_view>

namespace kicklab::agent {

struct MotionRequest {
  static constexpr std::string_view kName = "MotionRequest";
  enum class Kind { Stand, Skill } kind = Kind::Stand;
  std::string skill;  // Kind::Skill: a SkillLibrary name ("getup_front", "dive_left", ...)
  // Head: scan left and right (for localization), or hold the given angles (rad; he1 yaw, he2 pitch).
  bool head_scan = true;
  double head_yaw = 0.0;
  double head_pitch = 0.0;
};

}  // namespace kicklab::agent
