#include <fmt/format.h>

#include <Eigen/Geometry>
#include <numbers>

#include "agent/motion/skill_expand.hpp"
#include "robot/leg_ik.hpp"

namespace kicklab::agent::skill_detail {

std::vector<SkillOp> setfoot_ops(const robot::RobotModel& model, Limb leg, const std::array<double, 6>& pose,
                                 std::string_view where) {
  constexpr double kRadPerDeg = std::numbers::pi / 180.0;
  Eigen::Isometry3d foot = Eigen::Isometry3d::Identity();
  foot.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);
  foot.linear() = (Eigen::AngleAxisd(pose[5] * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pose[3] * kRadPerDeg, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(pose[4] * kRadPerDeg, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  const auto side = leg == Limb::LegLeft ? robot::LegSide::Left : robot::LegSide::Right;
  const robot::LegIkResult ik = robot::solve_leg_ik(model, side, foot);
  if (!ik.reachable) throw SkillError(fmt::format("{}: setfoot target unreachable: {}", where, ik.why));
  const auto joints = robot::leg_joints(model, side);
  std::vector<SkillOp> ops;
  for (std::size_t i = 0; i < joints.size(); ++i)
    ops.push_back({SkillOp::Kind::SetTarget, joints[i], ik.angles[i]});
  return ops;
}

}  // namespace kicklab::agent::skill_detail
