#pragma once
// Recursive-descent parser of the skill language (grammar in skill.hpp):
//   file      := { STARTSKILL name keyframe* ENDSKILL | REFLECTSKILL name name }
//   keyframe  := STARTSTATE macro* ENDSTATE
//   macro     := (settar | inctar | setscale) (joint value)+ end | reset limb+ end
//              | setfoot leg value value value value value value end | wait value end
//              | STARTCURVE leg point point point [point [point]] ENDCURVE
//   point     := controlpoint value value value value value value end   (x y z m, roll pitch yaw deg)
//   value     := unary   (binary operators only inside parentheses: "0 -1 0" is three values)
//   expr      := term { (+|-) term } ;  term := unary { (*|/) unary } ;  unary := (-|+) unary | primary
//   primary   := number | $parameter | ( expr )
// Values are evaluated while parsing (parameters from Parameters), so a SkillSource holds plain numbers.
#include <string_view>
#include <variant>
#include <vector>

#include "agent/core/parameters.hpp"
#include "agent/motion/skill_source.hpp"
#include "robot/model.hpp"

namespace kicklab::agent::skill_detail {

using Item = std::variant<SkillSource, Reflection>;

// Throws SkillError naming origin:line:col and the offending token.
std::vector<Item> parse_skill_text(std::string_view text, std::string_view origin,
                                   const robot::RobotModel& model, const Parameters& params);

// Evaluates one expression (the whole text), for tests of the arithmetic.
double evaluate_expression(std::string_view text, const Parameters& params);

// The joint index a skill-file joint name denotes (kicklab effector name or UT's EFF_ name); throws
// SkillError "<where>: unknown joint 'X'" or "<where>: joint 'lle7' is not on robot type 0".
std::size_t resolve_joint(const robot::RobotModel& model, std::string_view name, std::string_view where);

// The joints of a limb on this model (effector prefix he / lae / rae / lle / rle), model order.
std::vector<std::size_t> limb_joints(const robot::RobotModel& model, Limb limb);

}  // namespace kicklab::agent::skill_detail
