// Hock-Schittkowski 71, the small known NLP of the solver tests.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "core/ipopt_solver.hpp"
#include "core/nlp.hpp"

namespace cavopt::testing {

// Hock-Schittkowski 71: min x1 x4 (x1+x2+x3) + x3, x1x2x3x4 >= 25,
// sum x^2 = 40, 1 <= x <= 5. Optimum f* = 17.0140173.
class Hs71 : public Nlp {
 public:
  Hs71() {
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 4; ++j) {
        jac_.rows.push_back(i);
        jac_.cols.push_back(j);
      }
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j <= i; ++j) {
        hess_.rows.push_back(i);
        hess_.cols.push_back(j);
      }
  }
  int NumVariables() const override { return 4; }
  int NumConstraints() const override { return 2; }
  void Bounds(Eigen::VectorXd* xl, Eigen::VectorXd* xu, Eigen::VectorXd* gl,
              Eigen::VectorXd* gu) const override {
    *xl = Eigen::VectorXd::Constant(4, 1.0);
    *xu = Eigen::VectorXd::Constant(4, 5.0);
    gl->resize(2);
    gu->resize(2);
    *gl << 25.0, 40.0;
    *gu << std::numeric_limits<double>::infinity(), 40.0;
  }
  double Cost(const Eigen::VectorXd& x) const override {
    return x(0) * x(3) * (x(0) + x(1) + x(2)) + x(2);
  }
  void CostGradient(const Eigen::VectorXd& x, Eigen::VectorXd* g) const override {
    g->resize(4);
    *g << x(0) * x(3) + x(3) * (x(0) + x(1) + x(2)), x(0) * x(3), x(0) * x(3) + 1.0,
        x(0) * (x(0) + x(1) + x(2));
  }
  void Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) const override {
    g->resize(2);
    *g << x.prod(), x.squaredNorm();
  }
  const SparsityPattern& JacobianPattern() const override { return jac_; }
  void JacobianValues(const Eigen::VectorXd& x, double* v) const override {
    v[0] = x(1) * x(2) * x(3);
    v[1] = x(0) * x(2) * x(3);
    v[2] = x(0) * x(1) * x(3);
    v[3] = x(0) * x(1) * x(2);
    for (int j = 0; j < 4; ++j) v[4 + j] = 2 * x(j);
  }
  const SparsityPattern& HessianPattern() const override { return hess_; }
  void HessianValues(const Eigen::VectorXd& x, double s, const Eigen::VectorXd& l,
                     double* v) const override {
    Eigen::Matrix4d h = Eigen::Matrix4d::Zero();
    h(0, 0) = s * 2 * x(3);
    h(1, 0) = s * x(3);
    h(2, 0) = s * x(3);
    h(3, 0) = s * (2 * x(0) + x(1) + x(2));
    h(3, 1) = s * x(0);
    h(3, 2) = s * x(0);
    h(1, 0) += l(0) * x(2) * x(3);
    h(2, 0) += l(0) * x(1) * x(3);
    h(3, 0) += l(0) * x(1) * x(2);
    h(2, 1) += l(0) * x(0) * x(3);
    h(3, 1) += l(0) * x(0) * x(2);
    h(3, 2) += l(0) * x(0) * x(1);
    for (int i = 0; i < 4; ++i) h(i, i) += l(1) * 2;
    int e = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j <= i; ++j) v[e++] = h(i, j);
  }

 private:
  SparsityPattern jac_, hess_;
};

// HS71's standard starting point, primal only.
inline StartPoint Hs71Start() {
  StartPoint s;
  s.x = Eigen::Vector4d(1, 5, 5, 1);
  return s;
}

}  // namespace cavopt::testing
