// The walk engine's trajectory generator with the release's default set (ut_default.toml) on the type-0 Nao: standing, step-size
// smoothing, foot motion per phase, swing height, the pendulum's side shift, turning, odometry, stopping,
// and that every foot pose it produces is reachable by the leg IK (the hand-over to the integration).
#include "agent/motion/walk/walk_engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "robot/leg_ik.hpp"

namespace kicklab::agent::walk {
namespace {

constexpr double kCycle = 0.02;  // s, one simulator cycle

struct Fixture {
  robot::RobotModel model = robot::load_nao(0);
  // The release's defaults: the numbers below are worked out from them.
  WalkParams params = load_walk_params({walk_params_file("initial"), walk_params_file("ut_default")});
  WalkGeometry geometry = walk_geometry(model);
  WalkEngine engine{params, geometry};

  // Runs `cycles` cycles of `request`, returning every output.
  std::vector<WalkOutput> run(const WalkRequest& request, int cycles) {
    std::vector<WalkOutput> out;
    for (int i = 0; i < cycles; ++i) out.push_back(engine.step(request, kCycle));
    return out;
  }
  // Runs until the swing leg changes (the first cycle of a new phase), returning that cycle's output.
  WalkOutput run_to_phase_start(const WalkRequest& request) {
    WalkOutput last = engine.step(request, kCycle);
    for (int i = 0; i < 1000; ++i) {
      const WalkOutput next = engine.step(request, kCycle);
      if (next.left_swing != last.left_swing) return next;
      last = next;
    }
    ADD_FAILURE() << "no phase switch";
    return last;
  }
  // The outputs of one whole phase, starting at a phase start.
  // Consecutive calls return consecutive phases (the first cycle of the next one is kept for it).
  std::vector<WalkOutput> one_phase(const WalkRequest& request) {
    std::vector<WalkOutput> phase{next_phase_start ? *next_phase_start : run_to_phase_start(request)};
    for (;;) {
      const WalkOutput next = engine.step(request, kCycle);
      if (next.left_swing != phase.front().left_swing) {
        next_phase_start = next;
        break;
      }
      phase.push_back(next);
    }
    return phase;
  }
  std::optional<WalkOutput> next_phase_start;
  double stand_z() const { return geometry.hip_z - params.walk_height; }
};

double yaw_of(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d forward = pose.linear() * Eigen::Vector3d::UnitY();
  return std::atan2(-forward.x(), forward.y());  // counter-clockwise from +y
}

constexpr int kConverged = 300;  // cycles: 0.97^300 ~ 1e-4 of the request left to go

TEST(WalkEngine, GeometryOfType0) {
  Fixture f;
  EXPECT_NEAR(f.geometry.hip_z, -0.115, 1e-9);
  EXPECT_NEAR(f.geometry.foot_y, 0.025, 1e-9);
}

TEST(WalkEngine, ZeroRequestStandsStill) {
  Fixture f;
  const auto out = f.run({}, 100);
  for (const auto& o : out) {
    EXPECT_FALSE(o.walking);
    EXPECT_EQ(o.swing_height, 0.0);
    EXPECT_EQ(o.odometry_translation.norm(), 0.0);
    EXPECT_EQ(o.odometry_rotation, 0.0);
    EXPECT_EQ(o.groin, 0.0);
    EXPECT_TRUE(o.left_foot.isApprox(out.front().left_foot, 0.0));
    EXPECT_TRUE(o.right_foot.isApprox(out.front().right_foot, 0.0));
  }
  // Feet under the hips at -walk_height, foot_separation apart, fwd_offset ahead.
  EXPECT_NEAR(out[0].left_foot.translation().x(), -0.05, 1e-12);
  EXPECT_NEAR(out[0].right_foot.translation().x(), 0.05, 1e-12);
  EXPECT_NEAR(out[0].left_foot.translation().y(), 0.025 + 0.0025, 1e-12);
  EXPECT_NEAR(out[0].left_foot.translation().z(), -0.115 - 0.175, 1e-12);
}

TEST(WalkEngine, StepSizesFollowThePGainAndNeverExceedTheMax) {
  Fixture f;
  const auto out = f.run({5.0, -5.0, 5.0}, 400);  // clamped to (1, -1, 1)
  for (int n = 1; n <= 400; ++n) {
    const double expected = 1.0 - std::pow(0.97, n);
    ASSERT_NEAR(out[n - 1].step_forward, 0.050 * expected, 1e-12) << n;
    ASSERT_NEAR(out[n - 1].step_side, -0.040 * expected, 1e-12) << n;
    ASSERT_NEAR(out[n - 1].step_turn, 1.22 * expected, 1e-12) << n;
    ASSERT_LE(std::abs(out[n - 1].step_forward), 0.050);
  }
  EXPECT_NEAR(out[99].step_forward, 0.04762, 1e-5);  // 0.05 (1 - 0.97^100)
}

TEST(WalkEngine, ComErrorSlowsTheSteps) {
  Fixture f;
  // Half way between normal (7.5 mm) and acceptable (12.5 mm): e = 0.5, slow = 1 - 1/1.5 = 1/3.
  const auto out = f.run({1.0, 0.0, 0.0, 0.010}, 600);
  EXPECT_NEAR(out.back().step_forward, 0.050 / 3.0, 1e-5);
  Fixture g;
  EXPECT_NEAR(g.run({1.0, 0.0, 0.0, 0.020}, 600).back().step_forward, 0.0, 1e-12);  // beyond acceptable
}

TEST(WalkEngine, FullForwardMovesStanceBackAndSwingForwardByAStep) {
  Fixture f;
  const WalkRequest full{1.0, 0.0, 0.0};
  f.run(full, kConverged);
  for (int p = 0; p < 4; ++p) {
    const auto phase = f.one_phase(full);
    const bool left_swing = phase.front().left_swing;
    const auto foot_y = [&](const WalkOutput& o, bool swing) {
      return ((swing == left_swing) ? o.left_foot : o.right_foot).translation().y();
    };
    const double stance_move = foot_y(phase.back(), false) - foot_y(phase.front(), false);
    const double swing_move = foot_y(phase.back(), true) - foot_y(phase.front(), true);
    // Over the phase's cycles after its first: (n - 1) / n of a step for the stance foot.
    const double cycles_fraction = (phase.size() - 1.0) * kCycle / 0.38;
    EXPECT_NEAR(stance_move, -0.050 * cycles_fraction, 1e-4) << p;
    EXPECT_NEAR(swing_move, 0.050, 0.0025) << p;  // from -step/2 to +step/2 (within 5%)
    EXPECT_GE(phase.size(), 18u);
    EXPECT_LE(phase.size(), 20u);
  }
}

// swing_shape: the same step, the swing's peak speed from pi/2 times its mean (raised cosine) down to the
// mean (constant speed): what lets a fast step land where it was asked to on speed-limited hip motors.
TEST(WalkEngine, SwingShapeLowersThePeakSwingSpeedForTheSameStep) {
  for (const double shape : {0.0, 0.5, 1.0}) {
    Fixture f;
    f.params.swing_shape = shape;
    f.engine.set_params(f.params);
    const WalkRequest full{1.0, 0.0, 0.0};
    f.run(full, kConverged);
    const auto phase = f.one_phase(full);
    const bool left_swing = phase.front().left_swing;
    const auto swing_y = [&](const WalkOutput& o) { return (left_swing ? o.left_foot : o.right_foot).translation().y(); };
    double peak = 0.0;
    for (std::size_t i = 1; i < phase.size(); ++i) peak = std::max(peak, swing_y(phase[i]) - swing_y(phase[i - 1]));
    EXPECT_NEAR(swing_y(phase.back()) - swing_y(phase.front()), 0.050, 0.0025) << shape;
    // The moving window: fraction_moving 0.6 of 0.38 s, 11.4 cycles for the 50 mm step.
    const double mean = 0.050 / (0.6 * 0.38 / kCycle);
    const double expected = ((1.0 - shape) * std::numbers::pi / 2.0 + shape) * mean;
    EXPECT_NEAR(peak, expected, 0.08 * expected) << shape;
  }
}

TEST(WalkEngine, SwingHeightPeaksMidAirAndIsZeroOnTheGround) {
  Fixture f;
  const WalkRequest full{1.0, 0.0, 0.0};
  f.run(full, kConverged);
  for (int p = 0; p < 4; ++p) {
    const auto phase = f.one_phase(full);
    double peak = 0.0;
    for (const auto& o : phase) {
      const auto& swing = o.left_swing ? o.left_foot : o.right_foot;
      const auto& stance = o.left_swing ? o.right_foot : o.left_foot;
      EXPECT_NEAR(stance.translation().z(), f.stand_z(), 1e-12);
      const double height = swing.translation().z() - f.stand_z();
      if (o.phase <= 0.2 || o.phase >= 0.8) {
        EXPECT_NEAR(height, 0.0, 1e-12) << o.phase;
      }
      if (std::abs(o.phase - 0.5) < 0.03) {
        EXPECT_NEAR(height, 0.020, 0.0005) << o.phase;
      }
      peak = std::max(peak, height);
    }
    EXPECT_NEAR(peak, 0.020, 0.0005);
    EXPECT_LE(peak, 0.020 + 1e-12);
  }
}

TEST(WalkEngine, SideShiftAlternatesTowardTheStanceFoot) {
  Fixture f;
  const WalkRequest full{1.0, 0.0, 0.0};
  f.run(full, kConverged);
  int sign = 0;
  for (int p = 0; p < 6; ++p) {
    const auto phase = f.one_phase(full);
    const WalkOutput& mid = phase[phase.size() / 2];
    // Feet relative to the torso move opposite to its lean: right stance (left swing) -> feet toward -x.
    const double feet_x = 0.5 * (mid.left_foot.translation().x() + mid.right_foot.translation().x());
    EXPECT_GT(mid.shift, 0.019);  // ~shift_amount at mid-stance
    EXPECT_NEAR(std::abs(feet_x), mid.shift, 1e-12);
    EXPECT_EQ(feet_x < 0.0, mid.left_swing);
    const int now = feet_x < 0.0 ? -1 : 1;
    if (p > 0) {
      EXPECT_EQ(now, -sign) << p;
    }
    sign = now;
    // At the switches the torso is back over the middle (the pendulums join there).
    EXPECT_LT(phase.front().shift, 0.3 * 0.020);
    EXPECT_LT(phase.back().shift, 0.3 * 0.020);
  }
}

TEST(WalkEngine, TurningOpensTheTurningSideThroughTheGroin) {
  for (const double turn : {1.0, -1.0}) {
    Fixture f;
    // Without the swing ankle pitch the feet's orientations are pure yaws, read back exactly.
    f.params.swing_ankle_offset = 0.0;
    f.engine.set_params(f.params);
    const WalkRequest request{0.0, 0.0, turn};
    f.run(request, kConverged);
    double min_groin = 0.0;
    for (int p = 0; p < 4; ++p) {
      for (const auto& o : f.one_phase(request)) {
        EXPECT_LE(o.groin, 0.0);
        min_groin = std::min(min_groin, o.groin);
        const double left_yaw = yaw_of(o.left_foot);
        const double right_yaw = yaw_of(o.right_foot);
        if (turn > 0) {  // left foot opens counter-clockwise, the right one stays straight
          EXPECT_GE(left_yaw, -1e-12);
          EXPECT_NEAR(right_yaw, 0.0, 1e-12);
          EXPECT_NEAR(o.groin, -left_yaw, 1e-9);
        } else {
          EXPECT_LE(right_yaw, 1e-12);
          EXPECT_NEAR(left_yaw, 0.0, 1e-12);
          EXPECT_NEAR(o.groin, right_yaw, 1e-9);
        }
      }
    }
    EXPECT_NEAR(min_groin, -1.22, 0.01) << turn;
  }
}

TEST(WalkEngine, OdometryOverPhasesIsTheStepSize) {
  struct Case {
    WalkRequest request;
    int phases;
    double expected_x, expected_y, expected_rot;
  };
  // Forward 10 phases * 50 mm; side 10 * 40 mm to the left (-x); turn 20 phases = 10 turn steps * 1.22.
  const std::vector<Case> cases = {
      {{1.0, 0.0, 0.0}, 10, 0.0, 0.5, 0.0},
      {{-1.0, 0.0, 0.0}, 10, 0.0, -0.5, 0.0},
      {{0.0, 1.0, 0.0}, 10, -0.4, 0.0, 0.0},
      {{0.0, -1.0, 0.0}, 10, 0.4, 0.0, 0.0},
      {{0.0, 0.0, 1.0}, 20, 0.0, 0.0, 12.2},
      {{0.0, 0.0, -1.0}, 20, 0.0, 0.0, -12.2},
  };
  for (const auto& c : cases) {
    Fixture f;
    f.run(c.request, kConverged);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double rot = 0.0;
    const WalkOutput first = f.run_to_phase_start(c.request);
    bool swing = first.left_swing;
    sum += first.odometry_translation;
    rot += first.odometry_rotation;
    int switches = 0;
    while (switches < c.phases) {
      const WalkOutput o = f.engine.step(c.request, kCycle);
      if (o.left_swing != swing) {
        ++switches;
        swing = o.left_swing;
        if (switches == c.phases) break;  // this cycle belongs to the next phase
      }
      sum += o.odometry_translation;
      rot += o.odometry_rotation;
    }
    const double tol_t = 0.05 * std::max(std::abs(c.expected_x), std::abs(c.expected_y)) + 1e-9;
    EXPECT_NEAR(sum.x(), c.expected_x, tol_t + 0.05 * 0.05);
    EXPECT_NEAR(sum.y(), c.expected_y, tol_t + 0.05 * 0.05);
    EXPECT_NEAR(rot, c.expected_rot, 0.05 * std::abs(c.expected_rot) + 1e-9);
  }
}

TEST(WalkEngine, ZeroRequestStopsAtThePhaseSwitch) {
  Fixture f;
  f.run({1.0, 0.0, 0.0}, kConverged);
  const auto out = f.run({}, 40);  // one phase is 19 cycles
  EXPECT_FALSE(out.back().walking);
  int walking_cycles = 0;
  for (const auto& o : out) walking_cycles += o.walking ? 1 : 0;
  EXPECT_LE(walking_cycles, 20);
  EXPECT_NEAR(out.back().left_foot.translation().y(), 0.025 + 0.0025, 1e-12);
  EXPECT_NEAR(out.back().right_foot.translation().z(), f.stand_z(), 1e-12);
}

// With stop_step_fraction < 1 a stop from full speed takes slowing steps: the walk goes on until every
// smoothed step is within the fraction of its maximum and stops at that phase switch.
TEST(WalkEngine, ZeroRequestDecaysTheStepsBeforeStopping) {
  Fixture f;
  f.params.stop_step_fraction = 0.1;
  f.engine.set_params(f.params);
  f.run({1.0, 0.0, 0.0}, kConverged);
  const auto out = f.run({}, 400);
  int walking_cycles = 0;
  double last_step = 0.0;
  for (const auto& o : out) {
    if (!o.walking) break;
    ++walking_cycles;
    last_step = o.step_forward;
  }
  EXPECT_FALSE(out.back().walking);
  // From ~0.05 m the P-smoothing (0.03 per cycle) needs ln(10) / 0.03 ~ 77 cycles to fall under 10%, then
  // the phase ends: more than one phase (19 cycles), less than 77 + 19.
  EXPECT_GT(walking_cycles, 60);
  EXPECT_LE(walking_cycles, 77 + 19);
  EXPECT_LE(last_step, 0.1 * f.params.max_step_size_x + 1e-12);
  EXPECT_GT(last_step, 0.0);
}

TEST(WalkEngine, EveryFootPoseOfTheReleaseSetIsReachableForType0) {
  const std::vector<WalkRequest> requests = {
      {1.0, 0.0, 0.0},  {-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0},  {0.0, -1.0, 0.0},
      {0.0, 0.0, 1.0},  {0.0, 0.0, -1.0}, {1.0, 1.0, 1.0},  {1.0, -1.0, -1.0},
      {0.5, -0.5, 1.0}, {-0.5, 0.0, 0.5},
  };
  // Not in the list: full backward with a full turn, (-1, 0, 1) and (-1, 1, -1), needs the turning leg's
  // hip yaw-pitch at -90.2 degrees at its widest (limit -90): the initial set's 70-degree turn step with a
  // foot 25 mm behind is at the joint's end. The integration must limit the turn step when walking back.
  constexpr int kFiveSeconds = 250;
  for (const auto& request : requests) {
    Fixture f;
    int checked = 0;
    int failures = 0;
    for (int i = 0; i < kFiveSeconds; ++i) {
      const WalkOutput o = f.engine.step(request, kCycle);
      for (const bool left : {true, false}) {
        const auto side = left ? robot::LegSide::Left : robot::LegSide::Right;
        const auto ik = robot::solve_leg_ik(f.model, side, left ? o.left_foot : o.right_foot);
        if (!ik.reachable && failures++ == 0) {
          ADD_FAILURE() << "request (" << request.forward << ", " << request.side << ", " << request.turn
                        << ") cycle " << i << (left ? " left: " : " right: ") << ik.why;
        }
        if (ik.reachable) {
          EXPECT_LT(ik.position_error, 1e-6);
        }
        ++checked;
      }
    }
    EXPECT_EQ(checked, 2 * kFiveSeconds);
    EXPECT_EQ(failures, 0);
  }
}

}  // namespace
}  // namespace kicklab::agent::walk
