#include "agent/world/game_state_reader.hpp"

namespace kicklab::agent {

void GameStateReader::update(const protocol::Perception& p, GameInfo& game) {
  if (p.time) {
    const double dt = *p.time - game.server_time;
    // A clock that did not advance (a repeated or reordered message) keeps the nominal step.
    game.dt = (first_ || !(dt > 0.0)) ? nominal_dt_ : dt;
    game.server_time = *p.time;
    first_ = false;
  }
  if (!p.game_state) return;
  const protocol::GameStatePercept& gs = *p.game_state;
  if (gs.unum) game.unum = *gs.unum;
  if (gs.team) game.side = *gs.team;
  game.game_time = gs.game_time;
  game.play_mode = gs.play_mode;
  const bool right = game.side == protocol::Side::Right;
  game.score_own = right ? gs.score_right : gs.score_left;
  game.score_opp = right ? gs.score_left : gs.score_right;
}

}  // namespace kicklab::agent
