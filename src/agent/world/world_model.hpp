#pragma once
// The world model: one object the runtime feeds each cycle with the parsed perception and last cycle's
// odometry; it runs its modules in order (core/module.hpp):
//   GameStateReader   Perception                          -> GameInfo
//   BodyEstimator     Perception, GameInfo                -> BodyState      (joints, IMU, feet, fall)
//   VisionProcessor   Perception, BodyState               -> VisionFrame    (head FK + tilt -> ground frame)
//   Localizer         VisionFrame, BodyState (+ last cycle's Odometry) -> SelfPose (particle filter)
//   BallFilter        VisionFrame, SelfPose, GameInfo     -> BallEstimate   (Kalman, rolling friction)
//   PlayerTracker     VisionFrame, SelfPose, GameInfo, Perception(hear) -> Players
// Every number (noise models, particle count, thresholds) comes from Parameters ("world.*" keys of
// data/agent/defaults/world.toml). Random choices use the generator seeded at construction.
// The runtime fills Perception before the first module (inputs()); the Localizer uses the motion layer's
// Odometry of the previous cycle (core/module.hpp's Uses).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agent/core/module.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/field_model.hpp"
#include "agent/world/representations.hpp"
#include "protocol/perception.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

class WorldModel {
 public:
  // `model` must outlive the world model.
  WorldModel(const robot::RobotModel& model, const Parameters& params, const FieldModel& field,
             std::string team_name, std::uint64_t seed);
  ~WorldModel();
  WorldModel(const WorldModel&) = delete;
  WorldModel& operator=(const WorldModel&) = delete;

  // One cycle. `odometry` = how the motion layer moved the torso since the previous cycle.
  void update(const protocol::Perception& perception, const Odometry& odometry);
  // The agent beamed to (x, y, rot_deg) in the team frame: the localizer restarts around that pose
  // (rcssserver3d adds up to 0.05 m and 10 degrees of noise to a beam).
  void on_beam(double x, double y, double rot_deg);

  const GameInfo& game() const;
  const BodyState& body() const;
  const VisionFrame& vision() const;
  const SelfPose& self() const;
  const BallEstimate& ball() const;
  const Players& players() const;

  // The modules in the order they run, for checking and printing (core/module.hpp).
  static std::vector<ModuleInfo> modules();
  // The representations the runtime provides: "Perception".
  static std::vector<std::string_view> inputs();

  // This cycle's say message for teammates (team_message.hpp): our pose, fall state and ball. Empty
  // before the number is known and outside our time slot: rcssserver3d lets a team be heard once every 2
  // cycles, so player n speaks when the server cycle mod (2 * 11) is 2 (n - 1) (UT Austin Villa's slots;
  // world.team_message.* parameters).
  // `roles`: team play's assignment to append for the vote (team_message.hpp), none for the short message.
  std::string team_message(const std::optional<RoleSuggestion>& roles = std::nullopt) const;
  // The torso's height above the ground from the last vision frame (m).
  double torso_height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kicklab::agent
