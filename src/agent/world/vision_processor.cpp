#include "agent/world/vision_processor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace kicklab::agent {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

Eigen::Vector3d polar_to_vector(const protocol::Polar& pol) {
  const double t = pol.theta_deg * kDegToRad, p = pol.phi_deg * kDegToRad;
  return pol.distance * Eigen::Vector3d(-std::cos(p) * std::sin(t), std::cos(p) * std::cos(t), std::sin(p));
}

VisionProcessor::VisionProcessor(const robot::RobotModel& model, const FieldModel& field, std::string team_name)
    : model_(model),
      field_(field),
      team_name_(std::move(team_name)),
      left_foot_(model.body_by_name("lfoot")),
      right_foot_(model.body_by_name("rfoot")) {
  if (left_foot_ == robot::RobotModel::npos || right_foot_ == robot::RobotModel::npos) {
    throw std::invalid_argument("robot model '" + model.name + "' has no lfoot/rfoot body");
  }
  sole_offset_ = model.bodies[left_foot_].shape.box_size.z() / 2.0;
}

Eigen::Vector3d VisionProcessor::to_ground(const protocol::Polar& pol) const {
  return head_level_ * polar_to_vector(pol);
}

void VisionProcessor::update(const protocol::Perception& p, const GameInfo& game, const BodyState& body,
                             VisionFrame& vision) {
  vision.seen = false;
  vision.landmarks.clear();
  vision.lines.clear();
  vision.ball.reset();
  vision.robots.clear();
  if (!p.see || body.joint_angles.size() != model_.joints.size()) return;
  vision.seen = true;
  vision.time = game.server_time;

  robot::forward_kinematics(model_, body.joint_angles, poses_);
  const Eigen::Matrix3d level = body.tilt.toRotationMatrix();
  double lowest = 0.0;
  for (const std::size_t foot : {left_foot_, right_foot_}) {
    const Eigen::Vector3d sole = level * (poses_[foot] * Eigen::Vector3d(0.0, 0.0, -sole_offset_));
    lowest = std::min(lowest, sole.z());
  }
  torso_height_ = -lowest;
  head_level_ = Eigen::Translation3d(0.0, 0.0, torso_height_) * Eigen::Isometry3d(level) *
                poses_[model_.camera_body];

  for (const protocol::SeenObject& o : p.see->objects) {
    if (o.name == "B") {
      vision.ball = to_ground(o.pol);
      continue;
    }
    const FieldLandmark* l = field_.landmark(o.name);
    if (l == nullptr) continue;  // an object this field does not have: ignored
    vision.landmarks.push_back({o.name, l->position, to_ground(o.pol)});
  }
  for (const protocol::SeenLine& l : p.see->lines) vision.lines.push_back({to_ground(l.a), to_ground(l.b)});
  for (const protocol::SeenPlayer& pl : p.see->players) {
    const bool teammate = pl.team == team_name_;
    if (teammate && pl.id == game.unum) continue;  // our own arms and feet
    SeenRobot r;
    r.teammate = teammate;
    r.unum = pl.id;
    for (const protocol::SeenPart& part : pl.parts) r.parts.push_back({part.name, to_ground(part.pol)});
    vision.robots.push_back(std::move(r));
  }
}

}  // namespace kicklab::agent
