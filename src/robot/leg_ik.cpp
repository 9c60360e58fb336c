#include "robot/leg_ik.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>

namespace kicklab::robot {
namespace {

using Angles = std::array<double, 6>;
constexpr std::size_t kLegJoints = 6;
constexpr double kPi = std::numbers::pi;
constexpr double kRadToDeg = 180.0 / kPi;

// Numerical constants of the solver (not tunables: they only decide when a double is "exact").
// An angle this far past a limit still counts as inside: FK of a posture at a limit must round-trip.
constexpr double kLimitSlack = 1e-9;  // rad
// A posture whose FK misses the target by more than this is no solution of the target.
constexpr double kExactPosition = 1e-6;     // m
constexpr double kExactOrientation = 1e-6;  // rad
// Gauss-Newton polish: stop below this error, after this many steps; the damping keeps a step finite at
// a singular posture (straight knee, hip gimbal lock).
constexpr double kPolishTolerance = 1e-13;
constexpr int kPolishSteps = 20;
constexpr double kPolishDamping = 1e-9;
// Hip anchors apart: passes of the fixed point on the hip pitch anchor's place, and when it has settled.
constexpr int kHipPasses = 30;
constexpr double kHipSettled = 1e-14;  // m
// Fixed yaw-pitch: Newton over the foot's turn about its normal, finite-difference derivative.
constexpr int kYawSteps = 40;
constexpr double kYawTolerance = 1e-12;  // rad of hip yaw-pitch
constexpr double kYawDerivativeStep = 1e-6;
constexpr double kYawMaxStep = kPi / 4;  // rad: a Newton step beyond this is cut (flat spots of q1(turn))

double wrap(double angle) { return std::remainder(angle, 2 * kPi); }

// The leg's geometry in the zero posture, read from the model.
struct Leg {
  const RobotModel* model = nullptr;
  std::array<std::size_t, kLegJoints> joints{};
  std::array<Eigen::Vector3d, kLegJoints> anchor;
  std::array<Eigen::Vector3d, kLegJoints> axis;
  Eigen::Vector3d foot_centre = Eigen::Vector3d::Zero();
  std::size_t foot_body = 0;
};

Leg make_leg(const RobotModel& model, LegSide side) {
  Leg leg;
  leg.model = &model;
  leg.joints = leg_joints(model, side);
  for (std::size_t i = 0; i < kLegJoints; ++i) {
    leg.anchor[i] = model.joints[leg.joints[i]].anchor;
    leg.axis[i] = model.joints[leg.joints[i]].axis;
  }
  leg.foot_body = model.joints[leg.joints[5]].child;
  leg.foot_centre = model.bodies[leg.foot_body].position;
  return leg;
}

// The motion (zero-posture coordinates -> current ones) of every leg body, and the foot's pose, exactly
// as forward_kinematics composes them.
struct Chain {
  std::array<Eigen::Isometry3d, kLegJoints> motion;
  Eigen::Isometry3d foot = Eigen::Isometry3d::Identity();
};

void leg_chain(const Leg& leg, const Angles& q, Chain& chain) {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();  // the torso's: le1's parent
  for (std::size_t i = 0; i < kLegJoints; ++i) {
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.rotate(Eigen::AngleAxisd(q[i], leg.axis[i]));
    turn.pretranslate(leg.anchor[i] - turn.linear() * leg.anchor[i]);
    motion = motion * turn;
    chain.motion[i] = motion;
  }
  chain.foot = chain.motion[5] * Eigen::Translation3d(leg.foot_centre);
}

Eigen::Vector3d rotation_error(const Eigen::Matrix3d& target, const Eigen::Matrix3d& actual) {
  const Eigen::AngleAxisd e(target * actual.transpose());
  return e.angle() * e.axis();
}

struct Errors {
  double position = 0.0;
  double orientation = 0.0;
};

Errors errors_of(const Leg& leg, const Angles& q, const Eigen::Isometry3d& target) {
  Chain chain;
  leg_chain(leg, q, chain);
  return {(target.translation() - chain.foot.translation()).norm(),
          rotation_error(target.linear(), chain.foot.linear()).norm()};
}

// Damped Gauss-Newton on the foot pose (position and orientation, both in the robot frame) with the
// geometric Jacobian of the chain. Returns the polished angles.
Angles polish(const Leg& leg, Angles q, const Eigen::Isometry3d& target) {
  Chain chain;
  for (int step = 0; step < kPolishSteps; ++step) {
    leg_chain(leg, q, chain);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.translation() - chain.foot.translation();
    e.tail<3>() = rotation_error(target.linear(), chain.foot.linear());
    if (e.norm() < kPolishTolerance) break;
    Eigen::Matrix<double, 6, 6> jacobian;
    for (std::size_t i = 0; i < kLegJoints; ++i) {
      const Eigen::Isometry3d parent = i == 0 ? Eigen::Isometry3d::Identity() : chain.motion[i - 1];
      const Eigen::Vector3d w = parent.linear() * leg.axis[i];
      const Eigen::Vector3d o = parent * leg.anchor[i];
      jacobian.col(static_cast<Eigen::Index>(i)) << w.cross(chain.foot.translation() - o), w;
    }
    const Eigen::Matrix<double, 6, 6> normal =
        jacobian.transpose() * jacobian + kPolishDamping * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 1> dq = normal.ldlt().solve(jacobian.transpose() * e);
    for (std::size_t i = 0; i < kLegJoints; ++i) q[i] = wrap(q[i] + dq(static_cast<Eigen::Index>(i)));
  }
  return q;
}

// Angle about unit axis w that turns p onto q (their parts perpendicular to w): Paden-Kahan subproblem 1.
double turn_about(const Eigen::Vector3d& w, const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  const Eigen::Vector3d pp = p - w * w.dot(p);
  const Eigen::Vector3d qp = q - w * w.dot(q);
  return std::atan2(w.dot(pp.cross(qp)), pp.dot(qp));
}

// The angles x with a cos x + b sin x = c. `clamped` when |c| > hypot(a, b): then the x making the left
// side as close to c as it gets (twice).
struct TrigSolutions {
  std::array<double, 2> x{};
  bool clamped = false;
  double excess = 0.0;  // c / hypot(a, b) when clamped
};

TrigSolutions solve_trig(double a, double b, double c) {
  TrigSolutions s;
  const double r = std::hypot(a, b);
  const double phi = std::atan2(b, a);
  double ratio =
      r > 0 ? c / r
            : (c >= 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity());
  if (std::abs(ratio) > 1) {
    s.clamped = true;
    s.excess = ratio;
    ratio = std::clamp(ratio, -1.0, 1.0);
  }
  const double delta = std::acos(ratio);
  s.x = {wrap(phi + delta), wrap(phi - delta)};
  return s;
}

// R = rot(a1, x1) rot(a2, x2) rot(a3, x3) for unit axes with a2 perpendicular to a1 and a3 (the hip):
// Paden-Kahan subproblem 2 for the image of a3, then subproblem 1 for x3. Two solutions: `which` (0, 1).
std::array<double, 3> split_hip(const Eigen::Vector3d& a1, const Eigen::Vector3d& a2,
                                const Eigen::Vector3d& a3, const Eigen::Matrix3d& r, int which) {
  const Eigen::Vector3d p = a3;
  const Eigen::Vector3d q = r * a3;
  const double c12 = a1.dot(a2);
  const double denom = c12 * c12 - 1;
  const double alpha = (c12 * a2.dot(p) - a1.dot(q)) / denom;
  const double beta = (c12 * a1.dot(q) - a2.dot(p)) / denom;
  const Eigen::Vector3d n = a1.cross(a2);
  const double gamma2 =
      (p.squaredNorm() - alpha * alpha - beta * beta - 2 * alpha * beta * c12) / n.squaredNorm();
  const double gamma = std::sqrt(std::max(0.0, gamma2));
  const Eigen::Vector3d z = alpha * a1 + beta * a2 + (which == 0 ? gamma : -gamma) * n;
  const double x2 = turn_about(a2, p, z);
  const double x1 = turn_about(a1, z, q);
  const Eigen::Matrix3d r3 =
      (Eigen::AngleAxisd(x1, a1) * Eigen::AngleAxisd(x2, a2)).toRotationMatrix().transpose() * r;
  const Eigen::Vector3d probe = a3.unitOrthogonal();
  return {x1, x2, turn_about(a3, probe, r3 * probe)};
}

double limit_violation(const JointSpec& j, double q) {
  return std::max({0.0, j.min_angle - kLimitSlack - q, q - j.max_angle - kLimitSlack});
}

struct Candidate {
  Angles q{};
  double violation = 0.0;  // rad, summed over the joints outside their ranges
  int knee_branch = 0;     // which of the two knee solutions (the two bend directions)
  Errors error;
  bool exact = false;
};

double total_violation(const Leg& leg, const Angles& q) {
  double v = 0.0;
  for (std::size_t i = 0; i < kLegJoints; ++i) v += limit_violation(leg.model->joints[leg.joints[i]], q[i]);
  return v;
}

std::string violations_text(const Leg& leg, const Angles& q) {
  std::string text;
  for (std::size_t i = 0; i < kLegJoints; ++i) {
    const JointSpec& j = leg.model->joints[leg.joints[i]];
    if (limit_violation(j, q[i]) <= 0) continue;
    if (!text.empty()) text += ", ";
    text += fmt::format("{} {:.1f} deg outside [{:g}, {:g}]", j.effector, q[i] * kRadToDeg,
                        j.min_angle * kRadToDeg, j.max_angle * kRadToDeg);
  }
  return text;
}

// The internal answer: the chosen candidate before clamping, and why it is no solution (empty if it is).
struct Solution {
  Candidate best;
  std::string why;
};

// One of the 8 closed-form solutions for the foot motion (rf, tf) given where the hip pitch anchor is
// (robot frame). branch bit 0 picks the ankle roll solution, bit 1 the knee bend, bit 2 the hip split.
// `problem` is set when the target is out of the chain's reach (the angles then come nearest to it).
Angles solve_branch(const Leg& leg, const Eigen::Matrix3d& rf, const Eigen::Vector3d& tf,
                    const Eigen::Vector3d& hip_now, int branch, std::string& problem) {
  const Eigen::Vector3d& hip = leg.anchor[2];
  const Eigen::Vector3d& knee = leg.anchor[3];
  const Eigen::Vector3d& ankle_pitch = leg.anchor[4];
  const Eigen::Vector3d& ankle_roll = leg.anchor[5];
  const Eigen::Vector3d& knee_axis = leg.axis[3];
  const Eigen::Vector3d& pitch_axis = leg.axis[4];
  const Eigen::Vector3d& roll_axis = leg.axis[5];
  const Eigen::Vector3d roll_offset = ankle_pitch - ankle_roll;  // fixed to the ankle body
  const Eigen::Vector3d shank = knee - ankle_pitch;              // fixed to the shank
  const Eigen::Vector3d thigh = hip - knee;                      // fixed to the thigh
  // The thigh turns about the hip pitch anchor, so the foot motion maps the zero-posture chain below it
  // onto the anchor's current place: seen from the foot (its zero-posture coordinates, from the roll anchor)
  const Eigen::Vector3d w = rf.transpose() * (hip_now - tf) - ankle_roll;

  // Ankle roll: Y = rot(roll, q6) w must lie in the pitch plane of ankle, knee and hip pitch (its
  // pitch-axis component is what the chain's fixed offsets give).
  const Eigen::Vector3d w_perp = w - roll_axis * roll_axis.dot(w);
  const double pitch_offset = pitch_axis.dot(roll_offset) + pitch_axis.dot(shank) + pitch_axis.dot(thigh);
  const TrigSolutions roll = solve_trig(pitch_axis.dot(w_perp), pitch_axis.dot(roll_axis.cross(w_perp)),
                                        pitch_offset - roll_axis.dot(w) * pitch_axis.dot(roll_axis));
  if (roll.clamped) problem = "the ankle roll cannot bring the hip into the leg's pitch plane";
  const double q6 = roll.x[branch & 1];
  const Eigen::AngleAxisd r6(q6, roll_axis);
  const Eigen::Vector3d d = r6 * w - roll_offset;  // hip from the ankle pitch anchor, ankle frame

  // Knee, law of cosines: |shank + rot(knee, -q4) thigh| = |d|.
  const Eigen::Vector3d thigh_perp = thigh - knee_axis * knee_axis.dot(thigh);
  const TrigSolutions bend = solve_trig(shank.dot(thigh_perp), -shank.dot(knee_axis.cross(thigh_perp)),
                                        (d.squaredNorm() - shank.squaredNorm() - thigh.squaredNorm()) / 2 -
                                            knee_axis.dot(shank) * knee_axis.dot(thigh));
  if (bend.clamped && problem.empty()) {
    problem = bend.excess > 0 ? fmt::format("too far (hip to ankle {:.3f} m > {:.3f} m)", d.norm(),
                                            shank.norm() + thigh.norm())
                              : fmt::format("too close (hip to ankle {:.3f} m < {:.3f} m)", d.norm(),
                                            std::abs(shank.norm() - thigh.norm()));
  }
  const double q4 = bend.x[(branch >> 1) & 1];
  const Eigen::AngleAxisd r4(q4, knee_axis);
  // Ankle pitch: turns the shank-thigh vector onto d.
  const double q5 = -turn_about(pitch_axis, shank + r4.inverse() * thigh, d);
  const Eigen::AngleAxisd r5(q5, pitch_axis);
  // Hip: the rotation left over (rotations compose whatever the anchors).
  const Eigen::Matrix3d hip_rotation = rf * (r4 * r5 * r6).toRotationMatrix().transpose();
  const auto h = split_hip(leg.axis[0], leg.axis[1], leg.axis[2], hip_rotation, (branch >> 2) & 1);
  return {wrap(h[0]), wrap(h[1]), wrap(h[2]), q4, wrap(q5), q6};
}

// Where the hip pitch anchor is for hip yaw-pitch q[0] and hip roll q[1]: exactly the zero-posture place
// when their anchors coincide with it (every Nao type), else moved by the turns about the other anchors.
Eigen::Vector3d hip_pitch_anchor(const Leg& leg, const Angles& q) {
  Eigen::Vector3d p = leg.anchor[2];
  for (std::size_t i = 2; i-- > 0;) {
    p = leg.anchor[i] + Eigen::AngleAxisd(q[i], leg.axis[i]) * (p - leg.anchor[i]);
  }
  return p;
}

Solution solve(const Leg& leg, const Eigen::Isometry3d& target) {
  // Motion of the foot: maps zero-posture coordinates of the foot to current ones.
  const Eigen::Matrix3d rf = target.linear();
  const Eigen::Vector3d tf = target.translation() - rf * leg.foot_centre;

  std::array<Candidate, 8> candidates{};
  std::array<std::string, 8> problems;
  for (int branch = 0; branch < 8; ++branch) {
    Candidate& c = candidates[static_cast<std::size_t>(branch)];
    std::string& problem = problems[static_cast<std::size_t>(branch)];
    // Fixed point on the hip pitch anchor's place (one pass when the hip anchors coincide).
    Eigen::Vector3d hip_now = leg.anchor[2];
    for (int pass = 0; pass < kHipPasses; ++pass) {
      problem.clear();
      c.q = solve_branch(leg, rf, tf, hip_now, branch, problem);
      const Eigen::Vector3d moved = hip_pitch_anchor(leg, c.q);
      const bool settled = (moved - hip_now).norm() < kHipSettled;
      hip_now = moved;
      if (settled) break;
    }
    c.knee_branch = (branch >> 1) & 1;
    c.violation = total_violation(leg, c.q);
  }
  // Fast path (every reachable target of a model with coinciding hip anchors): a closed-form branch
  // inside every limit whose FK meets the target is the answer; no other branch needs its FK.
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    Candidate& c = candidates[i];
    if (!problems[i].empty() || c.violation > 0) continue;
    c.error = errors_of(leg, c.q, target);
    c.exact = c.error.position <= kExactPosition && c.error.orientation <= kExactOrientation;
    if (c.exact) return Solution{c, {}};
  }
  for (Candidate& c : candidates) c.error = errors_of(leg, c.q, target);
  // Polish what the closed form left inexact: first the branches that were within reach (a model with
  // apart hip anchors), the out-of-reach ones only if that found nothing (they cost the full step count).
  const auto finish_candidate = [&](Candidate& c, bool may_polish) {
    if (may_polish && (c.error.position > kPolishTolerance || c.error.orientation > kPolishTolerance)) {
      const Angles polished = polish(leg, c.q, target);
      const Errors e = errors_of(leg, polished, target);
      if (e.position + e.orientation < c.error.position + c.error.orientation) {
        c.q = polished;
        c.error = e;
      }
    }
    c.exact = c.error.position <= kExactPosition && c.error.orientation <= kExactOrientation;
    c.violation = total_violation(leg, c.q);
  };
  bool any_exact = false;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    finish_candidate(candidates[i], problems[i].empty());
    any_exact = any_exact || candidates[i].exact;
  }
  if (!any_exact) {
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!problems[i].empty()) finish_candidate(candidates[i], true);
    }
  }
  // Exact before inexact, then the least limit violation, then the smallest error.
  const auto better = [](const Candidate& a, const Candidate& b) {
    if (a.exact != b.exact) return a.exact;
    if (a.violation != b.violation) return a.violation < b.violation;
    return a.error.position + a.error.orientation < b.error.position + b.error.orientation;
  };
  std::size_t best = 0;
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    if (better(candidates[i], candidates[best])) best = i;
  }
  const Candidate& b = candidates[best];
  Solution s{b, {}};
  if (!b.exact) {
    s.why = !problems[best].empty() ? problems[best]
                                    : fmt::format("no exact solution (misses by {:.1f} mm, {:.2f} deg)",
                                                  b.error.position * 1e3, b.error.orientation * kRadToDeg);
  } else if (b.violation > 0) {
    s.why = violations_text(leg, b.q);
    // The other bend of the knee might have been the intended one: say what it would need too.
    const Candidate* other = nullptr;
    for (const Candidate& c : candidates) {
      if (c.exact && c.knee_branch != b.knee_branch && (other == nullptr || better(c, *other))) other = &c;
    }
    if (other != nullptr) s.why += "; with the knee bent the other way: " + violations_text(leg, other->q);
  }
  return s;
}

LegIkResult finish(const Leg& leg, Angles q, std::string why, const Eigen::Isometry3d& target) {
  LegIkResult result;
  result.reachable = why.empty();
  result.why = std::move(why);
  if (!result.reachable) {
    for (std::size_t i = 0; i < kLegJoints; ++i) {
      const JointSpec& j = leg.model->joints[leg.joints[i]];
      q[i] = std::clamp(q[i], j.min_angle, j.max_angle);
    }
  }
  result.angles = q;
  const Errors e = errors_of(leg, q, target);
  result.position_error = e.position;
  result.orientation_error = e.orientation;
  return result;
}

}  // namespace

std::array<std::size_t, 6> leg_joints(const RobotModel& model, LegSide side) {
  static constexpr std::array<std::string_view, kLegJoints> kRight = {"rle1", "rle2", "rle3",
                                                                      "rle4", "rle5", "rle6"};
  static constexpr std::array<std::string_view, kLegJoints> kLeft = {"lle1", "lle2", "lle3",
                                                                     "lle4", "lle5", "lle6"};
  std::array<std::size_t, 6> joints{};
  for (std::size_t i = 0; i < kLegJoints; ++i) {
    const std::string_view name = (side == LegSide::Left ? kLeft : kRight)[i];
    joints[i] = model.joint_by_effector(name);
    if (joints[i] == RobotModel::npos) {
      throw std::invalid_argument(fmt::format("robot model '{}' has no leg joint {}", model.name, name));
    }
    // The solver composes the chain torso -> le1 -> ... -> le6 -> foot.
    const std::size_t expected_parent = i == 0 ? 0 : model.joints[joints[i - 1]].child;
    if (model.joints[joints[i]].parent != expected_parent) {
      throw std::invalid_argument(
          fmt::format("robot model '{}': {} does not hang from {}", model.name, name,
                      i == 0 ? std::string("the torso") : model.joints[joints[i - 1]].effector + "'s child"));
    }
  }
  return joints;
}

LegIkResult solve_leg_ik(const RobotModel& model, LegSide side, const Eigen::Isometry3d& foot) {
  const Leg leg = make_leg(model, side);
  Solution s = solve(leg, foot);
  return finish(leg, s.best.q, std::move(s.why), foot);
}

LegIkResult solve_leg_ik_with_yaw_pitch(const RobotModel& model, LegSide side, const Eigen::Isometry3d& foot,
                                        double yaw_pitch) {
  const Leg leg = make_leg(model, side);
  // The full solution of the target turned by `turn` about the sole's normal; its yaw-pitch as a
  // function of the turn is driven to `yaw_pitch` by Newton's method.
  const auto turned = [&](double turn) { return foot * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()); };
  const auto miss = [&](const Solution& s) { return wrap(s.best.q[0] - yaw_pitch); };
  double turn = 0.0;
  Solution s = solve(leg, turned(turn));
  bool converged = false;
  for (int step = 0; step < kYawSteps; ++step) {
    const double f = miss(s);
    if (std::abs(f) < kYawTolerance) {
      converged = true;
      break;
    }
    const double slope = (miss(solve(leg, turned(turn + kYawDerivativeStep))) - f) / kYawDerivativeStep;
    if (slope == 0) break;
    turn = wrap(turn - std::clamp(f / slope, -kYawMaxStep, kYawMaxStep));
    s = solve(leg, turned(turn));
  }
  Angles q = s.best.q;
  q[0] = yaw_pitch;
  std::string why = s.why;
  if (why.empty() && !converged) {
    why = fmt::format("hip yaw-pitch {:.1f} deg cannot meet this foot position and sole tilt",
                      yaw_pitch * kRadToDeg);
  }
  if (why.empty()) {
    // The solution is exact for the turned target; with q[0] pinned its FK still meets position and normal.
    Chain chain;
    leg_chain(leg, q, chain);
    const double position = (foot.translation() - chain.foot.translation()).norm();
    const Eigen::Vector3d want = foot.linear().col(2);
    const Eigen::Vector3d got = chain.foot.linear().col(2);
    const double normal = std::atan2(want.cross(got).norm(), want.dot(got));
    if (position > kExactPosition || normal > kExactOrientation) {
      why = fmt::format("no exact solution with hip yaw-pitch {:.1f} deg (misses by {:.1f} mm, {:.2f} deg)",
                        yaw_pitch * kRadToDeg, position * 1e3, normal * kRadToDeg);
    } else if (total_violation(leg, q) > 0) {
      why = violations_text(leg, q);
    }
  }
  return finish(leg, q, std::move(why), foot);
}

Eigen::Isometry3d leg_foot_pose(const RobotModel& model, LegSide side, const std::array<double, 6>& angles) {
  const Leg leg = make_leg(model, side);
  Chain chain;
  leg_chain(leg, angles, chain);
  return chain.foot;
}

}  // namespace kicklab::robot
