#pragma once
// rcssserver3d's play modes (rcssserver3d.md 6.1): the agent receives the name, the monitor the index.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace kicklab::referee {

enum class PlayMode : std::uint8_t {
  BeforeKickOff = 0,
  KickOffLeft,
  KickOffRight,
  PlayOn,
  KickInLeft,
  KickInRight,
  CornerKickLeft,
  CornerKickRight,
  GoalKickLeft,
  GoalKickRight,
  OffsideLeft,
  OffsideRight,
  GameOver,
  GoalLeft,
  GoalRight,
  FreeKickLeft,
  FreeKickRight,
  DirectFreeKickLeft,
  DirectFreeKickRight,
  PassLeft,
  PassRight,
};

inline constexpr std::size_t kPlayModeCount = 21;

// The protocol names, indexed by PlayMode (e.g. "KickOff_Left", "corner_kick_left").
const std::array<std::string_view, kPlayModeCount>& play_mode_names();
std::string_view play_mode_name(PlayMode m);
std::optional<PlayMode> parse_play_mode(std::string_view name);

// Beaming is honoured only in these modes (rcssserver3d.md 6.6).
bool beam_allowed(PlayMode m);
// The game clock stands still in these modes (6.2).
bool clock_stopped(PlayMode m);

}  // namespace kicklab::referee
