#include "opt/clop/quadratic.hpp"

namespace kicklab::opt::clop {

double QuadraticForm::value(const std::vector<double>& x) const {
  const Eigen::Map<const Eigen::VectorXd> v(x.data(), static_cast<Eigen::Index>(x.size()));
  return c + b.dot(v) + v.dot(a * v);
}

double QuadraticForm::change(const std::vector<double>& x, std::size_t i, double v) const {
  const auto ii = static_cast<Eigen::Index>(i);
  const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
  const double delta = v - x[i];
  // sum over j != i of A_ij x_j, read down column i (A is symmetric and stored column-major)
  const double cross = a.col(ii).dot(xv) - a(ii, ii) * x[i];
  return b(ii) * delta + a(ii, ii) * (v * v - x[i] * x[i]) + 2.0 * delta * cross;
}

std::optional<std::vector<double>> QuadraticForm::argmax() const {
  const Eigen::LLT<Eigen::MatrixXd> negative(-a);
  if (negative.info() != Eigen::Success) return std::nullopt;
  // grad q = b + 2 A x = 0  <=>  (-A) x = b / 2
  const Eigen::VectorXd x = negative.solve(0.5 * b);
  return std::vector<double>(x.data(), x.data() + x.size());
}

QuadraticBasis::QuadraticBasis(std::size_t dimensions, bool full)
    : dimensions_(dimensions),
      full_(full),
      size_(full ? (dimensions + 1) * (dimensions + 2) / 2 : 2 * dimensions + 1) {}

void QuadraticBasis::monomials(const std::vector<double>& x, double* out) const {
  std::size_t k = 0;
  out[k++] = 1.0;
  for (std::size_t i = 0; i < dimensions_; ++i) out[k++] = x[i];
  for (std::size_t i = 0; i < dimensions_; ++i) {
    if (full_) {
      for (std::size_t j = i; j < dimensions_; ++j) out[k++] = x[i] * x[j];
    } else {
      out[k++] = x[i] * x[i];
    }
  }
}

double QuadraticBasis::value(const Eigen::VectorXd& theta, const std::vector<double>& x) const {
  std::vector<double> m(size_);
  monomials(x, m.data());
  return theta.dot(Eigen::Map<const Eigen::VectorXd>(m.data(), static_cast<Eigen::Index>(size_)));
}

QuadraticForm QuadraticBasis::form(const Eigen::VectorXd& theta) const {
  const auto d = static_cast<Eigen::Index>(dimensions_);
  QuadraticForm f;
  f.b = theta.segment(1, d);
  f.a = Eigen::MatrixXd::Zero(d, d);
  f.c = theta(0);
  Eigen::Index k = 1 + d;
  for (Eigen::Index i = 0; i < d; ++i) {
    if (full_) {
      for (Eigen::Index j = i; j < d; ++j) {
        // theta_ij multiplies x_i x_j once; A holds it split over (i,j) and (j,i).
        const double t = theta(k++);
        if (i == j) {
          f.a(i, i) = t;
        } else {
          f.a(i, j) = 0.5 * t;
          f.a(j, i) = 0.5 * t;
        }
      }
    } else {
      f.a(i, i) = theta(k++);
    }
  }
  return f;
}

}  // namespace kicklab::opt::clop
