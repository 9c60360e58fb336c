#include "agent/motion/ik_kicks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

#include "robot/toml_reader.hpp"

namespace kicklab::agent {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr std::string_view kStandSkill = "stand";

std::filesystem::path kicks_file(const std::filesystem::path& data_dir) {
  return (data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir) / "kicks" / "ik_kicks.toml";
}

// A parameter the kick list names, checked to exist (its value is read when needed).
double named_parameter(const Parameters& params, robot::TomlReader& r, std::string_view key) {
  std::string name;
  r.require(key, name);
  if (!params.has(name)) r.fail(key, fmt::format("unknown agent parameter '{}'", name));
  return params.get(name);
}

// Runs one keyframe's macros on `targets` (rad, model order) as SkillPlayer::enter does.
void apply_ops(const Keyframe& k, std::vector<double>& targets) {
  for (const SkillOp& op : k.ops) {
    if (op.joint >= targets.size()) continue;
    switch (op.kind) {
      case SkillOp::Kind::SetTarget:
        targets[op.joint] = op.value;
        break;
      case SkillOp::Kind::IncTarget:
        targets[op.joint] += op.value;
        break;
      case SkillOp::Kind::Reset:
        targets[op.joint] = 0.0;
        break;
      case SkillOp::Kind::SetScale:
        break;
    }
  }
}

}  // namespace

IkKicks::IkKicks(const robot::RobotModel& model, const SkillLibrary& skills, const Parameters& params,
                 const std::filesystem::path& data_dir)
    : model_(model), skills_(skills), params_(params) {
  const std::filesystem::path file = kicks_file(data_dir);
  try {
    const toml::table table = robot::parse_toml_file(file);
    robot::TomlReader root(table, file.string());
    root.tables("kick", [&](robot::TomlReader& r, std::size_t) {
      IkKickDefinition k;
      r.require("name", k.name);
      r.require("skill", k.skill);
      std::string leg;
      r.require("leg", leg);
      if (leg != "left" && leg != "right") r.fail("leg", fmt::format("'{}': must be \"left\" or \"right\"", leg));
      k.leg = leg == "left" ? robot::LegSide::Left : robot::LegSide::Right;
      double direction_deg = 0.0;
      r.require("direction_deg", direction_deg);
      k.direction = direction_deg * kRadPerDeg;
      // A left kick is the right one's mirror image: the same parameters, x negated.
      bool mirrored = false;
      r.get("mirrored", mirrored);
      k.ball_offset = Eigen::Vector2d((mirrored ? -1.0 : 1.0) * named_parameter(params_, r, "ball_x"),
                                      named_parameter(params_, r, "ball_y"));
      r.strings("parameters", [&](const std::string& name, std::size_t i) {
        if (!params_.has(name)) r.fail("parameters", i, fmt::format("unknown agent parameter '{}'", name));
      });
      for (const auto& other : kicks_) {
        if (other.name == k.name) r.fail("name", fmt::format("kick '{}' listed twice", k.name));
      }
      if (!skills_.has(k.skill)) {
        r.fail("skill", fmt::format("kick '{}': {}", k.name, [&] {
                 try {
                   skills_.get(k.skill);
                 } catch (const SkillError& e) {
                   return std::string(e.what());
                 }
                 return std::string();
               }()));
      }
      const Skill& skill = skills_.get(k.skill);
      const bool has_curve = std::any_of(skill.keyframes.begin(), skill.keyframes.end(),
                                         [&](const Keyframe& f) { return f.curve && f.curve->leg == k.leg; });
      if (!has_curve) r.fail("skill", fmt::format("skill '{}' has no curve for the kick's leg", k.skill));
      kicks_.push_back(std::move(k));
    });
    root.finish();
  } catch (const robot::TomlError& e) {
    throw SkillError(e.what());
  }
}

const IkKickDefinition& IkKicks::get(std::string_view name) const {
  for (const auto& k : kicks_) {
    if (k.name == name) return k;
  }
  std::vector<std::string> names;
  for (const auto& k : kicks_) names.push_back(k.name);
  throw SkillError(fmt::format("unknown IK kick '{}' (known: {})", name, fmt::join(names, ", ")));
}

double IkKicks::reachable_fraction(std::string_view name, const Eigen::Vector2d& ball, int samples) const {
  const IkKickDefinition& kick = get(name);
  const Skill& skill = skills_.get(kick.skill);
  // The joint targets when the curve starts: the stand, then the kick's keyframes before the curve (the
  // weight shift) and the curve keyframe's own macros, as the skill player would set them.
  std::vector<double> targets(model_.joints.size(), 0.0);
  for (const auto& k : skills_.get(kStandSkill).keyframes) apply_ops(k, targets);
  const KeyframeCurve* curve = nullptr;
  for (const auto& k : skill.keyframes) {
    apply_ops(k, targets);
    if (k.curve && k.curve->leg == kick.leg) {
      curve = &*k.curve;
      break;
    }
  }
  const robot::LegSide support = kick.leg == robot::LegSide::Left ? robot::LegSide::Right : robot::LegSide::Left;
  std::array<double, 6> support_angles{};
  const auto joints = robot::leg_joints(model_, support);
  for (std::size_t i = 0; i < joints.size(); ++i) support_angles[i] = targets[joints[i]];
  const Eigen::Isometry3d ground = ik_kick::ground_in_torso(model_, support, support_angles);
  const int n = std::max(samples, 2);
  int reached = 0;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    if (robot::solve_leg_ik(model_, kick.leg, curve->curve.in_torso(t, ground, ball)).reachable) ++reached;
  }
  return static_cast<double>(reached) / n;
}

}  // namespace kicklab::agent
