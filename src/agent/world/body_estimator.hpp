#pragma once
// BodyEstimator: joint angles, gyro, accelerometer and foot sensors into BodyState, with the torso's "up"
// direction from a complementary filter (gyro integration corrected towards the accelerometer's direction
// while its magnitude is close to gravity, i.e. while the torso is not being shaken) and the fall state
// from it (which side of the torso faces the ground).
#include <Eigen/Geometry>
#include <string_view>

#include "agent/core/module.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/representations.hpp"
#include "protocol/perception.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

struct BodyEstimatorParams {
  double gravity = 9.81;
  double accel_gain = 0.1;        // weight of the accelerometer's direction per cycle
  double accel_trust_band = 3.0;  // m/s^2: the accelerometer is used while | |a| - g | is below this
  double accel_outlier_angle = 0.8;  // rad: readings further from the estimate are spikes...
  int accel_outlier_cycles = 5;       // ...unless this many come in a row (then the estimate jumps)
  double gyro_max_rate = 20.0;    // rad/s: faster readings are teleport artefacts and are not integrated
  double fallen_up_z = 0.5;       // up.z below this = lying (torso tilted more than ~60 degrees)
  double upright_up_z = 0.75;     // up.z above this = upright again (hysteresis)
  static BodyEstimatorParams from(const Parameters& p);
};

// The rotation taking torso-frame vectors into the level frame (z = `up`, y = the torso's forward axis
// projected on the ground).
Eigen::Quaterniond level_rotation(const Eigen::Vector3d& up);

class BodyEstimator {
 public:
  static constexpr std::string_view kName = "BodyEstimator";
  using Requires = agent::Requires<PerceptionInput, GameInfo>;
  using Provides = agent::Provides<BodyState>;

  BodyEstimator(const robot::RobotModel& model, BodyEstimatorParams params);
  void update(const protocol::Perception& perception, const GameInfo& game, BodyState& body);

 private:
  void update_up(const protocol::Perception& perception, double dt, BodyState& body);
  void update_fall(double dt, BodyState& body) const;

  const robot::RobotModel& model_;
  BodyEstimatorParams params_;
  int outliers_ = 0;  // accelerometer readings in a row far from the estimate
};

}  // namespace kicklab::agent
