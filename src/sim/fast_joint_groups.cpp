#include "sim/fast_joint_groups.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace kicklab::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kSame = 1e-9;  // anchors and centres coincide (same numbers in the model file)
constexpr double kPerp = 1e-3;  // axes perpendicular (the file rounds 1/sqrt(2) to 0.7071)
// The ankle's roll anchor sits 5 mm below its pitch anchor and the ankle sphere (spec quirk); merging the
// two hinges puts the roll axis through the pitch anchor. Measured: standing height and the joints.txt
// programme change by well under the tolerances (tests/sim/joint_test.cpp, stand_test.cpp).
constexpr double kAnchorShift = 0.006;

Mat3 rot(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

// Signed angle about `axis` that turns `from` into `to` (both projected onto the plane normal to axis).
double angle_about(const Vec3& axis, const Vec3& from, const Vec3& to) {
  const Vec3 f = from - axis * axis.dot(from);
  const Vec3 t = to - axis * axis.dot(to);
  return std::atan2(axis.dot(f.cross(t)), f.dot(t));
}

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace

std::vector<JointGroupPlan> plan_joint_groups(const robot::RobotModel& m) {
  const std::size_t nb = m.bodies.size();
  std::vector<int> in(nb, -1), out(nb, -1), n_in(nb, 0), n_out(nb, 0);
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    in[m.joints[j].child] = static_cast<int>(j);
    ++n_in[m.joints[j].child];
    out[m.joints[j].parent] = static_cast<int>(j);
    ++n_out[m.joints[j].parent];
  }
  auto lumpable = [&](std::size_t b) {
    const robot::BodySpec& bs = m.bodies[b];
    if (b == 0 || bs.has_collider || bs.shape.kind != robot::ShapeKind::Sphere) return false;
    if (n_in[b] != 1 || n_out[b] != 1) return false;
    const robot::JointSpec& ji = m.joints[static_cast<std::size_t>(in[b])];
    const robot::JointSpec& jo = m.joints[static_cast<std::size_t>(out[b])];
    return (ji.anchor - jo.anchor).norm() < kAnchorShift && (bs.position - ji.anchor).norm() < kSame;
  };
  std::vector<JointGroupPlan> plans;
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    if (lumpable(m.joints[j].parent)) continue;  // not the first hinge of a chain
    JointGroupPlan p;
    p.parent = m.joints[j].parent;
    std::size_t cur = j;
    p.joints.push_back(cur);
    while (lumpable(m.joints[cur].child)) {
      p.lumped.push_back(m.joints[cur].child);
      cur = static_cast<std::size_t>(out[m.joints[cur].child]);
      p.joints.push_back(cur);
    }
    p.child = m.joints[cur].child;
    const auto axis = [&](std::size_t i) { return m.joints[p.joints[i]].axis; };
    bool ok = false;
    if (p.joints.size() == 2) ok = std::abs(axis(0).dot(axis(1))) < kPerp;
    if (p.joints.size() == 3)
      ok = std::abs(axis(0).dot(axis(1))) < kPerp && std::abs(axis(1).dot(axis(2))) < kPerp &&
           std::abs(axis(0).cross(axis(1)).dot(axis(2))) > 0.1;  // not gimbal-locked at the zero pose
    if (ok) plans.push_back(std::move(p));
  }
  return plans;
}

void group_angles(const Mat3& r, const std::vector<Vec3>& a, const double* previous, double* q) {
  if (a.size() == 2) {  // R = Rot(a0, q0) Rot(a1, q1), a0 _|_ a1
    q[0] = angle_about(a[0], a[1], r * a[1]);
    q[1] = -angle_about(a[1], a[0], r.transpose() * a[0]);
    return;
  }
  // a0 . R a2 = a0 . Rot(a1, q1) a2 = c cos q1 + s sin q1.
  const double c = a[0].dot(a[2]);
  const double s = a[0].dot(a[1].cross(a[2]));
  const double d = a[0].dot(r * a[2]);
  const double rho = std::hypot(c, s);
  const double phi = std::atan2(s, c);
  const double alpha = std::acos(std::clamp(d / rho, -1.0, 1.0));
  const double q1a = wrap(phi + alpha), q1b = wrap(phi - alpha);
  q[1] = std::abs(wrap(q1a - previous[1])) <= std::abs(wrap(q1b - previous[1])) ? q1a : q1b;
  q[0] = angle_about(a[0], rot(a[1], q[1]) * a[2], r * a[2]);
  q[2] = -angle_about(a[2], rot(a[1], -q[1]) * a[0], r.transpose() * a[0]);
}

void group_world_axes(const Mat3& parent_rotation, const std::vector<Vec3>& a, const double* q, Vec3* out) {
  Mat3 frame = parent_rotation;
  for (std::size_t i = 0; i < a.size(); ++i) {
    out[i] = frame * a[i];
    frame = frame * rot(a[i], q[i]);
  }
}

void dual_basis(const Vec3* a, std::size_t k, Vec3* b) {
  if (k == 1) {
    b[0] = a[0] / a[0].squaredNorm();
    return;
  }
  if (k == 3) {
    Mat3 m;
    m << a[0], a[1], a[2];
    const Mat3 inv_t = m.inverse().transpose();
    for (int i = 0; i < 3; ++i) b[i] = inv_t.col(i);
    return;
  }
  // k = 2: b = A (A^T A)^-1
  const double g00 = a[0].dot(a[0]), g01 = a[0].dot(a[1]), g11 = a[1].dot(a[1]);
  const double det = g00 * g11 - g01 * g01;
  b[0] = (g11 * a[0] - g01 * a[1]) / det;
  b[1] = (g00 * a[1] - g01 * a[0]) / det;
}

}  // namespace kicklab::sim
