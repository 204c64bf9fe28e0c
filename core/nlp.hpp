// A smooth nonlinear program min f(x) s.t. g_lo <= g(x) <= g_up,
// x_lo <= x <= x_up, with sparse first and second derivatives. It knows
// nothing of any solver (the Ipopt adapter lives in ipopt_solver.*).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace cavopt {

/// Runs body(begin, end) on disjoint chunks that cover [0, n), perhaps on
/// several threads at once (a solver's; each index in exactly one chunk).
using ParallelFor = std::function<void(int n, const std::function<void(int begin, int end)>& body)>;

/// Sparse matrix pattern as (row, col) pairs; values follow the same order.
struct SparsityPattern {
  std::vector<int> rows, cols;
  int NumNonZeros() const { return static_cast<int>(rows.size()); }
};

class Nlp {
 public:
  virtual ~Nlp() = default;

  virtual int NumVariables() const = 0;
  virtual int NumConstraints() const = 0;
  /// Infinite bounds are +-infinity().
  virtual void Bounds(Eigen::VectorXd* x_lo, Eigen::VectorXd* x_up,
                      Eigen::VectorXd* g_lo, Eigen::VectorXd* g_up) const = 0;

  virtual double Cost(const Eigen::VectorXd& x) const = 0;
  virtual void CostGradient(const Eigen::VectorXd& x, Eigen::VectorXd* grad) const = 0;
  virtual void Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) const = 0;

  virtual const SparsityPattern& JacobianPattern() const = 0;
  /// Values in JacobianPattern() order.
  virtual void JacobianValues(const Eigen::VectorXd& x, double* values) const = 0;

  /// Lower triangle (row >= col) of the Hessian of the Lagrangian
  /// obj_factor * f(x) + lambda' g(x).
  virtual const SparsityPattern& HessianPattern() const = 0;
  virtual void HessianValues(const Eigen::VectorXd& x, double obj_factor,
                             const Eigen::VectorXd& lambda, double* values) const = 0;
  /// The same values, with evaluations over independent pieces (nodes)
  /// handed to `parallel`; an NLP that has none computes them in one call.
  virtual void HessianValues(const Eigen::VectorXd& x, double obj_factor,
                             const Eigen::VectorXd& lambda, double* values,
                             const ParallelFor& parallel) const {
    (void)parallel;
    HessianValues(x, obj_factor, lambda, values);
  }
};

}  // namespace cavopt
