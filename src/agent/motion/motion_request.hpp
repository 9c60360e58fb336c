#pragma once
// What the behaviour asks of the motion layer this cycle.
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace kicklab::agent {

// Walk velocities as fractions of the parameter set's maximum step sizes (the release's
// percentage_speed), robot frame: forward, left, counter-clockwise. All zero: stop (finish the step).
struct WalkCommand {
  double forward = 0.0;         // [-1, 1]
  double side = 0.0;            // [-1, 1], + = left
  double turn = 0.0;            // [-1, 1], + = counter-clockwise
  std::string set = "initial";  // parameter set (data/params/walk/<set>.toml)
  bool stopped() const { return forward == 0.0 && side == 0.0 && turn == 0.0; }
};

struct MotionRequest {
  static constexpr std::string_view kName = "MotionRequest";
  enum class Kind { Stand, Skill, Walk, Kick } kind = Kind::Stand;
  std::string skill;  // Kind::Skill: a SkillLibrary name ("getup_front", "dive_left", ...)
  // Kind::Skill: start it at once even from a walk (no stopping steps, no cool-down): a goalie's dive, whose
  // half second of waiting would let the ball past.
  bool urgent = false;
  WalkCommand walk;   // Kind::Walk
  // Kind::Kick: Jouandeau & Hugel's parametrised three-position kick (motion/param_kick), by name.
  std::string kick;
  // The ball's centre relative to the robot on the ground, as the world model estimates it this cycle (m;
  // the robot frame's axes levelled: x right, y forward); nullopt when unknown. IK kick skills
  // (motion/ik_kick, skill.hpp STARTCURVE) place the kicking foot's trajectory relative to it.
  std::optional<Eigen::Vector2d> ball;
  // Head: scan left and right (for localization), or hold the given angles (rad; he1 yaw, he2 pitch).
  bool head_scan = true;
  double head_yaw = 0.0;
  double head_pitch = 0.0;
};

// What the motion layer reports back to the behaviour each cycle (as of the end of the last cycle).
struct MotionStatus {
  bool busy = false;      // a skill other than the held stand is still playing
  bool stepping = false;  // the walk is taking steps (false at its standstill and when not walking)
  bool standing = false;  // at rest: the walk's standstill, or the stand skill played to its end
  std::string walk_set = "initial";  // the walk's parameter set (the one being blended to)
  // The walk set's max side step / max forward step: a WalkCommand is fractions of each, so a direction
  // of motion needs this ratio to become the two fractions.
  double side_to_forward = 0.0;
};

}  // namespace kicklab::agent
