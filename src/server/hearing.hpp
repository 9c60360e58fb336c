#pragma once
// say/hear rules (rcssserver3d.md 2.3, 2.5): range, direction in the team-flipped field frame, "self" for
// the speaker, and the per-listener, per-team hearing capacity (start 2, max 2, cost 2, +1 per cycle), which
// lets at most one message per team through every 2 cycles.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "protocol/perception.hpp"
#include "protocol/side.hpp"

namespace kicklab::server {

struct Utterance {
  std::uint64_t speaker = 0;  // agent id
  std::string team;           // the speaker's team name
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::string message;
};

struct HearingCapacity {
  static constexpr int kMax = 2;
  static constexpr int kCost = 2;
  int mate = kMax;
  int opponent = kMax;
  void regenerate();  // +1 per cycle, up to kMax
};

struct Listener {
  std::uint64_t id = 0;
  std::string team;
  protocol::Side side = protocol::Side::Left;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// What one listener hears this cycle, in rcssserver3d's order: its own message ("self"), then one
// team-mate's, then one opponent's. Spends the listener's capacity for what it hears.
std::vector<protocol::HearPercept> hear(const Listener& listener, const std::vector<Utterance>& said,
                                        HearingCapacity& capacity, double game_time, double range);

}  // namespace kicklab::server
