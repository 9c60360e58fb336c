#include "server/placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kicklab::server {

using protocol::Side;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

double team_yaw(Side side) { return side == Side::Right ? 90.0 * kDeg : -90.0 * kDeg; }

Placement beam_placement(const protocol::BeamAction& beam, Side side, const sim::SimSpec& spec, bool noise,
                         std::mt19937_64& rng) {
  double x = beam.x;
  double y = beam.y;
  double rot = beam.rot_deg;
  if (noise) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    x += u(rng) * spec.agents.beam_noise_xy;
    y += u(rng) * spec.agents.beam_noise_xy;
    rot += u(rng) * spec.agents.beam_noise_angle_deg;
  }
  const double half_length = spec.field.length / 2.0;
  const double half_width = spec.field.width / 2.0;
  x = std::clamp(x, -half_length, 0.0);
  y = std::clamp(y, -half_width, half_width);
  if (side == Side::Right) {
    x = -x;
    y = -y;
  }
  Placement p;
  p.torso = Eigen::Vector3d(x, y, spec.agents.agent_radius);
  p.yaw = rot * kDeg + team_yaw(side);
  return p;
}

Placement init_placement(Side side, int index, const sim::SimSpec& spec) {
  const double r = spec.agents.agent_radius;
  const double top = spec.field.width / 2.0 - 2.0 * r;
  const double span = spec.field.width - 4.0 * r;  // from top to bottom
  const double step = 3.0 * r;
  const int per_column = std::max(1, static_cast<int>(std::floor(span / step)) + 1);
  const int column = index / per_column;
  const int row = index % per_column;
  double x = -spec.field.length / 2.0 + 2.0 * r + column * step;
  if (side == Side::Right) x = -x;
  Placement p;
  p.torso = Eigen::Vector3d(x, top - row * step, r);
  p.yaw = team_yaw(side);
  return p;
}

}  // namespace kicklab::server
