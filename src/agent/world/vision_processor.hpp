#pragma once
// VisionProcessor: the See perceptor's polar coordinates (head frame, rcssserver3d.md 2.4) into the ground
// frame. A seen (d, theta, phi) is the head-frame vector d (-cos phi sin theta, cos phi cos theta, sin phi)
// (theta = atan2(y, x) - 90 degrees); forward kinematics of the joint angles gives the head's pose in the
// torso frame, BodyState's tilt levels it, and the support foot's sole (the lowest one in the level frame)
// gives the torso's height above the ground.
#include <string>
#include <string_view>

#include "agent/core/module.hpp"
#include "agent/world/field_model.hpp"
#include "agent/world/representations.hpp"
#include "protocol/perception.hpp"
#include "robot/kinematics.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

// The head-frame vector of a seen polar coordinate (degrees in, metres out).
Eigen::Vector3d polar_to_vector(const protocol::Polar& pol);

class VisionProcessor {
 public:
  static constexpr std::string_view kName = "VisionProcessor";
  using Requires = agent::Requires<PerceptionInput, GameInfo, BodyState>;
  using Provides = agent::Provides<VisionFrame>;

  // `model` and `field` must outlive the processor.
  VisionProcessor(const robot::RobotModel& model, const FieldModel& field, std::string team_name);
  void update(const protocol::Perception& perception, const GameInfo& game, const BodyState& body,
              VisionFrame& vision);

  // The torso centre's height above the ground from the last update (m).
  double torso_height() const { return torso_height_; }

 private:
  Eigen::Vector3d to_ground(const protocol::Polar& pol) const;

  const robot::RobotModel& model_;
  const FieldModel& field_;
  std::string team_name_;
  std::size_t left_foot_, right_foot_;
  double sole_offset_ = 0.0;  // foot centre to sole, foot frame (half the foot box's height)
  robot::BodyPoses poses_;
  Eigen::Isometry3d head_level_ = Eigen::Isometry3d::Identity();  // head pose in the ground frame
  double torso_height_ = 0.0;
};

}  // namespace kicklab::agent
