#include "referee/team_composition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace kicklab::referee {

std::optional<std::string> robot_type_refusal(const std::vector<int>& team_types, int type,
                                              const RefereeRules& rules) {
  std::map<int, int> count;
  for (int t : team_types) ++count[t];
  const int of_type = count[type];
  if (of_type >= rules.max_robot_type_count) {
    return fmt::format("No more robots of type {} are allowed (at most {} of one type)", type,
                       rules.max_robot_type_count);
  }
  if (of_type > 0) {
    // A type already used: refuse it when the slots left after this robot could not take the missing types.
    const int used = static_cast<int>(std::count_if(count.begin(), count.end(), [](auto& c) { return c.second > 0; }));
    const int missing = std::max(0, rules.min_robot_types_count - used);
    const int free_after = rules.players_per_team - static_cast<int>(team_types.size()) - 1;
    if (missing > free_after) {
      return fmt::format("robot type {} refused: the team must use at least {} different types ({} so far)",
                         type, rules.min_robot_types_count, used);
    }
  }
  for (const auto& [other, n] : count) {
    if (other == type || n == 0) continue;
    if (of_type + 1 + n > rules.max_sum_two_robot_types) {
      return fmt::format("robot type {} refused: types {} and {} together would be {} (at most {})", type, type,
                         other, of_type + 1 + n, rules.max_sum_two_robot_types);
    }
  }
  return std::nullopt;
}

}  // namespace kicklab::referee
