#pragma once
// The say/hear codec between teammates, after UT Austin Villa's 2015 drop-in format
// (ut-austin-villa-release.md 4) plus the sender's number, a "ball known" bit and a check character:
//   game time in cycles mod 2^16 [16] | ball last seen, cycles mod 2^16 [16] | ball x [10] | ball y [10] |
//   own x [10] | own y [10] | fallen [1] | unum [4] | ball known [1]   = 78 bits = 13 characters of 6 bits,
// then one check character: 14 characters of a-z A-Z 0-9 * # (printable, no space or parenthesis, within
// rcssserver3d's 20). Positions are team-frame; ball x in [-17, 17], y in [-12, 12]; own x in [-20, 20],
// y in [-15, 15], each linear over 0..1023 (about 3 cm steps).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

namespace kicklab::agent {

struct TeamMessage {
  int unum = 0;             // 1..11
  double game_time = 0.0;   // when it was said (s)
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // the speaker, team frame
  bool fallen = false;
  bool ball_known = false;
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();      // team frame
  double ball_seen_time = 0.0;  // game time the speaker last saw the ball
};

inline constexpr std::size_t kTeamMessageLength = 14;
inline constexpr double kCycle = 0.02;  // the game clock's step, the message's time unit

// Positions outside the ranges are clamped; unum must be 1..11 (std::invalid_argument otherwise).
std::string encode_team_message(const TeamMessage& m);
// nullopt for anything that is not such a message (length, alphabet, check character, unum, padding) or is
// older than `max_age` seconds at game time `now` (its 16-bit times are unwrapped against `now`).
std::optional<TeamMessage> decode_team_message(std::string_view text, double now, double max_age);

}  // namespace kicklab::agent
