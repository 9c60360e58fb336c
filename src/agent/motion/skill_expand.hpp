#pragma once
// SkillSource (macros as written) -> Skill (per-joint ops in rad), and the left/right mirror of a source.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "agent/motion/skill.hpp"
#include "agent/motion/skill_source.hpp"
#include "robot/model.hpp"

namespace kicklab::agent::skill_detail {

// Throws SkillError for a setfoot whose pose the leg cannot reach.
Skill expand(const robot::RobotModel& model, const SkillSource& source);

// The mirror image of `source` named `name`: joints swapped left <-> right with mirror_joint's signs, limbs
// swapped, a setfoot or a curve moved to the other leg with x, roll and yaw negated (every control point).
SkillSource mirror(const robot::RobotModel& model, const SkillSource& source, std::string name,
                   std::string where);

// setfoot: the 6 leg joints' targets (rad) for the foot pose (x y z m, roll pitch yaw deg; roll about the
// forward axis y, pitch about the right axis x, yaw about z: R = Rz(yaw) Ry(roll) Rx(pitch)) in the torso
// frame. Throws SkillError "<where>: setfoot target unreachable: <why>".
std::vector<SkillOp> setfoot_ops(const robot::RobotModel& model, Limb leg, const std::array<double, 6>& pose,
                                 std::string_view where);

}  // namespace kicklab::agent::skill_detail
