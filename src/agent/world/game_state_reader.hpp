#pragma once
// GameStateReader: the clocks and the game state perceptor (GS) into GameInfo. unum and side arrive only in
// the first GS after init (rcssserver3d.md 2.3), so they are kept once known.
#include <string_view>

#include "agent/core/module.hpp"
#include "agent/world/representations.hpp"
#include "protocol/perception.hpp"

namespace kicklab::agent {

class GameStateReader {
 public:
  static constexpr std::string_view kName = "GameStateReader";
  using Requires = agent::Requires<PerceptionInput>;
  using Provides = agent::Provides<GameInfo>;

  // `nominal_dt` is the server's cycle (used for the first perception).
  explicit GameStateReader(double nominal_dt) : nominal_dt_(nominal_dt) {}
  void update(const protocol::Perception& perception, GameInfo& game);

 private:
  double nominal_dt_;
  bool first_ = true;
};

}  // namespace kicklab::agent
