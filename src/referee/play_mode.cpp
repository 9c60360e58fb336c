#include "referee/play_mode.hpp"

namespace kicklab::referee {

const std::array<std::string_view, kPlayModeCount>& play_mode_names() {
  static constexpr std::array<std::string_view, kPlayModeCount> names = {
      "BeforeKickOff",      "KickOff_Left",          "KickOff_Right",          "PlayOn",
      "KickIn_Left",        "KickIn_Right",          "corner_kick_left",       "corner_kick_right",
      "goal_kick_left",     "goal_kick_right",       "offside_left",           "offside_right",
      "GameOver",           "Goal_Left",             "Goal_Right",             "free_kick_left",
      "free_kick_right",    "direct_free_kick_left", "direct_free_kick_right", "pass_left",
      "pass_right"};
  return names;
}

std::string_view play_mode_name(PlayMode m) { return play_mode_names()[static_cast<std::size_t>(m)]; }

std::optional<PlayMode> parse_play_mode(std::string_view name) {
  const auto& names = play_mode_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<PlayMode>(i);
  }
  return std::nullopt;
}

bool beam_allowed(PlayMode m) {
  return m == PlayMode::BeforeKickOff || m == PlayMode::GoalLeft || m == PlayMode::GoalRight;
}

bool clock_stopped(PlayMode m) { return m == PlayMode::BeforeKickOff || m == PlayMode::GameOver; }

}  // namespace kicklab::referee
