#pragma once
// CLOP's model family: a quadratic in the unit cube, either full (every product x_i x_j, Coulom's
// "Correlations all", (d+1)(d+2)/2 coefficients) or independent (x_i and x_i^2 only, "Correlations none",
// 2d+1 coefficients). The regression works on the coefficient vector theta through the monomials; the
// sampler and the regression-max estimator use the same function as c + b.x + x.A.x (QuadraticForm), which
// lets one Gibbs step update q in O(d) when a single coordinate moves.
#include <Eigen/Dense>
#include <cstddef>
#include <optional>
#include <vector>

namespace kicklab::opt::clop {

// q(x) = c + b.x + x.A.x with A symmetric.
struct QuadraticForm {
  double c = 0.0;
  Eigen::VectorXd b;
  Eigen::MatrixXd a;

  double value(const std::vector<double>& x) const;
  // q(x with x[i] replaced by v) - q(x), in O(d).
  double change(const std::vector<double>& x, std::size_t i, double v) const;
  // The maximum of q over R^d when A is negative definite (checked by a Cholesky factorisation of -A,
  // as CMERegressionMAPMax does); nullopt otherwise.
  std::optional<std::vector<double>> argmax() const;
};

class QuadraticBasis {
 public:
  // full = true: every product x_i x_j (i <= j); false: only the squares.
  QuadraticBasis(std::size_t dimensions, bool full);

  std::size_t dimensions() const { return dimensions_; }
  bool full() const { return full_; }
  // Number of coefficients: (d+1)(d+2)/2 when full, 2d+1 otherwise.
  std::size_t size() const { return size_; }

  // The monomials of x in coefficient order: 1, x_1..x_d, then x_i x_j for i <= j (row by row) or x_i^2.
  void monomials(const std::vector<double>& x, double* out) const;
  double value(const Eigen::VectorXd& theta, const std::vector<double>& x) const;
  QuadraticForm form(const Eigen::VectorXd& theta) const;

 private:
  std::size_t dimensions_;
  bool full_;
  std::size_t size_;
};

}  // namespace kicklab::opt::clop
