#pragma once
// One contract for every behaviour (FC Portugal's): is_ready() says whether it can start now, execute()
// runs one cycle of it and returns true when it has finished. Behaviours read the world model and write a
// MotionRequest (and optionally a say message); they never touch joints or sockets.
#include <optional>
#include <string>
#include <string_view>

#include "agent/motion/motion_request.hpp"
#include "agent/world/representations.hpp"

namespace kicklab::agent {

struct BehaviorInput {
  const GameInfo& game;
  const BodyState& body;
  const SelfPose& self;
  const BallEstimate& ball;
  const Players& players;
  const MotionStatus& motion;
};

struct BehaviorOutput {
  MotionRequest motion;
  std::optional<std::string> say;  // <= 20 printable characters (protocol rules)
  // Team play's role assignment, appended to the world model's say message in our slot (the vote).
  std::optional<RoleSuggestion> roles;
  // Beam to (x, y, rot_deg), team frame: honoured by the server only in BeforeKickOff and after a goal.
  struct Beam {
    double x = 0.0, y = 0.0, rot_deg = 0.0;
  };
  std::optional<Beam> beam;
};

class Behavior {
 public:
  virtual ~Behavior() = default;
  virtual std::string_view name() const = 0;
  virtual bool is_ready(const BehaviorInput& in) const = 0;
  virtual bool execute(const BehaviorInput& in, BehaviorOutput& out) = 0;
};

}  // namespace kicklab::agent
