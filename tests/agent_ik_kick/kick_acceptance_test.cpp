// Issue 8's acceptance test of UT's kick engine: each directional IK kick of data/kicks/ik_kicks.toml, run
// on the embedded simulator (noise on) with the ball at the kick's offset, sends the ball within 20 degrees
// of the kick's direction in every trial, at least the distance measured for it (with a margin), and the
// robot does not fall before the ball leaves.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "agent/core/parameters.hpp"
#include "agent/motion/ik_kicks.hpp"
#include "agent/motion/skill.hpp"
#include "kick_trial.hpp"
#include "robot/model.hpp"

namespace kicklab::ik_kick_test {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr int kTrials = 3;
constexpr double kMaxDirectionErrorDeg = 20.0;

// Mean distance each kick must reach over its 3 trials (m), about 2/3 of the smaller of the means measured
// for the two feet on seeds 1-3 (forward 2.2, in45 1.6, out45 1.0, in90 1.1 (left) / 1.6, out90 0.43 (left)
// / 0.93, side 0.53 / 0.69, behind 0.50 / 0.56 m).
const std::map<std::string, double> kMinMeanDistance = {{"forward", 1.5}, {"in45", 1.0}, {"out45", 0.65},
                                                        {"in90", 0.7},    {"out90", 0.3}, {"side", 0.35},
                                                        {"behind", 0.3}};

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

class DirectionalKick : public ::testing::TestWithParam<std::string> {};

TEST_P(DirectionalKick, SendsTheBallWithin20DegreesOfItsDirection) {
  const robot::RobotModel model = robot::load_nao(0);
  const agent::Parameters params = agent::load_agent_parameters(0);
  agent::SkillLibrary skills(model, params);
  skills.load_dir(agent::skills_dir());
  const agent::IkKicks kicks(model, skills, params);
  const auto& k = kicks.get(GetParam());
  const std::string family = k.name.substr(0, k.name.find('_'));
  ASSERT_TRUE(kMinMeanDistance.contains(family)) << k.name;
  double sum = 0.0;
  for (int seed = 1; seed <= kTrials; ++seed) {
    const KickTrial r = run_kick(k.skill, k.ball_offset, static_cast<std::uint64_t>(seed));
    const double error = std::abs(wrap(r.direction - k.direction)) * kDeg;
    std::printf("%s seed %d: %.2f m, direction %.1f deg (error %.1f), fell before contact %d\n", k.name.c_str(),
                seed, r.distance, r.direction * kDeg, error, r.fell);
    EXPECT_TRUE(r.kicked) << k.name << " seed " << seed;
    EXPECT_FALSE(r.fell) << k.name << " seed " << seed;
    EXPECT_LT(error, kMaxDirectionErrorDeg) << k.name << " seed " << seed;
    sum += r.distance;
  }
  EXPECT_GE(sum / kTrials, kMinMeanDistance.at(family)) << k.name;
}

INSTANTIATE_TEST_SUITE_P(
    Kicks, DirectionalKick,
    ::testing::Values("forward_right", "forward_left", "in45_right", "in45_left", "out45_right", "out45_left",
                      "in90_right", "in90_left", "out90_right", "out90_left", "side_right", "side_left",
                      "behind_right", "behind_left"));

}  // namespace
}  // namespace kicklab::ik_kick_test
