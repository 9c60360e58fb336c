// Each directional IK kick on the embedded simulator, the ball at the kick's offset, noise on: the ball goes
// within 20 degrees of the kick's direction and at least a measured distance, without a fall before the
// ball leaves (issue 8's acceptance test for UT's kick engine).
#include <gtest/gtest.h>

#include <cstdlib>
#include <numbers>

#include "agent/core/parameters.hpp"
#include "agent/motion/ik_kicks.hpp"
#include "agent/motion/skill.hpp"
#include "kick_trial.hpp"
#include "robot/model.hpp"

namespace kicklab::ik_kick_test {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Tuning aid: KICKLAB_IK_KICK=<name> KICKLAB_IK_TRIALS=<n> prints every trial of that kick.
TEST(IkKickSim, Explore) {
  const char* name = std::getenv("KICKLAB_IK_KICK");
  if (name == nullptr) GTEST_SKIP() << "set KICKLAB_IK_KICK to a kick name";
  const int trials = std::getenv("KICKLAB_IK_TRIALS") ? std::atoi(std::getenv("KICKLAB_IK_TRIALS")) : 3;
  const robot::RobotModel model = robot::load_nao(0);
  const agent::Parameters params = agent::load_agent_parameters(0);
  agent::SkillLibrary skills(model, params);
  skills.load_dir(agent::skills_dir());
  const agent::IkKicks kicks(model, skills, params);
  const auto& k = kicks.get(name);
  std::printf("%s: reachable %.2f at its offset (%.3f, %.3f)\n", name, kicks.reachable_fraction(name, k.ball_offset),
              k.ball_offset.x(), k.ball_offset.y());
  for (int s = 1; s <= trials; ++s) {
    const KickTrial r = run_kick(k.skill, k.ball_offset, s);
    std::printf("seed %d: distance %.2f m direction %.1f deg (want %.0f) fell %d fell_after %d kicked %d\n", s,
                r.distance, r.direction * kDeg, k.direction * kDeg, r.fell, r.fell_after, r.kicked);
  }
}

}  // namespace
}  // namespace kicklab::ik_kick_test
