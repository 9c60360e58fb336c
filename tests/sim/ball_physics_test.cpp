// The ball against rcssserver3d's recordings: a drop from 1 m (bounces of the soft contact, rest height) and
// rolls at 5 and 2 m/s (mu = infinity, drag decay, distance to rest). Run in both physics modes: Fast mode
// must stay within the same tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "physics_fixture.hpp"
#include "shared_dir.hpp"
#include "sim/world.hpp"

namespace kicklab::sim {
namespace {

using testing::BallFrame;
using testing::read_ball_recording;

struct Sample {
  double t = 0, x = 0, z = 0, speed = 0;
};

// Applies the trainer's (ball (pos p)(vel v)) and records the state after each step (t = k * cycle).
std::vector<Sample> run_ball(PhysicsMode mode, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                             double seconds) {
  SimSpec spec = default_sim_spec();
  spec.physics.mode = mode;
  World world(spec, 1);
  for (int i = 0; i < 10; ++i) world.step();  // let it settle where it starts, like the recording's ball
  world.set_ball_position(p);
  world.set_ball_velocity(v);
  std::vector<Sample> out;
  const int n = static_cast<int>(std::lround(seconds / spec.physics.cycle));
  for (int k = 1; k <= n; ++k) {
    world.step();
    const Eigen::Vector3d b = world.ball_position();
    out.push_back({k * spec.physics.cycle, b.x(), b.z(), world.ball_velocity().head<2>().norm()});
  }
  return out;
}

const Sample& at(const std::vector<Sample>& s, double t) {
  const auto k = static_cast<std::size_t>(std::lround(t / 0.02)) - 1;
  return s.at(k);
}

struct Apex {
  double t, z;
};

// Local maxima of z on the 0.04 s grid of the monitor (what the recording can show), after t > 0.1.
template <class Z>
std::vector<Apex> apexes(const std::vector<double>& ts, Z z_at) {
  std::vector<Apex> out;
  for (std::size_t i = 1; i + 1 < ts.size(); ++i) {
    if (ts[i] < 0.1) continue;
    const double a = z_at(i - 1), b = z_at(i), c = z_at(i + 1);
    if (b > a && b >= c && b > 0.045) out.push_back({ts[i], b});
  }
  return out;
}

class BallPhysics : public ::testing::TestWithParam<PhysicsMode> {};

TEST_P(BallPhysics, DropFromOneMetreBouncesLikeRcssserver3d) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d-physics/ball_drop.txt");
  std::vector<BallFrame> rec;
  for (const BallFrame& f : read_ball_recording(file))
    if (f.t_rel > 0.001) rec.push_back(f);
  ASSERT_GT(rec.size(), 100u);
  const auto sim = run_ball(GetParam(), {0, 0, 1.0}, {0, 0, 0}, rec.back().t_rel);

  std::vector<double> ts;
  for (const BallFrame& f : rec) ts.push_back(f.t_rel);
  const auto rec_apex = apexes(ts, [&](std::size_t i) { return rec[i].z; });
  const auto sim_apex = apexes(ts, [&](std::size_t i) { return at(sim, ts[i]).z; });
  ASSERT_GE(rec_apex.size(), 3u);
  ASSERT_GE(sim_apex.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    std::printf("apex %zu: rcssserver3d %.4f at %.2f s, kicklab %.4f at %.2f s\n", i, rec_apex[i].z,
                rec_apex[i].t, sim_apex[i].z, sim_apex[i].t);
    EXPECT_NEAR(sim_apex[i].z, rec_apex[i].z, 0.02 * rec_apex[i].z) << "apex " << i;
    EXPECT_NEAR(sim_apex[i].t, rec_apex[i].t, 0.041) << "apex " << i;
  }
  // The first impact dips into the soft contact.
  double rec_dip = 1.0, sim_dip = 1.0;
  for (std::size_t i = 0; i < ts.size() && ts[i] < 0.7; ++i) {
    rec_dip = std::min(rec_dip, rec[i].z);
    sim_dip = std::min(sim_dip, at(sim, ts[i]).z);
  }
  std::printf("first dip: rcssserver3d %.4f, kicklab %.4f\n", rec_dip, sim_dip);
  EXPECT_NEAR(sim_dip, rec_dip, 0.001);
  // Rest height, and when the ball stays within 1e-5 of it.
  const double rec_rest = rec.back().z, sim_rest = sim.back().z;
  auto settle = [&](auto z_at) {
    double t = 0;
    for (std::size_t i = 0; i < ts.size(); ++i)
      if (std::abs(z_at(i) - z_at(ts.size() - 1)) > 1e-5) t = ts[i];
    return t;
  };
  const double rec_settle = settle([&](std::size_t i) { return rec[i].z; });
  const double sim_settle = settle([&](std::size_t i) { return at(sim, ts[i]).z; });
  std::printf("rest: rcssserver3d %.6f from %.2f s, kicklab %.6f from %.2f s\n", rec_rest, rec_settle,
              sim_rest, sim_settle);
  EXPECT_NEAR(sim_rest, rec_rest, 1e-5);
  EXPECT_NEAR(sim_settle, rec_settle, 0.1);
}

void check_roll(PhysicsMode mode, const char* fixture, double v0) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, fixture);
  std::vector<BallFrame> rec;
  for (const BallFrame& f : read_ball_recording(file))
    if (f.t_rel > 0.001) rec.push_back(f);
  ASSERT_GT(rec.size(), 100u);
  const double x0 = -10.0;
  const auto sim = run_ball(mode, {x0, 0, 0.042}, {v0, 0, 0}, rec.back().t_rel);
  const double rec_dist = rec.back().x - x0, sim_dist = sim.back().x - x0;
  std::printf("v0 %.1f: distance to rest rcssserver3d %.4f m, kicklab %.4f m (%.2f %%)\n", v0, rec_dist,
              sim_dist, 100.0 * (sim_dist - rec_dist) / rec_dist);
  EXPECT_NEAR(sim_dist, rec_dist, 0.01 * rec_dist);
  // Speeds from the monitor positions (central difference over 0.08 s), against the same for kicklab.
  auto rec_speed = [&](double t) {
    for (std::size_t i = 1; i + 1 < rec.size(); ++i)
      if (std::abs(rec[i].t_rel - t) < 1e-6)
        return (rec[i + 1].x - rec[i - 1].x) / (rec[i + 1].t_rel - rec[i - 1].t_rel);
    return std::nan("");
  };
  for (double t : {0.5, 1.0, 2.0}) {
    const double tt = std::round(t / 0.04) * 0.04;
    const double rs = rec_speed(tt);
    const double ss = (at(sim, tt + 0.04).x - at(sim, tt - 0.04).x) / 0.08;
    std::printf("  speed at %.2f s: rcssserver3d %.3f, kicklab %.3f m/s\n", tt, rs, ss);
    EXPECT_NEAR(ss, rs, 0.02 * rs) << "at " << tt;
  }
  EXPECT_NEAR(sim.back().z, rec.back().z, 1e-4);
}

TEST_P(BallPhysics, RollAtFiveMetresPerSecondStopsWhereRcssserver3dDoes) {
  check_roll(GetParam(), "fixtures/rcssserver3d-physics/ball_roll.txt", 5.0);
}

TEST_P(BallPhysics, RollAtTwoMetresPerSecondStopsWhereRcssserver3dDoes) {
  check_roll(GetParam(), "fixtures/rcssserver3d-physics/ball_roll_2.txt", 2.0);
}

INSTANTIATE_TEST_SUITE_P(Modes, BallPhysics, ::testing::Values(PhysicsMode::Exact, PhysicsMode::Fast),
                         [](const auto& info) {
                           return info.param == PhysicsMode::Exact ? "Exact" : "Fast";
                         });

}  // namespace
}  // namespace kicklab::sim
