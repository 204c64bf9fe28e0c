// Barycentric Lagrange interpolation of vector-valued node data (spec §8):
// the polynomial through all nodes, evaluated stably anywhere in [a, b].
#pragma once

#include <Eigen/Core>

namespace cavopt {

class BarycentricInterpolant {
 public:
  BarycentricInterpolant() = default;
  /// nodes: distinct abscissae (M); values: M x d, row j belongs to nodes(j).
  BarycentricInterpolant(Eigen::VectorXd nodes, Eigen::MatrixXd values);

  /// The interpolating polynomial's value at t (a d-vector).
  Eigen::VectorXd operator()(double t) const;
  /// Its value for one column only.
  double Component(double t, int column) const;
  /// The value at t into out[0..d): one pass, no allocation, one division per
  /// node (the RK4 verification's hot loop). Agrees with operator() to rounding.
  void Evaluate(double t, double* out) const;

  const Eigen::VectorXd& nodes() const { return nodes_; }
  const Eigen::MatrixXd& values() const { return values_; }

 private:
  // Fills w with the barycentric factors at t; returns the exact node index
  // when t hits one, or -1.
  int Factors(double t, Eigen::VectorXd* w) const;

  Eigen::VectorXd nodes_;
  Eigen::VectorXd bary_;  // lambda_j = 1 / prod_{k != j} (x_j - x_k), normalized
  Eigen::MatrixXd values_;
};

}  // namespace cavopt
