#pragma once
// A player as the referee sees it: its side, number and the robot that carries it in the World. The server
// builds this list every cycle (players that have passed init), in connection order.
#include "protocol/side.hpp"
#include "sim/world.hpp"

namespace kicklab::referee {

struct Player {
  protocol::Side side = protocol::Side::None;
  int unum = 0;
  sim::RobotId robot = 0;
  int robot_type = 0;
};

inline bool is_goalie(const Player& p) { return p.unum == 1; }

}  // namespace kicklab::referee
