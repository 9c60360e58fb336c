#pragma once
// The say/hear codec between teammates (with team play's role suggestion appended when there is one: 18
// characters instead of 14), after UT Austin Villa's 2015 drop-in format
// (ut-austin-villa-release.md 4) plus the sender's number, a "ball known" bit and a check character:
//   game time in cycles mod 2^16 [16] | ball last seen, cycles mod 2^16 [16] | ball x [10] | ball y [10] |
//   own x [10] | own y [10] | fallen [1] | unum [4] | ball known [1]   = 78 bits = 13 characters of 6 bits,
// then one check character: 14 characters of a-z A-Z 0-9 * # (printable, no space or parenthesis, within
// rcssserver3d's 20). Positions are team-frame; ball x in [-17, 17], y in [-12, 12]; own x in [-20, 20],
// y in [-15, 15], each linear over 0..1023 (about 3 cm steps).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace kicklab::agent {

// A speaker's role assignment, for the vote that keeps two players from holding one role (team play,
// agent/behavior/team_roles.hpp): the role slot (0..9, the strategy's roles in order; a goalie on the ball
// turns the onBall slot into the cover) of each field player, unum 2..11, a permutation; and whether the
// goalie plays the ball. Sent as its permutation's rank (Lehmer code, < 10! < 2^22) and one bit.
struct RoleSuggestion {
  std::array<std::uint8_t, 10> slot_of_field_player{};  // index unum - 2
  bool goalie_on_ball = false;
  bool operator==(const RoleSuggestion&) const = default;
};

struct TeamMessage {
  int unum = 0;             // 1..11
  double game_time = 0.0;   // when it was said (s)
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // the speaker, team frame
  bool fallen = false;
  bool ball_known = false;
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();      // team frame
  double ball_seen_time = 0.0;  // game time the speaker last saw the ball
  std::optional<RoleSuggestion> roles;  // team play's assignment (18 characters), none (14)
};

inline constexpr std::size_t kTeamMessageLength = 14;
// With a role suggestion: 78 + 1 + 22 bits = 101 of 17 characters, then the check character.
inline constexpr std::size_t kTeamMessageWithRolesLength = 18;
inline constexpr double kCycle = 0.02;  // the game clock's step, the message's time unit

// Positions outside the ranges are clamped; unum must be 1..11 and roles a permutation of 0..9
// (std::invalid_argument otherwise).
std::string encode_team_message(const TeamMessage& m);
// nullopt for anything that is not such a message (length, alphabet, check character, unum, padding) or is
// older than `max_age` seconds at game time `now` (its 16-bit times are unwrapped against `now`).
std::optional<TeamMessage> decode_team_message(std::string_view text, double now, double max_age);

}  // namespace kicklab::agent
