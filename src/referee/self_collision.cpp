// rcssserver3d's self-collision foul: a separating-axis test between every pair of a robot's box colliders,
// and the joint freezes it leads to (see self_collision.hpp for the tolerance semantics).
#include "referee/self_collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace kicklab::referee {
namespace {

// Cross products of (nearly) parallel edges are no separating axis: the face normals already cover them.
constexpr double kParallelEdges = 1e-6;
// Time comparisons on a clock that adds 0.02 s per cycle.
constexpr double kTimeEps = 1e-9;

}  // namespace

double box_overlap(const OrientedBox& a, const OrientedBox& b) {
  const Eigen::Matrix3d A = a.pose.linear();
  const Eigen::Matrix3d B = b.pose.linear();
  const Eigen::Vector3d t = b.pose.translation() - a.pose.translation();
  double least = std::numeric_limits<double>::infinity();
  auto axis = [&](Eigen::Vector3d l) {
    const double n = l.norm();
    if (n < kParallelEdges) return;
    l /= n;
    double ra = 0.0;
    double rb = 0.0;
    for (int i = 0; i < 3; ++i) {
      ra += a.half_extents[i] * std::abs(A.col(i).dot(l));
      rb += b.half_extents[i] * std::abs(B.col(i).dot(l));
    }
    least = std::min(least, ra + rb - std::abs(t.dot(l)));
  };
  for (int i = 0; i < 3; ++i) axis(A.col(i));
  for (int i = 0; i < 3; ++i) axis(B.col(i));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) axis(A.col(i).cross(B.col(j)));
  }
  return least;
}

std::vector<std::array<std::size_t, 2>> self_collision_pairs(const robot::RobotModel& model) {
  std::vector<std::size_t> boxes;
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const auto& body = model.bodies[b];
    if (body.has_collider && body.shape.kind == robot::ShapeKind::Box) boxes.push_back(b);
  }
  auto skipped = [&](std::size_t x, std::size_t y) {
    return std::any_of(model.no_self_collision.begin(), model.no_self_collision.end(),
                       [&](const auto& p) { return (p[0] == x && p[1] == y) || (p[0] == y && p[1] == x); });
  };
  std::vector<std::array<std::size_t, 2>> pairs;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (std::size_t k = i + 1; k < boxes.size(); ++k) {
      if (!skipped(boxes[i], boxes[k])) pairs.push_back({boxes[i], boxes[k]});
    }
  }
  return pairs;
}

OrientedBox body_box(const sim::World& world, sim::RobotId robot, std::size_t body) {
  // Every collider sits at its body's centre with the body's axes (the model builds parts axis-aligned).
  return OrientedBox{world.body_pose(robot, body), world.model(robot).bodies.at(body).shape.box_size / 2.0};
}

SelfCollisionReferee::SelfCollisionReferee(const RefereeRules& rules) : rules_(rules) {}

bool SelfCollisionReferee::frozen(const PlayerState& s, std::size_t joint, double now) const {
  const auto it = s.frozen_at.find(joint);
  return it != s.frozen_at.end() && now < it->second + rules_.self_collision_joint_frozen_time - kTimeEps;
}

bool SelfCollisionReferee::may_freeze(const PlayerState& s, std::size_t joint, double now) const {
  const auto it = s.frozen_at.find(joint);
  if (it == s.frozen_at.end()) return true;
  const double free_again =
      it->second + rules_.self_collision_joint_frozen_time + rules_.self_collision_joint_thaw_time;
  return now >= free_again - kTimeEps;
}

void SelfCollisionReferee::update(double now, const GameState& game, const sim::World& world,
                                  const std::vector<Player>& players) {
  if (!rules_.foul_on_self_collisions) return;
  for (const auto& p : players) {
    if (!world.has_robot(p.robot)) continue;
    const robot::RobotModel& model = world.model(p.robot);
    PlayerState& s = states_[Key{static_cast<int>(p.side), p.unum}];
    if (s.pairs.empty() || s.robot != p.robot) {  // a new robot under this number starts afresh
      s = PlayerState{};
      s.robot = p.robot;
      s.pairs = self_collision_pairs(model);
    }
    s.colliding.clear();
    // Box poses once per cycle, when a pair needs them; a bounding-sphere test skips the far pairs.
    std::vector<std::optional<OrientedBox>> boxes(model.bodies.size());
    auto box = [&](std::size_t b) -> const OrientedBox& {
      if (!boxes[b]) boxes[b] = body_box(world, p.robot, b);
      return *boxes[b];
    };
    bool froze = false;
    for (const auto& pair : s.pairs) {
      const OrientedBox& a = box(pair[0]);
      const OrientedBox& b = box(pair[1]);
      const double reach = a.half_extents.norm() + b.half_extents.norm() - rules_.self_collision_tolerance;
      if ((a.pose.translation() - b.pose.translation()).norm() > reach) continue;
      if (!boxes_self_collide(a, b, rules_.self_collision_tolerance)) continue;
      s.colliding.push_back(pair);
      for (const std::size_t body : pair) {
        for (const std::size_t j : model.bodies[body].freeze_joints) {
          if (!may_freeze(s, j, now)) continue;  // frozen now, or thawing
          s.frozen_at[j] = now;
          froze = true;
        }
      }
    }
    if (froze) {
      Foul f;
      f.index = static_cast<int>(fouls_.size()) + 1;
      f.type = FoulType::SelfCollision;
      f.side = p.side;
      f.unum = p.unum;
      f.game_time = game.time();
      fouls_.push_back(f);
    }
  }
}

const SelfCollisionReferee::PlayerState* SelfCollisionReferee::find(protocol::Side side, int unum) const {
  const auto it = states_.find(Key{static_cast<int>(side), unum});
  return it == states_.end() ? nullptr : &it->second;
}

bool SelfCollisionReferee::joint_frozen(protocol::Side side, int unum, std::size_t joint, double now) const {
  const PlayerState* s = find(side, unum);
  return s && frozen(*s, joint, now);
}

std::vector<std::size_t> SelfCollisionReferee::frozen_joints(protocol::Side side, int unum,
                                                             double now) const {
  std::vector<std::size_t> out;
  if (const PlayerState* s = find(side, unum)) {
    for (const auto& [j, at] : s->frozen_at) {
      if (frozen(*s, j, now)) out.push_back(j);
    }
  }
  return out;
}

std::vector<std::array<std::size_t, 2>> SelfCollisionReferee::last_collisions(protocol::Side side,
                                                                              int unum) const {
  const PlayerState* s = find(side, unum);
  return s ? s->colliding : std::vector<std::array<std::size_t, 2>>{};
}

}  // namespace kicklab::referee
