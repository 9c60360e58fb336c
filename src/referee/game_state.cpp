#include "referee/game_state.hpp"

namespace kicklab::referee {

using protocol::Side;

void GameState::set_play_mode(PlayMode m) {
  if (m != play_mode_) ++play_mode_changes_;
  play_mode_ = m;
}

int GameState::score(Side side) const { return side == Side::None ? 0 : scores_[index(side)]; }

void GameState::set_score(Side side, int score) {
  if (side == Side::None) return;
  scores_[index(side)] = score;
}

const std::string& GameState::team_name(Side side) const {
  static const std::string none;
  return side == Side::None ? none : teams_[index(side)];
}

std::optional<Side> GameState::side_of(std::string_view team) const {
  if (team.empty()) return std::nullopt;
  if (teams_[0] == team) return Side::Left;
  if (teams_[1] == team) return Side::Right;
  return std::nullopt;
}

std::optional<Side> GameState::join_team(std::string_view team) {
  if (team.empty()) return std::nullopt;
  if (auto known = side_of(team)) return known;
  for (std::size_t i = 0; i < teams_.size(); ++i) {
    if (teams_[i].empty()) {
      teams_[i] = std::string(team);
      return i == 0 ? Side::Left : Side::Right;
    }
  }
  return std::nullopt;
}

void GameState::advance(double dt) {
  if (clock_stopped(play_mode_)) return;
  time_ += dt;
  // Small tolerance: the clock accumulates 0.02 steps, 15000 of them make 300 only up to rounding.
  constexpr double eps = 1e-9;
  if (half_ == 1 && time_ + eps >= rules_.half_time) {
    if (rules_.single_half) {
      set_play_mode(PlayMode::GameOver);
    } else {
      half_ = 2;
      set_play_mode(PlayMode::BeforeKickOff);
    }
  } else if (half_ == 2 && time_ + eps >= 2.0 * rules_.half_time) {
    set_play_mode(PlayMode::GameOver);
  }
}

}  // namespace kicklab::referee
