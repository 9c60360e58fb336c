#include "agent/behavior/play_ball.hpp"

#include <utility>

namespace kicklab::agent {

bool may_play_ball(std::string_view mode, protocol::Side side) {
  if (mode == "PlayOn") return true;
  if (side == protocol::Side::None) return false;
  if (mode.starts_with("Goal_") || mode.starts_with("offside") || mode == "BeforeKickOff" || mode == "GameOver") {
    return false;
  }
  // Set plays end in the side they are for: "KickOff_Left", "free_kick_right", "corner_kick_left", ...
  const std::string_view suffix = side == protocol::Side::Left ? "left" : "right";
  if (mode.size() <= suffix.size()) return false;
  const std::string_view end = mode.substr(mode.size() - suffix.size());
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    const char c = end[i] >= 'A' && end[i] <= 'Z' ? static_cast<char>(end[i] - 'A' + 'a') : end[i];
    if (c != suffix[i]) return false;
  }
  return mode[mode.size() - suffix.size() - 1] == '_';
}

PlayBall::PlayBall(const Parameters& params, std::vector<std::string> walk_sets)
    : dribble_(params, std::move(walk_sets), Eigen::Vector2d(kGoalX, 0.0)) {}

bool PlayBall::is_ready(const BehaviorInput& in) const {
  return in.ball.known && in.game.server_time - in.ball.last_seen_time <= kBallMemory &&
         may_play_ball(in.game.play_mode, in.game.side) && dribble_.is_ready(in);
}

bool PlayBall::execute(const BehaviorInput& in, BehaviorOutput& out) {
  // A dribble "done" (the ball at the goal centre) is a goal or nearly: dribble on.
  dribble_.execute(in, out);
  return false;
}

}  // namespace kicklab::agent
