#pragma once
// Where init, beam and the trainer put a robot (rcssserver3d.md 2.2, 2.5, 6.7). Pure geometry and the
// seeded beam noise, kept apart from the simulation loop so the rules can be tested on their own.
#include <Eigen/Core>
#include <random>

#include "protocol/action.hpp"
#include "protocol/side.hpp"
#include "sim/spec.hpp"

namespace kicklab::server {

struct Placement {
  Eigen::Vector3d torso = Eigen::Vector3d::Zero();  // torso centre, world frame
  double yaw = 0.0;  // rad about world z; 0 = robot forward (+y) along world +y (sim::World's convention)
};

// The yaw that makes a robot face its opponent's goal: -90 deg (facing +x) on the left, +90 on the right.
double team_yaw(protocol::Side side);

// The pose a beam asks for. Noise (when `noise`): x, y += U(-1,1) * beam_noise_xy, rot += U(-1,1) *
// beam_noise_angle, drawn in that order from `rng`. The position is clamped to the own half in the team's
// frame (x in [-L/2, 0], y in [-W/2, W/2]); then the right team's input is point-mirrored. z = agent radius.
Placement beam_placement(const protocol::BeamAction& beam, protocol::Side side, const sim::SimSpec& spec,
                         bool noise, std::mt19937_64& rng);

// RequestInitPosition: the place init moves a robot to. The first left robot goes to
// (-L/2 + 2r, W/2 - 2r, r) facing +x; each later one of the same team 3r lower in y (wrapping to the top);
// the right team mirrored in x, facing -x. `index` counts the team's earlier inits.
Placement init_placement(protocol::Side side, int index, const sim::SimSpec& spec);

}  // namespace kicklab::server
