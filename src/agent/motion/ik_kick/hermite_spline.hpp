#pragma once
// UT Austin Villa's kick trajectory interpolation (paper 001 section 5.1.3; the release's curve3d.cc
// HermiteSpline3D): a cubic Hermite spline through every control point, C1 continuous, over normalized time
// t in [0, 1] with uniform segments (point i at t = i / (n - 1)). Tangents, in units of one segment's
// parameter u: m_i = c (P_{i+1} - P_{i-1}) at inner points (c = 0.8 in the release, Catmull-Rom would be
// 0.5) and zero at both ends, so the foot starts and ends each curve at rest. Per segment, with u in [0, 1]:
//   P(u) = h1(u) P_i + h2(u) P_{i+1} + h3(u) m_i + h4(u) m_{i+1}
//   h1 = 2u^3 - 3u^2 + 1, h2 = -2u^3 + 3u^2, h3 = u^3 - 2u^2 + u, h4 = u^3 - u^2.
// The Euler angles of the foot are interpolated linearly over the same knots (linear_interpolation).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace kicklab::agent::ik_kick {

class HermiteSpline3 {
 public:
  // The release's tangent factor (HermiteSpline3D(points, 0.8)).
  static constexpr double kUtTangentScale = 0.8;

  // At least 2 points (std::invalid_argument otherwise).
  explicit HermiteSpline3(std::vector<Eigen::Vector3d> points, double tangent_scale = kUtTangentScale);

  // t is clamped to [0, 1].
  Eigen::Vector3d position(double t) const;
  // dP/dt (per unit of normalized time), one-sided at the knots (left limit at t = 1).
  Eigen::Vector3d velocity(double t) const;
  // The normalized time of control point i: i / (n - 1).
  double knot(std::size_t i) const;
  std::size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3d>& tangents() const { return tangents_; }

 private:
  // The segment containing t and the parameter u within it.
  std::size_t segment(double t, double& u) const;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3d> tangents_;  // per unit of segment parameter u
};

// Piecewise linear interpolation through `values` at the uniform knots i / (n - 1); t clamped to [0, 1].
// At least 1 value.
Eigen::Vector3d linear_interpolation(const std::vector<Eigen::Vector3d>& values, double t);

}  // namespace kicklab::agent::ik_kick
