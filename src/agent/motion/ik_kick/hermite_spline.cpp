#include "agent/motion/ik_kick/hermite_spline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kicklab::agent::ik_kick {

HermiteSpline3::HermiteSpline3(std::vector<Eigen::Vector3d> points, double tangent_scale)
    : points_(std::move(points)) {
  if (points_.size() < 2) throw std::invalid_argument("a Hermite spline needs at least 2 points");
  tangents_.assign(points_.size(), Eigen::Vector3d::Zero());  // the ends stay zero
  for (std::size_t i = 1; i + 1 < points_.size(); ++i) {
    tangents_[i] = tangent_scale * (points_[i + 1] - points_[i - 1]);
  }
}

double HermiteSpline3::knot(std::size_t i) const {
  return static_cast<double>(i) / static_cast<double>(points_.size() - 1);
}

std::size_t HermiteSpline3::segment(double t, double& u) const {
  const double segments = static_cast<double>(points_.size() - 1);
  const double s = std::clamp(t, 0.0, 1.0) * segments;
  const std::size_t i = std::min(static_cast<std::size_t>(std::floor(s)), points_.size() - 2);
  u = s - static_cast<double>(i);
  return i;
}

Eigen::Vector3d HermiteSpline3::position(double t) const {
  double u = 0.0;
  const std::size_t i = segment(t, u);
  const double u2 = u * u, u3 = u2 * u;
  const double h1 = 2 * u3 - 3 * u2 + 1, h2 = -2 * u3 + 3 * u2, h3 = u3 - 2 * u2 + u, h4 = u3 - u2;
  return h1 * points_[i] + h2 * points_[i + 1] + h3 * tangents_[i] + h4 * tangents_[i + 1];
}

Eigen::Vector3d HermiteSpline3::velocity(double t) const {
  double u = 0.0;
  const std::size_t i = segment(t, u);
  const double u2 = u * u;
  const double d1 = 6 * u2 - 6 * u, d2 = -6 * u2 + 6 * u, d3 = 3 * u2 - 4 * u + 1, d4 = 3 * u2 - 2 * u;
  const double du_dt = static_cast<double>(points_.size() - 1);
  return du_dt * (d1 * points_[i] + d2 * points_[i + 1] + d3 * tangents_[i] + d4 * tangents_[i + 1]);
}

Eigen::Vector3d linear_interpolation(const std::vector<Eigen::Vector3d>& values, double t) {
  if (values.empty()) throw std::invalid_argument("linear interpolation of no values");
  if (values.size() == 1) return values.front();
  const double s = std::clamp(t, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(std::floor(s)), values.size() - 2);
  const double u = s - static_cast<double>(i);
  return (1.0 - u) * values[i] + u * values[i + 1];
}

}  // namespace kicklab::agent::ik_kick
