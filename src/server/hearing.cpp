#include "server/hearing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kicklab::server {

void HearingCapacity::regenerate() {
  mate = std::min(kMax, mate + 1);
  opponent = std::min(kMax, opponent + 1);
}

std::vector<protocol::HearPercept> hear(const Listener& listener, const std::vector<Utterance>& said,
                                        HearingCapacity& capacity, double game_time, double range) {
  std::vector<protocol::HearPercept> out;
  const protocol::HearPercept* self = nullptr;
  std::optional<protocol::HearPercept> mate;
  std::optional<protocol::HearPercept> opponent;
  protocol::HearPercept self_msg;
  for (const Utterance& u : said) {
    protocol::HearPercept h;
    h.team = u.team;
    h.time = game_time;
    h.message = u.message;
    if (u.speaker == listener.id) {
      h.self = true;
      self_msg = h;
      self = &self_msg;
      continue;
    }
    const Eigen::Vector3d d = u.position - listener.position;
    if (d.norm() > range) continue;
    // Field frame, point-mirrored for the right team: not relative to the listener's heading.
    double dx = d.x();
    double dy = d.y();
    if (listener.side == protocol::Side::Right) {
      dx = -dx;
      dy = -dy;
    }
    h.direction_deg = std::atan2(dy, dx) * 180.0 / std::numbers::pi;
    const bool is_mate = !listener.team.empty() && u.team == listener.team;
    int& cap = is_mate ? capacity.mate : capacity.opponent;
    auto& slot = is_mate ? mate : opponent;
    if (slot || cap < HearingCapacity::kCost) continue;
    cap -= HearingCapacity::kCost;
    slot = h;
  }
  if (self) out.push_back(*self);
  if (mate) out.push_back(*mate);
  if (opponent) out.push_back(*opponent);
  return out;
}

}  // namespace kicklab::server
