#include "agent/world/body_estimator.hpp"

#include <cmath>
#include <numbers>

namespace kicklab::agent {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

Eigen::Quaterniond level_rotation(const Eigen::Vector3d& up_in) {
  // The level frame's axes in the torso frame: z = up, y = the forward axis projected on the ground (the
  // ground frame's definition; a minimal rotation would turn the heading by about pitch * roll / 2), x = y
  // x z. Lying on the front or back the forward axis is vertical: then the right axis is projected.
  const Eigen::Vector3d up = up_in.normalized();
  Eigen::Vector3d y = Eigen::Vector3d::UnitY() - up.y() * up;
  Eigen::Vector3d x;
  constexpr double kDegenerate = 1e-6;
  if (y.squaredNorm() > kDegenerate) {
    y.normalize();
    x = y.cross(up);
  } else {
    x = (Eigen::Vector3d::UnitX() - up.x() * up).normalized();
    y = up.cross(x);
  }
  Eigen::Matrix3d m;
  m.row(0) = x.transpose();
  m.row(1) = y.transpose();
  m.row(2) = up.transpose();
  return Eigen::Quaterniond(m);
}

BodyEstimatorParams BodyEstimatorParams::from(const Parameters& p) {
  BodyEstimatorParams b;
  b.gravity = p.get("world.body.gravity");
  b.accel_gain = p.get("world.body.accel_gain");
  b.accel_trust_band = p.get("world.body.accel_trust_band");
  b.gyro_max_rate = p.get("world.body.gyro_max_rate");
  b.accel_outlier_angle = p.get("world.body.accel_outlier_angle");
  b.accel_outlier_cycles = static_cast<int>(p.get("world.body.accel_outlier_cycles"));
  b.fallen_up_z = p.get("world.body.fallen_up_z");
  b.upright_up_z = p.get("world.body.upright_up_z");
  return b;
}

BodyEstimator::BodyEstimator(const robot::RobotModel& model, BodyEstimatorParams params)
    : model_(model), params_(params) {}

void BodyEstimator::update(const protocol::Perception& p, const GameInfo& game, BodyState& body) {
  body.joint_angles.resize(model_.joints.size(), 0.0);
  for (const protocol::JointPercept& j : p.joints) {
    const std::size_t i = model_.joint_by_perceptor(j.name);
    if (i != robot::RobotModel::npos) body.joint_angles[i] = j.angle_deg * kDegToRad;
  }
  if (p.gyro) body.gyro = p.gyro->value * kDegToRad;
  if (p.accel) body.accel = p.accel->value;
  // FRP is sent only while a foot touches: no item = no contact this cycle.
  for (FootContact* f : {&body.left_foot, &body.right_foot, &body.left_toe, &body.right_toe}) *f = {};
  for (const protocol::ForcePercept& f : p.forces) {
    FootContact* c = f.name == "lf"    ? &body.left_foot
                     : f.name == "rf"  ? &body.right_foot
                     : f.name == "lf1" ? &body.left_toe
                     : f.name == "rf1" ? &body.right_toe
                                       : nullptr;
    if (c == nullptr) continue;
    c->touching = true;
    c->center = f.center;
    c->force = f.force;
  }
  update_up(p, game.dt, body);
  update_fall(game.dt, body);
}

void BodyEstimator::update_up(const protocol::Perception& p, double dt, BodyState& body) {
  // The estimate starts upright (BodyState's default: a robot is built and beamed upright) rather than at
  // the first reading that looks like gravity: the reading right after a beam is often minus gravity
  // (rcssserver3d's free-fall artefact), which would start it upside down.
  Eigen::Vector3d up = body.up;
  // A direction fixed in the world turns by -omega x v in the body frame. A rate beyond any real motion is
  // a teleport's artefact (trainer moves and beams), not a turn.
  if (body.gyro.norm() < params_.gyro_max_rate) up = (up - dt * body.gyro.cross(up)).normalized();
  const double a = body.accel.norm();
  if (p.accel && a > 0.0 && std::abs(a - params_.gravity) < params_.accel_trust_band) {
    // Turn towards the accelerometer's direction by a fraction of the angle between them.
    // A reading far from the estimate is a spike unless it persists (then the robot was put down in
    // another attitude, e.g. by the trainer, and the estimate jumps to it).
    const Eigen::Vector3d target = body.accel / a;
    Eigen::Vector3d axis = up.cross(target);
    const double angle = std::atan2(axis.norm(), up.dot(target));
    if (angle > params_.accel_outlier_angle) {
      if (++outliers_ >= params_.accel_outlier_cycles) {
        up = target;
        outliers_ = 0;
      }
    } else {
      outliers_ = 0;
      if (axis.norm() > 1e-12) up = Eigen::AngleAxisd(params_.accel_gain * angle, axis.normalized()) * up;
    }
  }
  body.up = up.normalized();
  body.tilt = level_rotation(body.up);
}

void BodyEstimator::update_fall(double dt, BodyState& body) const {
  const Eigen::Vector3d& up = body.up;
  FallState next = body.fall;
  if (up.z() < params_.fallen_up_z) {
    // Which torso axis points down: lying on the front, the forward axis (y) points down, so "up" has a
    // negative y; on the left side, the right axis (x) points up.
    if (std::abs(up.y()) >= std::abs(up.x())) {
      next = up.y() < 0.0 ? FallState::Front : FallState::Back;
    } else {
      next = up.x() > 0.0 ? FallState::Left : FallState::Right;
    }
  } else if (up.z() > params_.upright_up_z) {
    next = FallState::Upright;
  }
  body.fallen_for = (next == FallState::Upright || next != body.fall) ? 0.0 : body.fallen_for + dt;
  body.fall = next;
}

}  // namespace kicklab::agent
