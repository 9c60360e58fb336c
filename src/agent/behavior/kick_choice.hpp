#pragma once
// The kick choice of UT Austin Villa (paper 001 section 5.1.1): every kick has a pose the robot must stand
// in to play it (the ball at the kick's ball offset before the feet, the kick's direction pointing at the
// target); the kick chosen is the one whose pose costs least to reach:
//   kickCost = distCost + turnCost + ballPenalty
//   distCost    = |robot position - pose position| / m
//   turnCost    = |robot heading - pose heading| / 360 deg   (the wrapped difference: at most 0.5)
//   ballPenalty = ball_penalty (0.5 in the paper) when the ball is in the path to the pose, else 0.
// "In the path" (kicklab's definition; the paper does not give one): the ball centre lies in the corridor
// of half-width `path_radius` along the straight segment from the robot to the pose position, end caps
// excluded: its projection on the segment falls strictly between the two ends and its distance from the
// segment's line is below path_radius. The ends are excluded because every pose stands next to the ball
// (a ball within path_radius of the pose itself is where the kick wants it, not an obstacle), and the
// robot's own position only matters through the corridor it walks.
//
// Pure functions of team-frame positions (m) and headings (rad), so they are checked without a simulator.
#include <Eigen/Core>
#include <optional>
#include <span>

#include "agent/motion/ik_kicks.hpp"

namespace kicklab::agent {

// Where the robot stands to play a kick: torso centre on the ground and heading, team frame.
struct KickPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;
};

// The numbers of the cost (from [behavior.kick] of data/agent/defaults/kick_behavior.toml).
struct KickCostParams {
  double ball_penalty = 0.5;  // the paper's .5
  double path_radius = 0.0;   // m: the ball within this of the walked segment is "in the path"
};

struct KickCost {
  double dist = 0.0;
  double turn = 0.0;
  double ball = 0.0;
  double total() const { return dist + turn + ball; }
};

// The pose that sends the ball from `ball` toward `target` with `kick` (heading = direction to the target
// minus the kick's direction; the ball at kick.ball_offset in that pose's ground frame). A target on the
// ball gives the direction +x.
KickPose kick_pose(const IkKickDefinition& kick, const Eigen::Vector2d& ball, const Eigen::Vector2d& target);

// Whether the ball is in the path from `from` to `to` (the corridor rule above).
bool ball_in_path(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Eigen::Vector2d& ball,
                  double path_radius);

// The paper's cost of walking from (position, heading) to `pose` with the ball at `ball`.
KickCost kick_cost(const Eigen::Vector2d& position, double heading, const KickPose& pose,
                   const Eigen::Vector2d& ball, const KickCostParams& p);

struct KickChoice {
  std::size_t index = 0;  // into the kicks given
  KickPose pose;
  KickCost cost;
};

// The cheapest kick (the first of equal costs); nullopt for no kicks. With `current` (the kick chosen last
// cycle), another kick replaces it only when it is cheaper by more than `switch_margin`: the costs of two
// kicks cross while walking and the estimate jitters, and a choice flipping every cycle would walk nowhere.
std::optional<KickChoice> choose_kick(std::span<const IkKickDefinition> kicks, const Eigen::Vector2d& position,
                                      double heading, const Eigen::Vector2d& ball, const Eigen::Vector2d& target,
                                      const KickCostParams& p, std::optional<std::size_t> current = std::nullopt,
                                      double switch_margin = 0.0);

}  // namespace kicklab::agent
