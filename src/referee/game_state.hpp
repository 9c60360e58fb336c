#pragma once
// The minimal game state the server needs (rcssserver3d.md 6.1, 6.2): play mode, game time, half, scores,
// and the two team names with their sides. The automatic referee (goals, outs, fouls) builds on this later;
// here only the clock and the bookkeeping that init, GS and the trainer need.
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "protocol/side.hpp"
#include "referee/play_mode.hpp"

namespace kicklab::referee {

struct GameRules {
  double half_time = 300.0;  // RuleHalfTime: t >= half_time in half 1 -> BeforeKickOff, half 2
  bool single_half = false;  // SingleHalfTime: GameOver at the end of half 1
};

class GameState {
 public:
  explicit GameState(GameRules rules = {}) : rules_(rules) {}

  PlayMode play_mode() const { return play_mode_; }
  void set_play_mode(PlayMode m);
  // Counts play-mode changes, so observers (monitor, tests) can see that something happened.
  unsigned play_mode_changes() const { return play_mode_changes_; }

  double time() const { return time_; }  // game time, s
  void set_time(double t) { time_ = t < 0.0 ? 0.0 : t; }
  int half() const { return half_; }
  // Who kicks off without a coin toss (CoinTossForKickOff false, 6.2): Left in half 1, Right in half 2.
  protocol::Side kick_off_side() const { return half_ == 1 ? protocol::Side::Left : protocol::Side::Right; }

  int score(protocol::Side side) const;
  void set_score(protocol::Side side, int score);

  // The team name playing on a side ("" while unknown).
  const std::string& team_name(protocol::Side side) const;
  // The side of a known team name, or nullopt.
  std::optional<protocol::Side> side_of(std::string_view team) const;
  // init: the first team name gets the left side, the second the right side, a third is refused (nullopt).
  std::optional<protocol::Side> join_team(std::string_view team);

  // The clock after one cycle of dt seconds: game time runs except in BeforeKickOff and GameOver; at the end
  // of the first half the game goes to BeforeKickOff of half 2, at the end of the second to GameOver.
  void advance(double dt);

 private:
  static std::size_t index(protocol::Side side) { return side == protocol::Side::Right ? 1 : 0; }

  GameRules rules_;
  PlayMode play_mode_ = PlayMode::BeforeKickOff;
  unsigned play_mode_changes_ = 0;
  double time_ = 0.0;
  int half_ = 1;
  std::array<int, 2> scores_{0, 0};
  std::array<std::string, 2> teams_;
};

}  // namespace kicklab::referee
