#include <fmt/format.h>

#include <cmath>

#include "agent/motion/skill.hpp"

namespace kicklab::agent {

namespace {

// The model's joint names say the side: l.. / r.. (lae1, rle3); the head's joints are their own mirror.
std::string partner_name(std::string_view effector) {
  std::string out(effector);
  if (!out.empty() && out[0] == 'l') {
    out[0] = 'r';
  } else if (!out.empty() && out[0] == 'r') {
    out[0] = 'l';
  }
  return out;
}

// Axes of a mirrored pair must be mirror images up to sign; anything else is not a mirror-symmetric model.
constexpr double kMinAxisAlignment = 0.99;

}  // namespace

MirroredJoint mirror_joint(const robot::RobotModel& model, std::size_t joint) {
  const auto& spec = model.joints.at(joint);
  const std::string name = partner_name(spec.effector);
  const std::size_t partner = model.joint_by_effector(name);
  if (partner == robot::RobotModel::npos) {
    throw SkillError(fmt::format("{}: joint '{}' has no mirror joint '{}'", model.name, spec.effector, name));
  }
  // Mirroring x -> -x turns a rotation axis (a pseudovector) a into (a.x, -a.y, -a.z).
  const Eigen::Vector3d& a = spec.axis;
  const Eigen::Vector3d mirrored_axis(a.x(), -a.y(), -a.z());
  const double alignment = mirrored_axis.dot(model.joints[partner].axis);
  if (std::abs(alignment) < kMinAxisAlignment) {
    throw SkillError(fmt::format("{}: the axes of '{}' and '{}' are not mirror images (dot {:.3f})",
                                 model.name, spec.effector, name, alignment));
  }
  return MirroredJoint{partner, alignment > 0.0 ? 1.0 : -1.0};
}

}  // namespace kicklab::agent
