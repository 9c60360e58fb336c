#include "sim/vision.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "sim/world.hpp"

namespace kicklab::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// rcssserver3d's SenseLine projects segments on an image plane at this distance in front of the camera.
constexpr double kFocalLength = 0.1;

double normalize_deg(double a) {
  while (a > 180.0) a -= 360.0;
  while (a < -180.0) a += 360.0;
  return a;
}

// 2D segment intersection (p0-p1 with q0-q1), end points included; false for parallel segments.
bool intersect(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& q0,
               const Eigen::Vector2d& q1, Eigen::Vector2d& out) {
  const Eigen::Vector2d r = p1 - p0;
  const Eigen::Vector2d s = q1 - q0;
  const double denom = r.x() * s.y() - r.y() * s.x();
  if (std::abs(denom) < 1e-12) return false;
  const Eigen::Vector2d qp = q0 - p0;
  const double t = (qp.x() * s.y() - qp.y() * s.x()) / denom;
  const double u = (qp.x() * r.y() - qp.y() * r.x()) / denom;
  if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) return false;
  out = p0 + t * r;
  return true;
}

// The point of the 3D segment from e to b whose pin-hole projection is `image` (on the focal plane).
Eigen::Vector3d point_projecting_to(const Eigen::Vector3d& e, const Eigen::Vector3d& b,
                                    const Eigen::Vector2d& image) {
  const Eigen::Vector3d d = b - e;
  // f * x(s) = ix * y(s) and f * z(s) = iy * y(s): use the better conditioned of the two equations.
  const double den_x = kFocalLength * d.x() - image.x() * d.y();
  const double den_z = kFocalLength * d.z() - image.y() * d.y();
  double s = 0.0;
  if (std::abs(den_x) >= std::abs(den_z)) {
    s = (image.x() * e.y() - kFocalLength * e.x()) / den_x;
  } else {
    s = (image.y() * e.y() - kFocalLength * e.z()) / den_z;
  }
  return e + d * s;
}

}  // namespace

protocol::Polar camera_polar(const Eigen::Vector3d& v) {
  protocol::Polar p;
  p.distance = v.norm();
  p.theta_deg = normalize_deg(std::atan2(v.y(), v.x()) * kRadToDeg - 90.0);
  p.phi_deg = std::atan2(v.z(), std::hypot(v.x(), v.y())) * kRadToDeg;
  return p;
}

bool in_view(const Eigen::Vector3d& v, const VisionSpec& spec) {
  const protocol::Polar p = camera_polar(v);
  return p.distance > spec.min_distance && std::abs(p.theta_deg) <= spec.horizontal_cone_deg / 2.0 &&
         std::abs(p.phi_deg) <= spec.vertical_cone_deg / 2.0;
}

std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> clip_to_view(const Eigen::Vector3d& begin,
                                                                        const Eigen::Vector3d& end,
                                                                        const VisionSpec& spec) {
  Eigen::Vector3d b = begin;
  Eigen::Vector3d e = end;
  bool see_b = in_view(b, spec);
  bool see_e = in_view(e, spec);
  if (see_b && see_e) return std::pair{b, e};

  // Move an end point that lies behind the focal plane onto it (along the segment).
  Eigen::Vector3d b3 = b;
  Eigen::Vector3d e3 = e;
  if (b3.y() < kFocalLength && e3.y() >= kFocalLength) {
    const double t = (kFocalLength - e3.y()) / (b3.y() - e3.y());
    b3 = e3 + (b3 - e3) * t;
  } else if (e3.y() < kFocalLength && b3.y() >= kFocalLength) {
    const double t = (kFocalLength - b3.y()) / (e3.y() - b3.y());
    e3 = b3 + (e3 - b3) * t;
  }
  if (!(b3.y() > 0.0 && e3.y() > 0.0)) return std::nullopt;

  const Eigen::Vector2d bp = Eigen::Vector2d(b3.x(), b3.z()) * kFocalLength / b3.y();
  const Eigen::Vector2d ep = Eigen::Vector2d(e3.x(), e3.z()) * kFocalLength / e3.y();
  const double hx = std::tan(spec.horizontal_cone_deg / 2.0 / kRadToDeg) * kFocalLength;
  const double hy = std::tan(spec.vertical_cone_deg / 2.0 / kRadToDeg) * kFocalLength;
  const Eigen::Vector2d ru(hx, hy), rb(hx, -hy), lu(-hx, hy), lb(-hx, -hy);
  // rcssserver3d's edge order: top, bottom, left, right.
  const std::array<std::pair<Eigen::Vector2d, Eigen::Vector2d>, 4> edges{
      std::pair{lu, ru}, std::pair{lb, rb}, std::pair{lu, lb}, std::pair{ru, rb}};

  std::array<Eigen::Vector3d, 2> cut;
  int n = 0;
  for (const auto& [q0, q1] : edges) {
    if (n >= 2) break;
    Eigen::Vector2d ip;
    if (intersect(bp, ep, q0, q1, ip)) cut[n++] = point_projecting_to(e3, b3, ip);
  }
  if (n == 2) {
    b = cut[0];
    e = cut[1];
    see_b = see_e = true;
  } else if (n == 1) {
    if (!see_b) {
      b = cut[0];
      see_b = true;
    } else {
      e = cut[0];
      see_e = true;
    }
  }
  if (!(see_b && see_e)) return std::nullopt;
  return std::pair{b, e};
}

bool has_vision(std::int64_t perceptor_cycle, const VisionSpec& spec) {
  const int interval = spec.interval > 0 ? spec.interval : 1;
  return perceptor_cycle >= 0 && perceptor_cycle % interval == 0;
}

VisionPerceptor::VisionPerceptor(const VisionSpec& spec, std::mt19937_64& rng) : spec_(spec) {
  if (spec_.noise) {
    std::uniform_real_distribution<double> u(-spec_.calibration_error, spec_.calibration_error);
    const double x = u(rng);
    const double y = u(rng);
    const double z = u(rng);
    calibration_ = Eigen::Vector3d(x, y, z);
  }
}

VisionPerceptor::VisionPerceptor(const VisionSpec& spec) : spec_(spec) { spec_.noise = false; }

VisionPerceptor::Noise::Noise(const VisionSpec& spec)
    : dist(0.0, spec.sigma_dist_percent), theta(0.0, spec.sigma_theta_deg), phi(0.0, spec.sigma_phi_deg) {}

void VisionPerceptor::add_noise(protocol::Polar& pol, Noise& noise, std::mt19937_64& rng) const {
  if (!spec_.noise) return;
  pol.distance += noise.dist(rng) * pol.distance / 100.0;
  pol.theta_deg += noise.theta(rng);
  pol.phi_deg += noise.phi(rng);
}

protocol::See VisionPerceptor::see(const Eigen::Isometry3d& camera, const VisionScene& scene,
                                   std::mt19937_64& rng) const {
  const Eigen::Matrix3d to_camera = camera.rotation().transpose();
  const Eigen::Vector3d origin = camera.translation();
  const double half_h = spec_.horizontal_cone_deg / 2.0;
  const double half_v = spec_.vertical_cone_deg / 2.0;
  Noise noise(spec_);  // one set of distributions per See (they draw normals in pairs)

  // An object point: the distance is taken before the calibration offset, the angles after it.
  auto look = [&](const Eigen::Vector3d& world_point) -> std::optional<protocol::Polar> {
    const Eigen::Vector3d rel = world_point - origin;
    const Eigen::Vector3d off = rel + calibration_;
    if (off.norm() <= spec_.min_distance) return std::nullopt;
    protocol::Polar pol = camera_polar(to_camera * off);
    if (std::abs(pol.theta_deg) > half_h || std::abs(pol.phi_deg) > half_v) return std::nullopt;
    pol.distance = rel.norm();
    add_noise(pol, noise, rng);
    return pol;
  };

  protocol::See out;
  for (const VisionPoint& o : scene.objects) {
    if (auto pol = look(o.position)) out.objects.push_back({o.name, *pol});
  }
  for (const VisionPlayer& pl : scene.players) {
    if (pl.team.empty()) continue;
    protocol::SeenPlayer seen;
    seen.team = pl.team;
    seen.id = pl.unum;
    for (const VisionPoint& part : pl.parts) {
      if (auto pol = look(part.position)) seen.parts.push_back({part.name, *pol});
    }
    if (!seen.parts.empty()) out.players.push_back(std::move(seen));
  }
  for (const LineSegment& line : scene.lines) {
    const Eigen::Vector3d a = to_camera * (line.a - origin + calibration_);
    const Eigen::Vector3d b = to_camera * (line.b - origin + calibration_);
    auto cut = clip_to_view(a, b, spec_);
    if (!cut) continue;
    protocol::SeenLine seen{camera_polar(cut->first), camera_polar(cut->second)};
    add_noise(seen.a, noise, rng);
    add_noise(seen.b, noise, rng);
    out.lines.push_back(seen);
  }
  return out;
}

VisionScene vision_scene(const World& world, const std::vector<VisionRobot>& robots) {
  VisionScene scene;
  const SimSpec& spec = world.spec();
  for (const NamedPoint& f : spec.field.flags) scene.objects.push_back({f.name, f.position});
  scene.objects.push_back({"B", world.ball_position()});
  for (const VisionRobot& r : robots) {
    if (!world.has_robot(r.id)) continue;
    VisionPlayer pl;
    pl.team = r.team;
    pl.unum = r.unum;
    for (const robot::VisiblePart& part : world.model(r.id).visible_parts) {
      pl.parts.push_back({part.name, world.body_pose(r.id, part.body).translation()});
    }
    scene.players.push_back(std::move(pl));
  }
  scene.lines = spec.field.lines;
  return scene;
}

Eigen::Isometry3d camera_pose(const World& world, std::size_t robot) {
  return world.body_pose(robot, world.model(robot).camera_body);
}

}  // namespace kicklab::sim
