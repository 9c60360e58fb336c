#pragma once
// rcssserver3d's self-collision foul (rcssserver3d.md 6.7 "Self-collision", FT_SelfCollision = 7): a robot's
// parts never collide in ODE, so the referee tests every pair of one robot's box colliders geometrically each
// cycle while the game runs (pairs in the model's no_self_collision list skipped: thigh-torso, shank-thigh,
// foot-shank, toe-foot). On a hit, the joints both boxes list (addSCFreezeJointEffName, the model's
// `freeze`: the limb's effectors; the torso lists none) are frozen: held at 0 rad/s, their effector commands
// dropped, for self_collision_joint_frozen_time; once released, a joint cannot be frozen again for
// self_collision_joint_thaw_time. No beam. A foul is recorded when a collision freezes at least one joint
// (so a robot that stays folded is called again only once its joints can freeze again, not every cycle).
//
// Tolerance: two boxes self-collide when they interpenetrate by at least `self_collision_tolerance` (0.04 m)
// along every separating axis, i.e. their penetration depth is at least the tolerance. That is rcssserver3d's
// condition (BoxCollider::CheckSeparatingPlane: an axis separates when |T.L| + tol > rA + rB) and the only
// reading that fits the Nao: boxes that merely come close are no foul (a standing Nao's feet 0.03 m apart,
// its upper and lower arm 0.025 m apart, a hanging forearm overlapping the thigh's x range by 0.017 m, 0.035
// m on type 3), while an arm folded through the torso (about 0.06 m deep) or a hand inside a thigh is. Unlike
// rcssserver3d, the edge-cross-product axes are normalised and those of (nearly) parallel edges are skipped,
// as in the standard separating-axis test: rcssserver3d uses them unnormalised, so a zero or short cross
// product (two boxes with an edge direction in common) always "separates" them, and a fold such as the
// forearm swung across the torso with the arm hanging down (its elbow-roll axis stays along the torso's y
// axis) would never be called.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <map>
#include <utility>
#include <vector>

#include "protocol/side.hpp"
#include "referee/fouls.hpp"
#include "referee/game_state.hpp"
#include "referee/player.hpp"
#include "referee/rules.hpp"
#include "robot/model.hpp"
#include "sim/world.hpp"

namespace kicklab::referee {

// A box in the world: its pose (centre and axes) and half edge lengths along its own axes.
struct OrientedBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

// The least overlap of the two boxes' projections over the separating axes (3 face normals of each box and
// the normalised cross products of their edges): the penetration depth when they interpenetrate (> 0),
// minus the widest gap an axis shows when one separates them (< 0).
double box_overlap(const OrientedBox& a, const OrientedBox& b);
// The self-collision test: overlap along every axis of at least `tolerance`.
inline bool boxes_self_collide(const OrientedBox& a, const OrientedBox& b, double tolerance) {
  return box_overlap(a, b) >= tolerance;
}

// The box bodies of a model and the pairs of them the self-collision test looks at (every pair of boxes with
// a collider except the model's no_self_collision pairs), body indices with first < second.
std::vector<std::array<std::size_t, 2>> self_collision_pairs(const robot::RobotModel& model);
// The box collider of a body as placed in the world now.
OrientedBox body_box(const sim::World& world, sim::RobotId robot, std::size_t body);

class SelfCollisionReferee {
 public:
  explicit SelfCollisionReferee(const RefereeRules& rules);

  // One cycle while the game is not paused: tests every listed player's box pairs, freezes the listed joints
  // of colliding boxes that may freeze, and records a foul per player when it froze any. `now` is the
  // referee's clock in seconds (it must not go back; it runs in paused modes too, so freezes end there as
  // well).
  void update(double now, const GameState& game, const sim::World& world, const std::vector<Player>& players);

  // Whether the joint (index into the player's model joints) is frozen at referee time `now`.
  bool joint_frozen(protocol::Side side, int unum, std::size_t joint, double now) const;
  // The player's frozen joints at `now`, in increasing order.
  std::vector<std::size_t> frozen_joints(protocol::Side side, int unum, double now) const;
  // The pairs (body indices) found colliding for the player in its last update; empty when none.
  std::vector<std::array<std::size_t, 2>> last_collisions(protocol::Side side, int unum) const;

  // Fouls called, indexed 1, 2, ... in call order (FoulType::SelfCollision).
  const std::vector<Foul>& fouls() const { return fouls_; }

 private:
  struct PlayerState {
    sim::RobotId robot = 0;
    std::vector<std::array<std::size_t, 2>> pairs;  // self_collision_pairs of its model
    std::map<std::size_t, double> frozen_at;        // joint -> when it was last frozen
    std::vector<std::array<std::size_t, 2>> colliding;
  };
  using Key = std::pair<int, int>;  // (side, unum)

  bool frozen(const PlayerState& s, std::size_t joint, double now) const;
  bool may_freeze(const PlayerState& s, std::size_t joint, double now) const;
  const PlayerState* find(protocol::Side side, int unum) const;

  RefereeRules rules_;
  std::map<Key, PlayerState> states_;
  std::vector<Foul> fouls_;
};

}  // namespace kicklab::referee
