#pragma once
// A skill as written (macro by macro, values evaluated), before it is expanded into per-joint SkillOps.
// Kept so that REFLECTSKILL mirrors the macros themselves: a mirrored setfoot solves the other leg's IK for
// the mirrored pose instead of copying joint angles.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace kicklab::agent::skill_detail {

enum class Limb { Head, ArmLeft, ArmRight, LegLeft, LegRight };

struct JointValue {
  std::size_t joint = 0;  // RobotModel::joints index
  double value = 0.0;     // degrees for targets, a factor for scales (as written)
};

struct Macro {
  enum class Kind { SetTarget, IncTarget, SetScale, Reset, SetFoot, Curve } kind = Kind::SetTarget;
  std::vector<JointValue> joints;  // SetTarget, IncTarget, SetScale
  std::vector<Limb> limbs;         // Reset; SetFoot, Curve: exactly one leg
  std::array<double, 6> pose{};    // SetFoot: x y z (m), roll pitch yaw (deg), as written
  // Curve (STARTCURVE): the control points x y z (m) roll pitch yaw (deg) as written; point 0 relative to
  // the ball, the others' positions relative to point 0 (motion/ik_kick/kick_curve.hpp).
  std::vector<std::array<double, 6>> points;
  std::string where;               // "file:line:col" of the macro's name
};

struct SourceKeyframe {
  std::vector<Macro> macros;
  double wait = 0.0;  // s
  std::string where;  // "file:line" of STARTSTATE
};

struct SkillSource {
  std::string name;
  std::string where;  // "file:line" of STARTSKILL or REFLECTSKILL
  std::vector<SourceKeyframe> keyframes;
};

// REFLECTSKILL source target
struct Reflection {
  std::string source, target;
  std::string where;         // "file:line" of REFLECTSKILL
  std::string source_where;  // "file:line:col" of the source name, for "unknown skill"
};

}  // namespace kicklab::agent::skill_detail
