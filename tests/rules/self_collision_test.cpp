// rcssserver3d's self-collision foul (rcssserver3d.md 6.7, FT_SelfCollision = 7): the box test on chosen
// boxes, then whole simulations in PlayOn: standing and wiggling Naos are never called, a Nao that swings its
// forearm through its torso is, its arm joints are held for 1 s while it asks them to move, move again after,
// and cannot be frozen again within the 2 s thaw time.
#include "referee/self_collision.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <string>

#include "protocol/perception.hpp"
#include "robot/model.hpp"
#include "scene.hpp"

namespace kicklab::rules_test {
namespace {

using referee::box_overlap;
using referee::Foul;
using referee::FoulType;
using referee::OrientedBox;

constexpr double kTolerance = 0.04;  // SelfCollisionsTolerance
constexpr double kDeg = std::numbers::pi / 180.0;

OrientedBox cube(double half, const Eigen::Vector3d& centre,
                 const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  OrientedBox b;
  b.pose.linear() = rotation;
  b.pose.translation() = centre;
  b.half_extents = Eigen::Vector3d::Constant(half);
  return b;
}

// --- the box test
// -------------------------------------------------------------------------------------------

TEST(SelfCollisionBoxes, AlignedBoxesOverlapByTheirDepthAndCollideOnlyBeyondTheTolerance) {
  // Two 0.1 m cubes side by side along x: overlap = 0.1 - distance (negative = the gap between them).
  const OrientedBox a = cube(0.05, Eigen::Vector3d::Zero());
  EXPECT_NEAR(box_overlap(a, cube(0.05, {0.13, 0.0, 0.0})), -0.03, 1e-12);  // 0.03 apart, like a Nao's feet
  EXPECT_NEAR(box_overlap(a, cube(0.05, {0.08, 0.01, 0.0})), 0.02, 1e-12);
  EXPECT_NEAR(box_overlap(a, cube(0.05, {0.04, 0.0, -0.02})), 0.06, 1e-12);
  EXPECT_FALSE(referee::boxes_self_collide(a, cube(0.05, {0.13, 0.0, 0.0}), kTolerance));
  EXPECT_FALSE(referee::boxes_self_collide(a, cube(0.05, {0.08, 0.01, 0.0}), kTolerance));  // 2 cm deep
  EXPECT_TRUE(referee::boxes_self_collide(a, cube(0.05, {0.04, 0.0, -0.02}), kTolerance));  // 6 cm deep
  // Parallel boxes deep inside each other collide (rcssserver3d's unnormalised zero cross products would
  // call every axis-aligned pair separated).
  EXPECT_TRUE(referee::boxes_self_collide(a, cube(0.05, {0.0, 0.0, 0.0}), kTolerance));
}

TEST(SelfCollisionBoxes, CrossedEdgesAreSeparatedByTheirCrossProductAxis) {
  // A turned 45 deg about x (a top edge along x at z = 0.05 sqrt 2), B turned 45 deg about y and put above it
  // (a bottom edge along y): only the axis x cross y = z separates them; every face axis shows overlap.
  const double h = 0.05;
  const Eigen::Matrix3d ra = Eigen::AngleAxisd(45.0 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d rb = Eigen::AngleAxisd(45.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double edges = 2.0 * h * std::sqrt(2.0);  // the two edges' heights over the centres
  const OrientedBox a = cube(h, Eigen::Vector3d::Zero(), ra);
  EXPECT_NEAR(box_overlap(a, cube(h, {0.0, 0.0, 0.15}, rb)), edges - 0.15, 1e-12);
  EXPECT_LT(box_overlap(a, cube(h, {0.0, 0.0, 0.15}, rb)), 0.0);
  // Lowered so the edges cross 5 cm deep: a collision.
  EXPECT_NEAR(box_overlap(a, cube(h, {0.0, 0.0, edges - 0.05}, rb)), 0.05, 1e-12);
}

TEST(SelfCollisionBoxes, PairsSkipTheNotCollideSetsAndNonBoxes) {
  const robot::RobotModel nao = robot::load_nao(4);
  const auto pairs = referee::self_collision_pairs(nao);
  auto has = [&](const char* x, const char* y) {
    const std::size_t a = nao.body_by_name(x);
    const std::size_t b = nao.body_by_name(y);
    return std::any_of(pairs.begin(), pairs.end(),
                       [&](const auto& p) { return (p[0] == a && p[1] == b) || (p[0] == b && p[1] == a); });
  };
  // 13 boxes (torso, 2 x upper arm, lower arm, thigh, shank, foot, toe) = 78 pairs, less the 8 listed.
  EXPECT_EQ(pairs.size(), 70u);
  EXPECT_FALSE(has("torso", "rthigh"));
  EXPECT_FALSE(has("lfoot", "ltoe"));
  EXPECT_TRUE(has("torso", "rlowerarm"));
  EXPECT_TRUE(has("rlowerarm", "lthigh"));
  EXPECT_TRUE(has("rfoot", "lfoot"));
  EXPECT_FALSE(has("head", "torso"));  // a sphere is not tested
}

// --- robots
// -------------------------------------------------------------------------------------------------

// What the test asks of the agent, changed between cycles: target angles (degrees) by effector; effectors in
// `silent` get no command at all (the simulator keeps the last velocity they got); `once` velocities (rad/s)
// go into the next message only.
struct Targets {
  std::map<std::string, double> deg;
  std::set<std::string> silent;
  std::map<std::string, double> once;
};

// An agent that drives the joints named in its targets towards them (a P-controller on the HJ angles it
// perceives, as any agent would) and holds every other joint at 0 rad/s.
class PoseAgent : public server::InProcessAgent {
 public:
  PoseAgent(server::ScriptedAgentConfig c, std::shared_ptr<Targets> targets)
      : config_(server::with_effectors(std::move(c))),
        targets_(std::move(targets)),
        model_(robot::load_nao(config_.robot_type)) {}
  std::string connect() override { return server::scripted_scene(config_); }
  std::string act(std::string_view perception) override {
    const std::size_t i = count_++;
    if (i < 2) return server::scripted_reply(config_, i);  // init, beam
    const protocol::Perception p = protocol::parse_perception(perception);
    std::string out;
    for (const auto& j : model_.joints) {
      double v = 0.0;
      const auto t = targets_->deg.find(j.effector);
      const protocol::JointPercept* hj = p.joint(j.perceptor);
      if (t != targets_->deg.end() && hj) v = std::clamp(5.0 * (t->second - hj->angle_deg) * kDeg, -3.0, 3.0);
      if (const auto o = targets_->once.find(j.effector); o != targets_->once.end()) {
        v = o->second;
      } else if (targets_->silent.count(j.effector)) {
        continue;
      }
      out += fmt::format("({} {:.4f})", j.effector, v);
    }
    targets_->once.clear();
    return out + "(syn)";
  }

 private:
  server::ScriptedAgentConfig config_;
  std::shared_ptr<Targets> targets_;
  robot::RobotModel model_;
  std::size_t count_ = 0;
};

server::ScriptedAgentConfig config(const char* team, int unum, int type, double beam_x, double beam_y,
                                   server::ScriptedAgentConfig::Behaviour b) {
  server::ScriptedAgentConfig c;
  c.team = team;
  c.unum = unum;
  c.robot_type = type;
  c.beam_x = beam_x;
  c.beam_y = beam_y;
  c.behaviour = b;
  return c;
}

std::size_t self_collision_fouls(Scene& s) {
  const auto& f = s.sim().referee().fouls();
  return static_cast<std::size_t>(
      std::count_if(f.begin(), f.end(), [](const Foul& x) { return x.type == FoulType::SelfCollision; }));
}

// The deepest overlap of any tested box pair of the robot now, and the pair's names.
struct Deepest {
  double overlap = -1.0;
  std::string pair;
};
void deepen(Deepest& d, const sim::World& world, sim::RobotId robot) {
  const robot::RobotModel& m = world.model(robot);
  for (const auto& [a, b] : referee::self_collision_pairs(m)) {
    const double o = box_overlap(referee::body_box(world, robot, a), referee::body_box(world, robot, b));
    if (o > d.overlap) d = Deepest{o, m.bodies[a].name + "-" + m.bodies[b].name};
  }
}

TEST(SelfCollision, StandingAndWigglingNaosOfEveryTypeAreNeverCalledIn10s) {
  Scene s(std::vector<ScenePlayer>{});
  using B = server::ScriptedAgentConfig::Behaviour;
  for (int type = 0; type < 5; ++type) {
    s.sim().connect_inprocess(std::make_unique<server::ScriptedAgent>(
        config("L", type + 1, type, -2.0 - 2.0 * type, 0.0, B::Stand)));
  }
  for (int type = 0; type < 5; ++type) {
    s.sim().connect_inprocess(std::make_unique<server::ScriptedAgent>(
        config("R", type + 1, type, -2.0 - 2.0 * type, 3.0, B::Wiggle)));
  }
  s.run_cycles(8);
  s.play_mode(PlayMode::PlayOn);
  const auto wiggler = s.robot(Side::Right, 1);
  const auto stander = s.robot(Side::Left, 1);
  ASSERT_TRUE(wiggler && stander);
  const robot::RobotModel& nao = s.sim().world().model(*stander);
  const std::size_t rfoot = nao.body_by_name("rfoot");
  const std::size_t lfoot = nao.body_by_name("lfoot");
  Deepest deepest_stand;
  Deepest deepest_wiggle;
  double wiggle_travel = 0.0;  // how far the wiggler's first shoulder turned from its start, at most
  const double shoulder0 = s.sim().world().joint_angle(*wiggler, nao.joint_by_effector("rae1"));
  for (int i = 0; i < 500; ++i) {
    s.run_cycles(1);
    for (int unum = 1; unum <= 5; ++unum) {
      deepen(deepest_stand, s.sim().world(), *s.robot(Side::Left, unum));
      deepen(deepest_wiggle, s.sim().world(), *s.robot(Side::Right, unum));
    }
    wiggle_travel =
        std::max(wiggle_travel,
                 std::abs(s.sim().world().joint_angle(*wiggler, nao.joint_by_effector("rae1")) - shoulder0));
  }
  fmt::print(
      "deepest box overlap: standing {:.4f} m ({}), wiggling {:.4f} m ({}); wiggle shoulder travel {:.2f} "
      "rad, "
      "wiggler torso z {:.2f}\n",
      deepest_stand.overlap, deepest_stand.pair, deepest_wiggle.overlap, deepest_wiggle.pair, wiggle_travel,
      s.torso(Side::Right, 1).z());
  EXPECT_EQ(self_collision_fouls(s), 0u);
  for (int unum = 1; unum <= 5; ++unum) {
    EXPECT_TRUE(s.sim().referee().frozen_joints(Side::Left, unum).empty());
    EXPECT_TRUE(s.sim().referee().frozen_joints(Side::Right, unum).empty());
  }
  EXPECT_LT(deepest_stand.overlap, kTolerance);
  EXPECT_LT(deepest_wiggle.overlap, kTolerance);
  EXPECT_GT(wiggle_travel, 0.1);  // the wiggler did move its joints
  // The standing feet are 0.03 m apart (0.11 between centres, 0.08 wide): within the tolerance, so a
  // "closer than the tolerance" reading would call every standing Nao.
  const double feet = box_overlap(referee::body_box(s.sim().world(), *stander, rfoot),
                                  referee::body_box(s.sim().world(), *stander, lfoot));
  EXPECT_NEAR(feet, -0.03, 0.005);
}

// One type-0 Nao in PlayOn driven by a PoseAgent; its right arm hangs down first (no foul: the forearm
// overlaps the thigh's x range by 1.7 cm only).
class FoldScene {
 public:
  explicit FoldScene(std::optional<referee::RefereeRules> rules = std::nullopt, int type = 0)
      : targets(std::make_shared<Targets>()), s(std::vector<ScenePlayer>{}, 1, false, rules) {
    s.sim().connect_inprocess(std::make_unique<PoseAgent>(
        config("L", 2, type, -3.0, 0.0, server::ScriptedAgentConfig::Behaviour::Stand), targets));
    s.run_cycles(8);
    s.play_mode(PlayMode::PlayOn);
    robot = *s.robot(Side::Left, 2);
    const robot::RobotModel& m = s.sim().world().model(robot);
    for (const char* e : {"rae1", "rae2", "rae3", "rae4"}) arm.push_back(m.joint_by_effector(e));
    lae1 = m.joint_by_effector("lae1");
    targets->deg["rae1"] = -90.0;  // shoulder pitch: the arm down along the body
    targets->deg["rae4"] = 0.0;
    s.run(1.5);
  }
  double angle(std::size_t joint) { return s.sim().world().joint_angle(robot, joint); }
  double elbow_roll_deg() { return angle(arm[3]) / kDeg; }
  bool arm_frozen() {
    return std::all_of(arm.begin(), arm.end(),
                       [&](std::size_t j) { return s.sim().referee().joint_frozen(Side::Left, 2, j); });
  }
  // Swings the forearm inwards (elbow roll towards 80 deg) until a self-collision foul is called.
  bool fold_until_called(double seconds) {
    const std::size_t before = self_collision_fouls(s);
    targets->deg["rae4"] = 80.0;
    return s.run_until([&] { return self_collision_fouls(s) > before; }, seconds);
  }

  std::shared_ptr<Targets> targets;
  Scene s;
  sim::RobotId robot = 0;
  std::vector<std::size_t> arm;  // rae1..rae4
  std::size_t lae1 = 0;
};

TEST(SelfCollision, ArmsHangingDownBesideTheThighsAreNoFoulOnEveryType) {
  // The hanging forearm overlaps the thigh's x range: by 1.7 cm on type 0, by 3.5 cm on type 3 (its hips are
  // wider), just inside the tolerance.
  for (int type = 0; type < 5; ++type) {
    FoldScene f(std::nullopt, type);
    f.targets->deg["lae1"] = -90.0;
    f.s.run(1.0);
    const sim::World& world = f.s.sim().world();
    const robot::RobotModel& m = world.model(f.robot);
    double deepest = -1.0;
    for (const char* side : {"r", "l"}) {
      const std::string arm = std::string(side) + "lowerarm";
      const std::string thigh = std::string(side) + "thigh";
      deepest = std::max(deepest, box_overlap(referee::body_box(world, f.robot, m.body_by_name(arm)),
                                              referee::body_box(world, f.robot, m.body_by_name(thigh))));
    }
    fmt::print("type {}: hanging forearm-thigh overlap {:.4f} m\n", type, deepest);
    EXPECT_GT(deepest, 0.0) << "type " << type;  // they do overlap, but less than the tolerance
    EXPECT_LT(deepest, kTolerance) << "type " << type;
    EXPECT_EQ(self_collision_fouls(f.s), 0u) << "type " << type;
  }
}

TEST(SelfCollision, ForearmThroughTheTorsoIsCalledAndTheArmHeldForOneSecond) {
  FoldScene f;
  const sim::World& world = f.s.sim().world();
  const robot::RobotModel& m = world.model(f.robot);
  // The arm hangs: forearm centre well below the shoulder, no foul.
  const double shoulder_z = world.body_pose(f.robot, m.body_by_name("rshoulder")).translation().z();
  EXPECT_LT(world.body_pose(f.robot, m.body_by_name("rlowerarm")).translation().z(), shoulder_z - 0.1);
  EXPECT_EQ(self_collision_fouls(f.s), 0u);

  ASSERT_TRUE(f.fold_until_called(2.0));
  const Foul foul = f.s.sim().referee().fouls().back();
  EXPECT_EQ(foul.type, FoulType::SelfCollision);
  EXPECT_EQ(static_cast<int>(foul.type), 7);
  EXPECT_EQ(foul.side, Side::Left);
  EXPECT_EQ(foul.unum, 2);
  EXPECT_EQ(foul.index, static_cast<int>(f.s.sim().referee().fouls().size()));
  const auto pairs = f.s.sim().referee().self_collision_referee().last_collisions(Side::Left, 2);
  const bool torso_forearm = std::any_of(pairs.begin(), pairs.end(), [&](const auto& p) {
    return p[0] == m.body_by_name("torso") && p[1] == m.body_by_name("rlowerarm");
  });
  EXPECT_TRUE(torso_forearm);
  const double called_at_deg = f.elbow_roll_deg();
  fmt::print("called at elbow roll {:.1f} deg, torso-forearm overlap {:.4f} m\n", called_at_deg,
             box_overlap(referee::body_box(world, f.robot, m.body_by_name("torso")),
                         referee::body_box(world, f.robot, m.body_by_name("rlowerarm"))));
  EXPECT_GT(called_at_deg, 20.0);
  EXPECT_LT(called_at_deg, 79.0);
  EXPECT_TRUE(f.arm_frozen());
  EXPECT_FALSE(f.s.sim().referee().joint_frozen(Side::Left, 2, f.lae1));

  // For the next 49 cycles the agent asks the arm up and out and the left shoulder forward: the frozen arm
  // does not move, the other arm does.
  std::vector<double> held;
  for (std::size_t j : f.arm) held.push_back(f.angle(j));
  const double left0 = f.angle(f.lae1);
  f.targets->deg["rae1"] = 0.0;
  f.targets->deg["rae4"] = 0.0;
  f.targets->deg["rae2"] = -40.0;
  f.targets->deg["lae1"] = -40.0;
  f.s.run_cycles(49);
  EXPECT_TRUE(f.arm_frozen());
  for (std::size_t k = 0; k < f.arm.size(); ++k) {
    EXPECT_NEAR(f.angle(f.arm[k]), held[k], 0.6 * kDeg) << m.joints[f.arm[k]].effector;
  }
  EXPECT_GT(std::abs(f.angle(f.lae1) - left0), 15.0 * kDeg);
  EXPECT_EQ(self_collision_fouls(f.s), 1u);  // held inside the torso: not called again while frozen

  // The 50th cycle releases it (1 s); half a second later the arm has moved well away.
  f.s.run_cycles(1);
  EXPECT_FALSE(f.arm_frozen());
  f.s.run(0.5);
  EXPECT_LT(f.elbow_roll_deg(), called_at_deg - 20.0);
  EXPECT_GT(std::abs(f.angle(f.arm[0]) - held[0]), 20.0 * kDeg);
}

TEST(SelfCollision, NoSecondFreezeWithinTheThawTimeThenFrozenAgain) {
  FoldScene f;
  ASSERT_TRUE(f.fold_until_called(2.0));
  const double first = f.s.sim().referee().fouls().back().game_time;
  f.s.run(1.0);  // frozen
  ASSERT_FALSE(f.arm_frozen());
  // Out and in again within the thaw time (released at +1 s, may freeze again from +3 s): the forearm swings
  // through the torso to its target, seen colliding, not frozen, not called.
  f.targets->deg["rae4"] = 0.0;
  f.s.run(0.5);
  EXPECT_LT(f.elbow_roll_deg(), 15.0);
  f.targets->deg["rae4"] = 80.0;
  f.s.run(0.9);  // now +2.4 s
  EXPECT_GT(f.elbow_roll_deg(), 75.0);
  EXPECT_FALSE(f.s.sim().referee().self_collision_referee().last_collisions(Side::Left, 2).empty());
  EXPECT_FALSE(f.arm_frozen());
  EXPECT_EQ(self_collision_fouls(f.s), 1u);
  // Still folded when the thaw time is over: called and frozen again, 3 s after the first call.
  ASSERT_TRUE(f.s.run_until([&] { return self_collision_fouls(f.s) == 2; }, 1.0));
  EXPECT_NEAR(f.s.sim().referee().fouls().back().game_time - first, 3.0, 0.021);
  EXPECT_EQ(f.s.sim().referee().fouls().back().index, static_cast<int>(f.s.sim().referee().fouls().size()));
  EXPECT_TRUE(f.arm_frozen());
}

TEST(SelfCollision, AFrozenJointStopsAtOnceEvenWithoutANewCommand) {
  // The agent sets the elbow roll turning inwards once and then sends the arm nothing: the simulator keeps
  // that velocity, so only the referee's stop at the call holds the arm, during the freeze and after it.
  FoldScene f;
  f.targets->silent = {"rae1", "rae2", "rae3", "rae4"};
  f.targets->once["rae4"] = 2.0;
  ASSERT_TRUE(f.s.run_until([&] { return self_collision_fouls(f.s) == 1; }, 1.5));
  const double called_at_deg = f.elbow_roll_deg();
  f.s.run(1.5);
  EXPECT_FALSE(f.arm_frozen());
  EXPECT_NEAR(f.elbow_roll_deg(), called_at_deg, 1.0);
  EXPECT_LT(f.elbow_roll_deg(), 70.0);
}

TEST(SelfCollision, NothingIsCalledWithFoulOnSelfCollisionsOff) {
  referee::RefereeRules rules = referee::load_referee_rules(referee::default_rules_file());
  rules.foul_on_self_collisions = false;
  FoldScene f(rules);
  EXPECT_FALSE(f.fold_until_called(1.5));
  EXPECT_GT(f.elbow_roll_deg(), 75.0);  // straight through the torso
  EXPECT_FALSE(f.arm_frozen());
}

}  // namespace
}  // namespace kicklab::rules_test
