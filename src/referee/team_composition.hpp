#pragma once
// rcssserver3d's limits on a team's heterogeneous robots (GameStateAspect::InsertRobotType,
// rcssserver3d.md 3.4), checked when a player inits: at most max_robot_type_count robots of one type, at
// least min_robot_types_count different types (once the free slots only just suffice for the missing types,
// only unused types are accepted), and any two types together at most max_sum_two_robot_types.
#include <optional>
#include <string>
#include <vector>

#include "referee/rules.hpp"

namespace kicklab::referee {

// The reason a robot of `type` may not join a team whose players have `team_types`, or nullopt if it may.
std::optional<std::string> robot_type_refusal(const std::vector<int>& team_types, int type,
                                              const RefereeRules& rules);

}  // namespace kicklab::referee
