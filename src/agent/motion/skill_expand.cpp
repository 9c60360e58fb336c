#include "agent/motion/skill_expand.hpp"

#include <numbers>

#include "agent/motion/skill_parser.hpp"

namespace kicklab::agent::skill_detail {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

Limb mirrored(Limb limb) {
  switch (limb) {
    case Limb::ArmLeft:
      return Limb::ArmRight;
    case Limb::ArmRight:
      return Limb::ArmLeft;
    case Limb::LegLeft:
      return Limb::LegRight;
    case Limb::LegRight:
      return Limb::LegLeft;
    case Limb::Head:
      return Limb::Head;
  }
  return limb;
}

}  // namespace

Skill expand(const robot::RobotModel& model, const SkillSource& source) {
  Skill skill;
  skill.name = source.name;
  skill.where = source.where;
  skill.model = &model;
  for (const auto& k : source.keyframes) {
    Keyframe out;
    out.wait = k.wait;
    out.where = k.where;
    for (const auto& m : k.macros) {
      switch (m.kind) {
        case Macro::Kind::SetTarget:
        case Macro::Kind::IncTarget:
          for (const auto& jv : m.joints) {
            out.ops.push_back(
                {m.kind == Macro::Kind::SetTarget ? SkillOp::Kind::SetTarget : SkillOp::Kind::IncTarget,
                 jv.joint, jv.value * kRadPerDeg});
          }
          break;
        case Macro::Kind::SetScale:
          for (const auto& jv : m.joints) out.ops.push_back({SkillOp::Kind::SetScale, jv.joint, jv.value});
          break;
        case Macro::Kind::Reset:
          for (Limb limb : m.limbs) {
            for (std::size_t j : limb_joints(model, limb)) out.ops.push_back({SkillOp::Kind::Reset, j, 0.0});
          }
          break;
        case Macro::Kind::SetFoot:
          for (const auto& op : setfoot_ops(model, m.limbs.front(), m.pose, m.where)) out.ops.push_back(op);
          break;
        case Macro::Kind::Curve: {
          std::vector<ik_kick::FootWaypoint> waypoints;
          for (const auto& p : m.points) {
            waypoints.push_back({Eigen::Vector3d(p[0], p[1], p[2]),
                                 Eigen::Vector3d(p[3], p[4], p[5]) * kRadPerDeg});
          }
          const auto leg = m.limbs.front() == Limb::LegLeft ? robot::LegSide::Left : robot::LegSide::Right;
          out.curve.emplace(KeyframeCurve{leg, ik_kick::KickCurve(std::move(waypoints)), m.where});
          break;
        }
      }
    }
    skill.keyframes.push_back(std::move(out));
  }
  return skill;
}

SkillSource mirror(const robot::RobotModel& model, const SkillSource& source, std::string name,
                   std::string where) {
  SkillSource out;
  out.name = std::move(name);
  out.where = std::move(where);
  for (const auto& k : source.keyframes) {
    SourceKeyframe mk = k;
    for (auto& m : mk.macros) {
      for (auto& jv : m.joints) {
        const MirroredJoint mj = mirror_joint(model, jv.joint);
        jv.joint = mj.joint;
        // A scale is a gain factor, the same on both sides; an angle takes the mirrored axis's sign.
        if (m.kind != Macro::Kind::SetScale) jv.value *= mj.sign;
      }
      for (auto& limb : m.limbs) limb = mirrored(limb);
      if (m.kind == Macro::Kind::SetFoot) {
        m.pose[0] = -m.pose[0];  // x (right)
        m.pose[3] = -m.pose[3];  // roll (about the forward axis)
        m.pose[5] = -m.pose[5];  // yaw
      }
      for (auto& p : m.points) {  // a curve's control points mirror as setfoot's pose
        p[0] = -p[0];
        p[3] = -p[3];
        p[5] = -p[5];
      }
    }
    out.keyframes.push_back(std::move(mk));
  }
  return out;
}

}  // namespace kicklab::agent::skill_detail
