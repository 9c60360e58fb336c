#pragma once
// PlayerTracker: teammates and opponents from vision (a seen robot's head, or the mean of its seen parts,
// turned into the team frame with SelfPose) and teammates from their heard messages (team_message.hpp).
// An estimate not refreshed for `forget_after` seconds is dropped.
#include <string>
#include <string_view>

#include "agent/core/module.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/representations.hpp"
#include "protocol/perception.hpp"

namespace kicklab::agent {

struct PlayerTrackerParams {
  double fallen_head_z = 0.25;  // m: a seen head below this is a robot lying down
  double forget_after = 5.0;    // s
  double message_max_age = 0.1; // s: older heard messages are ignored
  static PlayerTrackerParams from(const Parameters& p);
};

class PlayerTracker {
 public:
  static constexpr std::string_view kName = "PlayerTracker";
  using Requires = agent::Requires<PerceptionInput, GameInfo, VisionFrame, SelfPose>;
  using Provides = agent::Provides<Players>;

  PlayerTracker(PlayerTrackerParams params, std::string team_name)
      : params_(params), team_name_(std::move(team_name)) {}
  void update(const protocol::Perception& perception, const GameInfo& game, const VisionFrame& vision,
              const SelfPose& self, Players& players) const;

 private:
  PlayerTrackerParams params_;
  std::string team_name_;
};

}  // namespace kicklab::agent
