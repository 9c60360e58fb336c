#pragma once
// Monitor/trainer commands (rcssserver3d.md 7.3), as the server receives them on port 3200.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "protocol/action.hpp"
#include "protocol/side.hpp"

namespace kicklab::protocol {

struct TrainerAgent {  // (agent (unum N)(team Left)(pos x y z)|(move x y z rot)|(battery b)|(temperature t))
  std::optional<int> unum;
  std::optional<Side> team;
  std::optional<Eigen::Vector3d> pos;
  std::optional<Eigen::Vector3d> move_pos;
  std::optional<double> move_rot_deg;
  std::optional<double> battery;
  std::optional<double> temperature;
};
struct TrainerBall {  // (ball (pos x y z)(vel x y z))
  std::optional<Eigen::Vector3d> pos;
  std::optional<Eigen::Vector3d> vel;
};
struct TrainerPlayMode {
  std::string name;
};
struct TrainerKickOff {
  Side side = Side::None;
};
struct TrainerDropBall {};
struct TrainerTime {
  double time = 0.0;
};
struct TrainerScore {
  std::optional<int> left;
  std::optional<int> right;
};
struct TrainerSelect {
  std::optional<int> unum;
  std::optional<Side> team;
};  // (select) = next player
struct TrainerKill {
  std::optional<int> unum;
  std::optional<Side> team;
};  // empty = the selected one
struct TrainerRepos {
  std::optional<int> unum;
  std::optional<Side> team;
};
struct TrainerReqFullState {};
struct TrainerKillSim {};
struct TrainerGetAck {};

using TrainerCommand = std::variant<TrainerAgent, TrainerBall, TrainerPlayMode, TrainerKickOff,
                                    TrainerDropBall, TrainerTime, TrainerScore, TrainerSelect, TrainerKill,
                                    TrainerRepos, TrainerReqFullState, TrainerKillSim, TrainerGetAck>;

// Decodes one framed trainer message (it may hold several commands). Never throws on bad input: faults are
// appended to `faults` (reusing ActionFault: byte offset and what) and the good commands are returned.
std::vector<TrainerCommand> decode_trainer(std::string_view message, std::vector<ActionFault>& faults);

// Writes a command in rcssserver3d's syntax (for test clients and tools), e.g.
// "(agent (unum 1)(team Left)(pos -5 1 0.4))". Numbers use the shortest text that reads back to the same
// double, so decode_trainer(write_trainer(c)) gives c again exactly.
std::string write_trainer(const TrainerCommand& command);

}  // namespace kicklab::protocol
