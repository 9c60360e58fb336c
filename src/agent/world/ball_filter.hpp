#pragma once
// BallFilter: a Kalman filter on the ball's team-frame position and velocity (x, y, vx, vy). The motion
// model is rcssserver3d's rolling ball: the velocity decays exponentially (rate `decay_rate`, measured on
// the simulator: rcssserver3d.md 4 and tests/agent_world), so between vision frames the filter predicts
// where it rolls. A measurement far outside the filter's expectation (a kick, a trainer move) restarts it.
#include <string_view>

#include "agent/core/module.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/representations.hpp"

namespace kicklab::agent {

struct BallFilterParams {
  double decay_rate = 1.07;         // 1/s
  double sigma = 0.03;              // m: measurement noise at zero distance
  double sigma_rel = 0.01;          // per metre of distance
  double process_position = 0.01;   // m^2/s: position random walk
  double process_velocity = 1.0;    // (m/s)^2/s: velocity random walk (kicks, bumps)
  double initial_velocity_std = 1.0;  // m/s when (re)started
  double gate_sigmas = 5.0;         // innovation (Mahalanobis) beyond this restarts the filter
  static BallFilterParams from(const Parameters& p);
};

class BallFilter {
 public:
  static constexpr std::string_view kName = "BallFilter";
  using Requires = agent::Requires<GameInfo, VisionFrame, SelfPose>;
  using Provides = agent::Provides<BallEstimate>;

  explicit BallFilter(BallFilterParams params) : params_(params) {}
  void update(const GameInfo& game, const VisionFrame& vision, const SelfPose& self, BallEstimate& ball);

  // The two steps on their own (team frame), for tests.
  void predict(double dt, BallEstimate& ball) const;
  void measure(const Eigen::Vector2d& position, double sigma, double time, BallEstimate& ball) const;

 private:
  BallFilterParams params_;
};

}  // namespace kicklab::agent
