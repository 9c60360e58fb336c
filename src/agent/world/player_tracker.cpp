#include "agent/world/player_tracker.hpp"

#include <algorithm>

#include "agent/world/team_message.hpp"

namespace kicklab::agent {

PlayerTrackerParams PlayerTrackerParams::from(const Parameters& p) {
  PlayerTrackerParams t;
  t.fallen_head_z = p.get("world.players.fallen_head_z");
  t.forget_after = p.get("world.players.forget_after");
  t.message_max_age = p.get("world.players.message_max_age");
  return t;
}

namespace {

PlayerEstimate& entry(std::vector<PlayerEstimate>& list, int unum) {
  auto it = std::find_if(list.begin(), list.end(), [unum](const PlayerEstimate& p) { return p.unum == unum; });
  if (it != list.end()) return *it;
  list.push_back(PlayerEstimate{});
  list.back().unum = unum;
  return list.back();
}

}  // namespace

void PlayerTracker::update(const protocol::Perception& perception, const GameInfo& game, const VisionFrame& vision,
                           const SelfPose& self, Players& players) const {
  if (vision.seen) {
    for (const SeenRobot& r : vision.robots) {
      if (r.parts.empty()) continue;
      Eigen::Vector3d at = Eigen::Vector3d::Zero();
      bool head = false;
      for (const SeenPlayerPart& part : r.parts) {
        if (part.name == "head") {
          at = part.ground;
          head = true;
        }
      }
      if (!head) {
        for (const SeenPlayerPart& part : r.parts) at += part.ground;
        at /= static_cast<double>(r.parts.size());
      }
      PlayerEstimate& e = entry(r.teammate ? players.teammates : players.opponents, r.unum);
      e.position = self.to_team(at.head<2>());
      e.last_seen_time = game.server_time;
      e.heard = false;
      if (head) e.fallen = at.z() < params_.fallen_head_z;
    }
  }
  for (const protocol::HearPercept& h : perception.hear) {
    if (h.self || h.team != team_name_) continue;
    const auto m = decode_team_message(h.message, game.game_time, params_.message_max_age);
    if (!m || m->unum == game.unum) continue;
    PlayerEstimate& e = entry(players.teammates, m->unum);
    e.position = m->position;
    e.fallen = m->fallen;
    e.heard = true;
    e.last_seen_time = game.server_time - (game.game_time - m->game_time);
    e.ball_known = m->ball_known;
    e.ball = m->ball;
    e.ball_seen_time = m->ball_seen_time;
    e.roles = m->roles;
    e.roles_time = e.last_seen_time;
  }
  for (std::vector<PlayerEstimate>* list : {&players.teammates, &players.opponents}) {
    std::erase_if(*list, [&](const PlayerEstimate& p) {
      return game.server_time - p.last_seen_time > params_.forget_after;
    });
    std::sort(list->begin(), list->end(), [](const auto& a, const auto& b) { return a.unum < b.unum; });
  }
}

}  // namespace kicklab::agent
