// The five Nao types from scene to standing, against rcssserver3d's types.txt: the accelerometer through
// creation, init move and beam (its 3g spike and the beam seen one cycle late), standing heights and foot
// forces (type 4 splits its weight between foot and toe); and Fast mode against Exact for every type.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "physics_fixture.hpp"
#include "robot/model.hpp"
#include "shared_dir.hpp"
#include "sim/world.hpp"

namespace kicklab::sim {
namespace {

struct Percepts {
  std::vector<double> acc_z;
  std::vector<std::string> text;
};

Percepts read_type(const std::filesystem::path& file, int type) {
  std::ifstream in(file);
  Percepts p;
  std::string line;
  const std::string prefix = "P " + std::to_string(type) + " ";
  const std::regex acc(R"(\(ACC \(n torso\) \(a (\S+) (\S+) (\S+)\)\))");
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::smatch m;
    if (!std::regex_search(line, m, acc)) throw std::runtime_error("no ACC in " + line.substr(0, 80));
    p.acc_z.push_back(std::stod(m[3]));
    p.text.push_back(line);
  }
  return p;
}

double frp_z(const std::string& percept, const std::string& name) {
  const std::regex re(R"(\(FRP \(n )" + name + R"(\) \(c \S+ \S+ \S+\) \(f \S+ \S+ (\S+)\)\))");
  std::smatch m;
  if (!std::regex_search(percept, m, re)) return std::nan("");
  return std::stod(m[1]);
}

// Standing torso heights in BeforeKickOff from the same runs (README of the fixtures, monitor frames).
constexpr double kStandingZ[5] = {0.383872, 0.420513, 0.383872, 0.439616, 0.38388};

class Types : public ::testing::TestWithParam<int> {};

TEST_P(Types, SceneInitBeamAndStandingMatchRcssserver3d) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d-physics/types.txt");
  const int type = GetParam();
  const Percepts rec = read_type(file, type);
  ASSERT_GE(rec.acc_z.size(), 50u);

  World world(default_sim_spec(), 1);
  const robot::RobotModel model = robot::load_nao(type);
  const double r = world.spec().agents.agent_radius;
  // rcssserver3d: the RSG builds the robot at (0, -1, 1.5) one cycle before the first percept; init moves it
  // to its init position at z = AgentRadius before the accelerometer samples, the beam after it.
  const RobotId id = world.add_robot(model, {0.0, -1.0, 1.5}, 0.0);
  world.step();
  std::vector<double> acc;
  auto percept = [&] {
    for (std::size_t j = 0; j < model.joints.size(); ++j) world.set_joint_velocity(id, j, 0.0);
    world.step();
    acc.push_back(world.sensors(id).accel.z());
  };
  percept();  // #0, then (init ...)
  percept();  // #1, then (beam -5 0 0)
  world.place_robot(id, {-14.6, 0.0, r}, -std::numbers::pi / 2, World::MoveTiming::BeforeAccelSample);
  percept();  // #2
  world.place_robot(id, {-5.0, 0.0, r}, -std::numbers::pi / 2, World::MoveTiming::AfterAccelSample);
  while (acc.size() < rec.acc_z.size()) percept();

  std::printf("type %d ACC z  rcssserver3d / kicklab:\n", type);
  double worst_early = 0, worst_late = 0;
  for (std::size_t i = 0; i < 14; ++i) {
    std::printf("  #%zu %7.2f %7.2f\n", i, rec.acc_z[i], acc[i]);
    const double d = std::abs(acc[i] - rec.acc_z[i]);
    if (i <= 2 || (type != 1 && type != 3 && i <= 6))
      worst_early = std::max(worst_early, d);
    else
      worst_late = std::max(worst_late, d);
  }
  std::printf("  worst: before contact %.3f, after %.3f m/s^2\n", worst_early, worst_late);
  EXPECT_LT(worst_early, 0.05);
  EXPECT_LT(worst_late, 0.05);
  EXPECT_NEAR(acc.back(), rec.acc_z.back(), 0.05);

  const double z = world.torso_pose(id).translation().z();
  std::printf("  standing z rcssserver3d %.6f kicklab %.6f\n", kStandingZ[type], z);
  EXPECT_NEAR(z, kStandingZ[type], 2e-5);
  for (std::size_t s = 0; s < model.force_sensors.size(); ++s) {
    const double rz = frp_z(rec.text.back(), model.force_sensors[s].name);
    const ForceReading& f = world.sensors(id).forces[s];
    std::printf("  FRP %s f_z rcssserver3d %.2f kicklab %.3f\n", model.force_sensors[s].name.c_str(), rz,
                f.force.z());
    ASSERT_TRUE(f.touching);
    EXPECT_NEAR(f.force.z(), rz, 0.05);
  }
}

INSTANTIATE_TEST_SUITE_P(AllTypes, Types, ::testing::Values(0, 1, 2, 3, 4));

// Fast mode builds every type from merged joints (type 4's toe stays a lone hinge): a short joint wiggle,
// then standing, side by side with Exact.
class TypesFast : public ::testing::TestWithParam<int> {};

TEST_P(TypesFast, EveryTypeMovesAndStandsAsInExact) {
  const robot::RobotModel model = robot::load_nao(GetParam());
  SimSpec exact_spec = default_sim_spec(), fast_spec = default_sim_spec();
  fast_spec.physics.mode = PhysicsMode::Fast;
  World exact(exact_spec, 1), fast(fast_spec, 1);
  const RobotId e = exact.add_robot(model, {0, 0, 0.45}, 0), f = fast.add_robot(model, {0, 0, 0.45}, 0);
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      const double v = k < 50 ? 0.1 * std::sin(0.05 * k + static_cast<double>(j)) : 0.0;
      exact.set_joint_velocity(e, j, v);
      fast.set_joint_velocity(f, j, v);
    }
    exact.step();
    fast.step();
    for (std::size_t j = 0; j < model.joints.size(); ++j)
      worst = std::max(worst, std::abs(exact.sensors(e).joint_angles[j] - fast.sensors(f).joint_angles[j]));
  }
  const double ze = exact.torso_pose(e).translation().z(), zf = fast.torso_pose(f).translation().z();
  std::printf("type %d: torso z exact %.6f fast %.6f, worst joint difference %.4f deg\n", GetParam(), ze, zf,
              worst * 180.0 / std::numbers::pi);
  EXPECT_GT(ze, 0.35);  // standing
  EXPECT_NEAR(zf, ze, 5e-4);
  EXPECT_LT(worst * 180.0 / std::numbers::pi, 0.05);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, TypesFast, ::testing::Values(0, 1, 2, 3, 4));

}  // namespace
}  // namespace kicklab::sim
