#include "agent/motion/param_kick/param_kick.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot/kinematics.hpp"

namespace kicklab::agent {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr std::string_view kPrefix = "param_kick.";
constexpr std::array<std::string_view, kKickPhases> kPhaseKeys = {
    "phase.sway_s", "phase.step_s", "phase.transfer_s", "phase.raise_s",
    "phase.backward_s", "phase.strike_s", "phase.forward_s"};
constexpr std::array<std::string_view, kKickPhases> kPhaseNames = {"sway",     "step",   "transfer", "raise",
                                                                   "backward", "strike", "forward"};

double get(const Parameters& p, std::string_view key) { return p.get(std::string(kPrefix) + std::string(key)); }

std::size_t side_index(robot::LegSide s) { return s == robot::LegSide::Left ? 0 : 1; }

// Torso orientation: roll (about y, the lateral bend) after pitch (about x; negative = top forward).
Eigen::Matrix3d torso_rotation(double roll, double pitch) {
  return (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A sole pitched `pitch` toe down: rotation about x by -pitch (+x rotation lifts the toe).
Eigen::Matrix3d sole_rotation(double pitch) { return Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

Eigen::Isometry3d pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = p;
  return t;
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  const Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
  return pose(qa.slerp(s, qb).toRotationMatrix(), (1.0 - s) * a.translation() + s * b.translation());
}

}  // namespace

double ParamKickParams::duration() const {
  double sum = 0.0;
  for (const double t : phase_s) sum += t;
  return sum;
}

const std::array<std::string, 12>& param_kick_names() {
  static const std::array<std::string, 12> names = {"xToe0", "zToe0", "angT0", "angFS0", "xToe",  "zToe",
                                                    "angT1", "angFS1", "xToe2", "zToe2", "angT2", "angFS2"};
  return names;
}

std::string param_kick_key(const std::string& name) { return std::string(kPrefix) + name; }

ParamKickParams ParamKickParams::from(const Parameters& p) {
  ParamKickParams k;
  const auto& names = param_kick_names();
  for (std::size_t i = 0; i < 3; ++i) {
    KickPosition& pos = k.positions[i];
    pos.x_toe = p.get(param_kick_key(names[4 * i]));
    pos.z_toe = p.get(param_kick_key(names[4 * i + 1]));
    pos.torso_pitch = p.get(param_kick_key(names[4 * i + 2])) * kRadPerDeg;
    pos.sole_pitch = p.get(param_kick_key(names[4 * i + 3])) * kRadPerDeg;
  }
  for (std::size_t i = 0; i < kKickPhases; ++i) {
    k.phase_s[i] = p.get_positive(std::string(kPrefix) + std::string(kPhaseKeys[i]));
  }
  k.ankle_spacing = get(p, "stance.ankle_spacing_m");
  k.bend = get(p, "stance.bend_deg") * kRadPerDeg;
  k.stance_torso_pitch = get(p, "stance.torso_pitch_deg") * kRadPerDeg;
  k.step_forward = get(p, "step.forward_m");
  k.step_height = get(p, "step.height_m");
  k.sway_lateral = get(p, "balance.sway_lateral_m");
  k.sway_forward = get(p, "balance.sway_forward_m");
  k.support_lateral = get(p, "balance.support_lateral_m");
  k.support_forward = get(p, "balance.support_forward_m");
  k.balance_iterations = static_cast<int>(get(p, "balance.iterations"));
  k.hip_rise = get(p, "height.hip_rise_m");
  k.raised_hip = get(p, "height.raised_hip_m");
  k.lift_x_toe = get(p, "lift.x_toe_m");
  k.lift_z_toe = get(p, "lift.z_toe_m");
  k.lift_sole_pitch = get(p, "lift.sole_deg") * kRadPerDeg;
  k.swing_lateral = get(p, "swing.lateral_m");
  k.gain_scale = p.get_positive(std::string(kPrefix) + "swing.gain_scale");
  k.feed_forward = get(p, "swing.feed_forward");
  k.reach_margin = get(p, "swing.reach_margin_m");
  k.lead = get(p, "swing.lead_s");
  k.search_step = p.get_positive(std::string(kPrefix) + "ik.search_step_deg") * kRadPerDeg;
  k.search_max = get(p, "ik.search_max_deg") * kRadPerDeg;
  k.search_refine = static_cast<int>(get(p, "ik.search_refine"));
  return k;
}

ParamKick::ParamKick(const robot::RobotModel& model, ParamKickParams params)
    : model_(model), params_(std::move(params)) {
  foot_bodies_ = {model.body_by_name("lfoot"), model.body_by_name("rfoot")};
  for (const robot::LegSide s : {robot::LegSide::Left, robot::LegSide::Right}) {
    const std::size_t hip_pitch = robot::leg_joints(model, s)[2];
    const auto joints = robot::leg_joints(model, s);
    const Eigen::Vector3d knee = model.joints[joints[3]].anchor, ankle = model.joints[joints[4]].anchor;
    hip_anchor_[side_index(s)] = model.joints[hip_pitch].anchor;
    ankle_in_foot_[side_index(s)] = ankle - model.bodies[foot_bodies_[side_index(s)]].position;
    leg_reach_[side_index(s)] = (knee - hip_anchor_[side_index(s)]).norm() + (ankle - knee).norm();
  }
}

Eigen::Vector3d ParamKick::sole_offset(robot::LegSide side) const {
  const robot::BodySpec& foot = model_.bodies[foot_bodies_[side_index(side)]];
  return {0.0, 0.0, -0.5 * foot.shape.box_size.z()};
}

Eigen::Vector3d ParamKick::toe_offset(robot::LegSide side) const {
  const robot::BodySpec& foot = model_.bodies[foot_bodies_[side_index(side)]];
  return {0.0, 0.5 * foot.shape.box_size.y(), -0.5 * foot.shape.box_size.z()};
}

Eigen::Isometry3d ParamKick::within_reach(robot::LegSide side, Eigen::Isometry3d foot, const Eigen::Vector3d* back,
                                          bool& pulled) const {
  const std::size_t i = side_index(side);
  const Eigen::Vector3d d = foot.rotation() * ankle_in_foot_[i] + foot.translation() - hip_anchor_[i];
  const double reach = leg_reach_[i] - params_.reach_margin;
  pulled = d.norm() > reach;
  if (!pulled) return foot;
  if (back != nullptr) {
    // |d - s u| = reach for the smallest s > 0 (u = the forward direction, -back).
    const Eigen::Vector3d u = -*back;
    const double du = d.dot(u);
    const double disc = du * du - d.squaredNorm() + reach * reach;
    if (disc >= 0.0 && du - std::sqrt(disc) > 0.0) {
      foot.translation() -= (du - std::sqrt(disc)) * u;
      return foot;
    }
  }
  foot.translation() += d.normalized() * reach - d;
  return foot;
}

ParamKick::Leg ParamKick::solve_leg(robot::LegSide side, const Eigen::Isometry3d& torso,
                                    const Eigen::Isometry3d& sole, const double* yaw_pitch,
                                    bool yaw_pitch_fallback) const {
  bool pulled = false;
  const Eigen::Vector3d back = torso.rotation().transpose() * -Eigen::Vector3d::UnitY();
  const Eigen::Isometry3d foot = within_reach(side, torso.inverse() * sole * Eigen::Translation3d(-sole_offset(side)),
                                              side == kicking_ ? &back : nullptr, pulled);
  // Solved freely first (rcssserver3d has two yaw-pitch hinges, no shared motor); when that needs a yaw-pitch
  // beyond its range (the bent torso turns the feet's targets), again with the yaw-pitch at its limit and
  // the foot's turn about its normal left free (a Newton search of full solves: only then).
  (void)yaw_pitch;
  robot::LegIkResult r = robot::solve_leg_ik(model_, side, foot);
  if (!r.reachable && yaw_pitch_fallback) {
    const robot::JointSpec& j = model_.joints[robot::leg_joints(model_, side)[0]];
    const double limited = std::clamp(r.angles[0], j.min_angle, j.max_angle);
    robot::LegIkResult fixed = robot::solve_leg_ik_with_yaw_pitch(model_, side, foot, limited);
    if (fixed.reachable) r = std::move(fixed);
  }
  // reachable here: within the joint limits (the stretch is reported separately by `why`).
  return Leg{r.angles, r.reachable, pulled ? std::string("beyond the leg's stretch") : r.why};
}

template <class Ok>
double ParamKick::nearest_feasible(Ok ok) const {
  const int steps = params_.search_step > 0.0 ? static_cast<int>(params_.search_max / params_.search_step) : 0;
  for (int k = 1; k <= steps; ++k) {
    for (const double sign : {1.0, -1.0}) {
      double bad = sign * (k - 1) * params_.search_step, good = sign * k * params_.search_step;
      if (!ok(good)) continue;
      for (int i = 0; i < params_.search_refine; ++i) {
        const double mid = 0.5 * (bad + good);
        (ok(mid) ? good : bad) = mid;
      }
      return good;
    }
  }
  return 0.0;
}

ParamKick::Solution ParamKick::solve(const KickFrame& f) const {
  Solution out{{}, {}, f.torso};
  out.support = solve_leg(support_, f.torso, f.support_sole, nullptr);
  if (!out.support.reachable) {
    // The torso pitch the support hip can give: turn the torso about the support hip's pitch axis.
    const Eigen::Vector3d hip_local = hip_anchor_[side_index(support_)];
    const Eigen::Vector3d hip = f.torso * hip_local;
    const auto turned = [&](double d) {
      const Eigen::Matrix3d r = f.torso.rotation() * Eigen::AngleAxisd(d, Eigen::Vector3d::UnitX()).toRotationMatrix();
      return pose(r, hip - r * hip_local);
    };
    const double d = nearest_feasible([&](double x) { return solve_leg(support_, turned(x), f.support_sole, nullptr, false).reachable; });
    if (d != 0.0) {
      out.torso = turned(d);
      const std::string why = out.support.why;
      out.support = solve_leg(support_, out.torso, f.support_sole, nullptr);
      out.support.reachable = false;
      out.support.why = why;
    }
  }
  const double yaw_pitch = out.support.angles[0];
  out.kick = solve_leg(kicking_, out.torso, f.kick_sole, &yaw_pitch);
  if (!out.kick.reachable) {
    // The sole pitch the kicking ankle can give at this toe position: turn the foot about its toe tip.
    const Eigen::Vector3d toe_local = toe_offset(kicking_) - sole_offset(kicking_);
    const Eigen::Vector3d toe = f.kick_sole * toe_local;
    const auto turned = [&](double d) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(d, Eigen::Vector3d::UnitX()).toRotationMatrix() * f.kick_sole.rotation();
      return pose(r, toe - r * toe_local);
    };
    const double d = nearest_feasible([&](double x) { return solve_leg(kicking_, out.torso, turned(x), &yaw_pitch, false).reachable; });
    if (d != 0.0) {
      const std::string why = out.kick.why;
      out.kick = solve_leg(kicking_, out.torso, turned(d), &yaw_pitch);
      out.kick.reachable = false;
      out.kick.why = why;
    }
  } else if (!out.kick.why.empty()) {
    out.kick.reachable = false;  // pulled back to the stretch
  }
  if (out.support.reachable && !out.support.why.empty()) out.support.reachable = false;
  return out;
}

Eigen::Vector3d ParamKick::com(const KickFrame& f) const {
  const Solution sol = solve(f);
  const Leg& support = sol.support;
  const Leg& kick = sol.kick;
  std::vector<double> angles = start_angles_;
  const auto sj = robot::leg_joints(model_, support_);
  const auto kj = robot::leg_joints(model_, kicking_);
  for (std::size_t i = 0; i < 6; ++i) {
    angles[sj[i]] = support.angles[i];
    angles[kj[i]] = kick.angles[i];
  }
  const robot::BodyPoses poses = robot::forward_kinematics(model_, angles);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t b = 0; b < model_.bodies.size(); ++b) {
    sum += model_.bodies[b].mass * poses[b].translation();
    mass += model_.bodies[b].mass;
  }
  return sol.torso * (sum / mass);
}

void ParamKick::balance(KickFrame& f, const Eigen::Vector2d& target) const {
  for (int i = 0; i < params_.balance_iterations; ++i) {
    const Eigen::Vector3d c = com(f);
    f.torso.translation().head<2>() += target - c.head<2>();
  }
}

Eigen::Vector3d ParamKick::support_reference(const KickFrame& f) const {
  const std::size_t i = side_index(support_);
  return f.support_sole * (ankle_in_foot_[i] - sole_offset(support_));
}

KickFrame ParamKick::kicking_position(const KickPosition& p, const KickFrame& base) const {
  KickFrame f = base;
  const double kick_side = kicking_ == robot::LegSide::Right ? 1.0 : -1.0;
  const Eigen::Vector3d toe = support_reference(f) + Eigen::Vector3d(kick_side * params_.swing_lateral, p.x_toe, p.z_toe);
  const Eigen::Matrix3d r = sole_rotation(p.sole_pitch);
  f.kick_sole = pose(r, toe - r * (toe_offset(kicking_) - sole_offset(kicking_)));
  // The torso turns about the support hip: keep that hip where it was.
  const Eigen::Vector3d hip = base.torso * hip_anchor_[side_index(support_)];
  const double roll = -kick_side * params_.bend;
  const Eigen::Matrix3d rt = torso_rotation(roll, p.torso_pitch);
  f.torso = pose(rt, hip - rt * hip_anchor_[side_index(support_)]);
  return f;
}

void ParamKick::start(robot::LegSide kicking, std::span<const double> angles) {
  kicking_ = kicking;
  support_ = kicking == robot::LegSide::Right ? robot::LegSide::Left : robot::LegSide::Right;
  const double kick_side = kicking_ == robot::LegSide::Right ? 1.0 : -1.0;
  start_angles_.assign(angles.begin(), angles.end());
  start_angles_.resize(model_.joints.size(), 0.0);
  const robot::BodyPoses poses = robot::forward_kinematics(model_, start_angles_);

  // K0: the posture now, seen from the kicking sole (G).
  const Eigen::Isometry3d kick_sole_torso =
      poses[foot_bodies_[side_index(kicking_)]] * Eigen::Translation3d(sole_offset(kicking_));
  const Eigen::Isometry3d support_sole_torso =
      poses[foot_bodies_[side_index(support_)]] * Eigen::Translation3d(sole_offset(support_));
  KickFrame k0;
  k0.torso = kick_sole_torso.inverse();
  k0.kick_sole = Eigen::Isometry3d::Identity();
  k0.support_sole = k0.torso * support_sole_torso;
  keys_[0] = k0;
  const double hip_height = (k0.torso * hip_anchor_[side_index(support_)]).z();
  const Eigen::Vector3d support_hip_local = hip_anchor_[side_index(support_)];

  // Puts the torso (orientation r) so that the support hip is at height h, keeping its horizontal place.
  const auto place = [&](KickFrame f, const Eigen::Matrix3d& r, double h) {
    Eigen::Vector3d hip = f.torso * support_hip_local;
    hip.z() = h;
    f.torso = pose(r, hip - r * support_hip_local);
    return f;
  };
  const Eigen::Matrix3d upright = torso_rotation(0.0, params_.stance_torso_pitch);
  const Eigen::Matrix3d bent = torso_rotation(-kick_side * params_.bend, params_.stance_torso_pitch);
  const Eigen::Vector2d over_kicking(-kick_side * params_.sway_lateral, params_.sway_forward);
  const Eigen::Vector2d support_xy(-kick_side * params_.ankle_spacing, params_.step_forward);
  const Eigen::Vector2d over_support = support_xy + Eigen::Vector2d(kick_side * params_.support_lateral,
                                                                    params_.support_forward);
  // K1 sway: the centre of mass over the kicking foot, the support foot where it was.
  KickFrame k = place(k0, upright, hip_height);
  balance(k, over_kicking);
  keys_[1] = k;
  // K2 step: the support sole next to the ball, flat and unturned.
  k.support_sole = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(support_xy.x(), support_xy.y(), 0.0));
  balance(k, over_kicking);
  keys_[2] = k;
  // K3 transfer: bent sideways toward the support foot, the centre of mass over it.
  k = place(k, bent, hip_height + params_.hip_rise);
  balance(k, over_support);
  keys_[3] = k;
  // K4 raise: the support leg extended (hips up), the kicking foot lifted.
  k = place(k, bent, params_.raised_hip);
  {
    const Eigen::Vector3d toe = support_reference(k) + Eigen::Vector3d(kick_side * params_.swing_lateral,
                                                                       params_.lift_x_toe, params_.lift_z_toe);
    const Eigen::Matrix3d r = sole_rotation(params_.lift_sole_pitch);
    k.kick_sole = pose(r, toe - r * (toe_offset(kicking_) - sole_offset(kicking_)));
  }
  balance(k, over_support);
  keys_[4] = k;
  // K5-K7: the three positions, each balanced over the support foot.
  for (std::size_t i = 0; i < 3; ++i) {
    k = kicking_position(params_.positions[i], k);
    balance(k, over_support);
    keys_[5 + i] = k;
  }
  unreachable_.clear();
  for (std::size_t i = 1; i < keys_.size(); ++i) {
    const Solution sol = solve(keys_[i]);
    const Leg& s = sol.support;
    const Leg& kl = sol.kick;
    if (!s.reachable) unreachable_.push_back(std::string(kPhaseNames[i - 1]) + ": support leg: " + s.why);
    if (!kl.reachable) unreachable_.push_back(std::string(kPhaseNames[i - 1]) + ": kicking leg: " + kl.why);
  }
}

double ParamKick::phase_end(KickPhase p) const {
  double t = 0.0;
  for (std::size_t i = 0; i <= static_cast<std::size_t>(p); ++i) t += params_.phase_s[i];
  return t;
}

KickPhase ParamKick::phase(double t) const {
  double end = 0.0;
  for (std::size_t i = 0; i < kKickPhases; ++i) {
    end += params_.phase_s[i];
    if (t < end) return static_cast<KickPhase>(i);
  }
  return KickPhase::Forward;
}

KickFrame ParamKick::frame(double t) const {
  const std::size_t i = static_cast<std::size_t>(phase(t));
  const double begin = i == 0 ? 0.0 : phase_end(static_cast<KickPhase>(i - 1));
  const double s = std::clamp((t - begin) / params_.phase_s[i], 0.0, 1.0);
  const KickFrame& a = keys_[i];
  const KickFrame& b = keys_[i + 1];
  KickFrame f;
  f.torso = interpolate(a.torso, b.torso, s);
  f.support_sole = interpolate(a.support_sole, b.support_sole, s);
  if (static_cast<KickPhase>(i) == KickPhase::Step) {
    f.support_sole.translation().z() += params_.step_height * std::sin(std::numbers::pi * s);
  }
  // The kicking foot: its toe tip moves on a straight line, its rotation by slerp.
  const Eigen::Vector3d toe_local = toe_offset(kicking_) - sole_offset(kicking_);
  const Eigen::Vector3d toe = (1.0 - s) * (a.kick_sole * toe_local) + s * (b.kick_sole * toe_local);
  const Eigen::Matrix3d r =
      Eigen::Quaterniond(a.kick_sole.rotation()).slerp(s, Eigen::Quaterniond(b.kick_sole.rotation())).toRotationMatrix();
  f.kick_sole = pose(r, toe - r * toe_local);
  return f;
}

void ParamKick::targets(double t, std::vector<double>& angles, std::vector<double>* rate) const {
  const auto fill = [&](double time, std::vector<double>& out) {
    out = start_angles_;
    const Solution sol = solve(frame(time));
    const Leg& s = sol.support;
    const Leg& k = sol.kick;
    const auto sj = robot::leg_joints(model_, support_);
    const auto kj = robot::leg_joints(model_, kicking_);
    for (std::size_t i = 0; i < 6; ++i) {
      out[sj[i]] = s.angles[i];
      out[kj[i]] = k.angles[i];
    }
  };
  fill(t, angles);
  if (rate == nullptr) return;
  // The rate over the next few milliseconds (forward difference), within the phase (no rate past the end).
  constexpr double kRateStep = 1e-3;
  std::vector<double> ahead;
  fill(std::min(t + kRateStep, duration()), ahead);
  rate->assign(angles.size(), 0.0);
  if (t + kRateStep > duration()) return;
  for (std::size_t j = 0; j < angles.size(); ++j) (*rate)[j] = (ahead[j] - angles[j]) / kRateStep;
}

void ParamKick::sample(double dt) {
  const std::size_t n = static_cast<std::size_t>(std::ceil(duration() / dt - 1e-9));
  samples_.resize(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    targets(std::min(static_cast<double>(k) * dt + params_.lead, duration()), samples_[k]);
  }
}

Eigen::Vector3d ParamKick::strike_toe() const {
  return keys_[6].kick_sole * (toe_offset(kicking_) - sole_offset(kicking_));
}

Eigen::Vector3d ParamKick::reached_toe(double t) const {
  const Solution sol = solve(frame(t));
  return sol.torso * robot::leg_foot_pose(model_, kicking_, sol.kick.angles) * toe_offset(kicking_);
}

Eigen::Vector3d ParamKick::reached_toe_from_support(double t) const {
  const Solution sol = solve(frame(t));
  // The support foot's reference point (its ankle) with the sole's axes.
  const Eigen::Isometry3d support = robot::leg_foot_pose(model_, support_, sol.support.angles) *
                                    Eigen::Translation3d(ankle_in_foot_[side_index(support_)]);
  const Eigen::Vector3d toe = robot::leg_foot_pose(model_, kicking_, sol.kick.angles) * toe_offset(kicking_);
  return support.inverse() * toe;
}

double ParamKick::reached_torso_pitch(double t) const {
  const Solution sol = solve(frame(t));
  const Eigen::Isometry3d support = robot::leg_foot_pose(model_, support_, sol.support.angles);
  // The torso's up axis in the support sole's frame: pitch p tilts it to (.., -sin p, ..).
  const Eigen::Vector3d up = support.rotation().transpose() * Eigen::Vector3d::UnitZ();
  return -std::asin(std::clamp(up.y(), -1.0, 1.0));
}

std::optional<robot::LegSide> param_kick_leg(std::string_view name) {
  if (name == "right") return robot::LegSide::Right;
  if (name == "left") return robot::LegSide::Left;
  return std::nullopt;
}

Eigen::Vector3d ParamKick::support_spot() const { return keys_[2].support_sole.translation(); }

}  // namespace kicklab::agent
