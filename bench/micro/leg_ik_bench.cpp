// Leg IK cost (ns per solve): the walk calls it for both legs every cycle, the kick optimizers millions of
// times. A walk-like foot pose per iteration from a fixed set (so branch prediction does not see one pose),
// for the full solve and the fixed-yaw-pitch variant, and the leg-only FK it is checked against.
#include <benchmark/benchmark.h>

#include <array>
#include <numbers>
#include <vector>

#include "robot/leg_ik.hpp"
#include "robot/model.hpp"

namespace kicklab::bench {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Foot poses of a walk: lifted 2-5 cm, +-2 cm forward, tilted +-10 degrees, toes out 5-15 degrees.
std::vector<Eigen::Isometry3d> walk_poses(const robot::RobotModel& model) {
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::Vector3d foot = model.bodies[model.body_by_name("rfoot")].position;
  for (const double lift : {0.02, 0.05}) {
    for (const double forward : {-0.02, 0.02}) {
      for (const double tilt : {-10.0, 10.0}) {
        for (const double yaw : {5.0, 15.0}) {
          Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
          t.linear() = (Eigen::AngleAxisd(-yaw * kDeg, Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(tilt * kDeg, Eigen::Vector3d::UnitX()) *
                        Eigen::AngleAxisd(tilt * kDeg, Eigen::Vector3d::UnitY()))
                           .toRotationMatrix();
          t.translation() = foot + Eigen::Vector3d(0, forward, lift);
          poses.push_back(t);
        }
      }
    }
  }
  return poses;
}

void BM_LegIk(benchmark::State& state) {
  const robot::RobotModel model = robot::load_nao(static_cast<int>(state.range(0)));
  const std::vector<Eigen::Isometry3d> poses = walk_poses(model);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(robot::solve_leg_ik(model, robot::LegSide::Right, poses[i]));
    i = (i + 1) % poses.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LegIk)->Arg(0)->Arg(4);

void BM_LegIkWithYawPitch(benchmark::State& state) {
  const robot::RobotModel model = robot::load_nao(0);
  const std::vector<Eigen::Isometry3d> poses = walk_poses(model);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        robot::solve_leg_ik_with_yaw_pitch(model, robot::LegSide::Right, poses[i], -0.2));
    i = (i + 1) % poses.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LegIkWithYawPitch);

void BM_LegFootPose(benchmark::State& state) {
  const robot::RobotModel model = robot::load_nao(0);
  const std::array<double, 6> q = {-0.2, 0.1, 0.4, -0.8, 0.4, -0.1};
  for (auto _ : state) benchmark::DoNotOptimize(robot::leg_foot_pose(model, robot::LegSide::Right, q));
}
BENCHMARK(BM_LegFootPose);

}  // namespace
}  // namespace kicklab::bench
