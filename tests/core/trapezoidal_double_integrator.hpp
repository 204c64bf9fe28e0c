// A second transcription behind the Transcription interface (issue 31), for
// tests: trapezoidal collocation of the minimum-energy double integrator
//
//   min J = integral_0^tf u^2 dt,  x' = v, v' = u,
//   x(0) = v(0) = 0, x(tf) = 1, v(tf) = 0, tf = 1 (held by its bounds),
//
// whose optimum is u(t) = 6 - 12 t, x(t) = 3 t^2 - 2 t^3, J = 12. On a mesh
// of degree-1 segments (one interval each); variables node-major (x, v, u)
// then tf; rows: each interval's two defects, in interval order.
#pragma once

#include <cmath>
#include <utility>
#include <limits>
#include <stdexcept>

#include "core/transcription.hpp"

namespace cavopt::testing {

class TrapezoidalDoubleIntegrator final : public Transcription {
 public:
  explicit TrapezoidalDoubleIntegrator(const Mesh& mesh) : mesh_(mesh) {
    for (int s = 0; s < mesh.NumSegments(); ++s)
      if (mesh.Degree(s) != 1) throw std::invalid_argument("trapezoidal: segments of degree 1");
    BuildPatterns();
  }

  CollocationScheme Scheme() const override { return CollocationScheme::kTrapezoidal; }
  int LayoutVersion() const override { return 1; }
  const Mesh& mesh() const override { return mesh_; }
  int NumNodes() const override { return mesh_.NumNodes(); }
  int TfIndex() const override { return 3 * NumNodes(); }
  int Var(int node, int j) const { return 3 * node + j; }  // j: 0 x, 1 v, 2 u

  int NumVariables() const override { return 3 * NumNodes() + 1; }
  int NumConstraints() const override { return 2 * mesh_.NumSegments(); }
  void Bounds(Eigen::VectorXd* x_lo, Eigen::VectorXd* x_up, Eigen::VectorXd* g_lo,
              Eigen::VectorXd* g_up) const override {
    const double inf = std::numeric_limits<double>::infinity();
    x_lo->setConstant(NumVariables(), -inf);
    x_up->setConstant(NumVariables(), inf);
    const int last = NumNodes() - 1;
    const std::pair<int, double> fixed[] = {
        {Var(0, 0), 0.0}, {Var(0, 1), 0.0}, {Var(last, 0), 1.0}, {Var(last, 1), 0.0}, {TfIndex(), 1.0}};
    for (auto [v, value] : fixed)
      (*x_lo)(v) = (*x_up)(v) = value;
    g_lo->setZero(NumConstraints());
    g_up->setZero(NumConstraints());
  }
  double Cost(const Eigen::VectorXd& z) const override {
    double j = 0.0;
    for (int s = 0; s < mesh_.NumSegments(); ++s)
      j += 0.5 * H(z, s) * (Sq(z(Var(s, 2))) + Sq(z(Var(s + 1, 2))));
    return j;
  }
  void CostGradient(const Eigen::VectorXd& z, Eigen::VectorXd* grad) const override {
    grad->setZero(NumVariables());
    for (int s = 0; s < mesh_.NumSegments(); ++s) {
      const double u0 = z(Var(s, 2)), u1 = z(Var(s + 1, 2));
      (*grad)(Var(s, 2)) += H(z, s) * u0;
      (*grad)(Var(s + 1, 2)) += H(z, s) * u1;
      (*grad)(TfIndex()) += 0.5 * mesh_.Fraction(s) * (Sq(u0) + Sq(u1));
    }
  }
  void Constraints(const Eigen::VectorXd& z, Eigen::VectorXd* g) const override {
    g->resize(NumConstraints());
    for (int s = 0; s < mesh_.NumSegments(); ++s)
      for (int i = 0; i < 2; ++i)  // x' = v, v' = u
        (*g)(2 * s + i) = z(Var(s + 1, i)) - z(Var(s, i)) -
                          0.5 * H(z, s) * (z(Var(s, i + 1)) + z(Var(s + 1, i + 1)));
  }
  const SparsityPattern& JacobianPattern() const override { return jac_; }
  void JacobianValues(const Eigen::VectorXd& z, double* values) const override {
    int e = 0;
    for (int s = 0; s < mesh_.NumSegments(); ++s)
      for (int i = 0; i < 2; ++i) {
        const double h = H(z, s), rate = z(Var(s, i + 1)) + z(Var(s + 1, i + 1));
        for (double d : {-1.0, 1.0, -0.5 * h, -0.5 * h, -0.5 * mesh_.Fraction(s) * rate})
          values[e++] = d;
      }
  }
  const SparsityPattern& HessianPattern() const override { return hess_; }
  void HessianValues(const Eigen::VectorXd& z, double obj_factor, const Eigen::VectorXd& lambda,
                     double* values) const override {
    // Entries: per node (u, u), (tf, v), (tf, u), in node order.
    const int n = NumNodes();
    for (int e = 0; e < 3 * n; ++e) values[e] = 0.0;
    for (int s = 0; s < mesh_.NumSegments(); ++s) {
      const double h = H(z, s), f = mesh_.Fraction(s);
      for (int k : {s, s + 1}) {
        values[3 * k] += obj_factor * h;
        values[3 * k + 1] += -0.5 * f * lambda(2 * s);
        values[3 * k + 2] += obj_factor * f * z(Var(k, 2)) - 0.5 * f * lambda(2 * s + 1);
      }
    }
  }
  Eigen::MatrixXd ValuesAtNodes(const Eigen::VectorXd& z) const override {
    Eigen::MatrixXd v(NumNodes(), 3);
    for (int k = 0; k < NumNodes(); ++k)
      for (int j = 0; j < 3; ++j) v(k, j) = z(Var(k, j));
    return v;
  }
  double FinalTime(const Eigen::VectorXd& z) const override { return z(TfIndex()); }
  /// Row of interval s's defect of x (i = 0) or v (i = 1).
  int DefectRow(int s, int i) const { return 2 * s + i; }
  NlpBlockStructure BlockStructure() const override {
    NlpBlockStructure b;
    const int k = mesh_.NumSegments();
    b.segments.resize(k);
    b.separators.resize(k - 1);
    auto node = [&](std::vector<int>* v, int n) {
      for (int j = 0; j < 3; ++j) v->push_back(Var(n, j));
    };
    node(&b.segments.front().variables, 0);
    node(&b.segments.back().variables, NumNodes() - 1);
    for (int s = 0; s < k; ++s) b.segments[s].rows = {2 * s, 2 * s + 1};
    for (int s = 0; s + 1 < k; ++s) node(&b.separators[s].variables, s + 1);
    b.border.variables = {TfIndex()};
    return b;
  }

 private:
  static double Sq(double a) { return a * a; }
  double H(const Eigen::VectorXd& z, int s) const { return z(TfIndex()) * mesh_.Fraction(s); }
  void BuildPatterns() {
    for (int s = 0; s < mesh_.NumSegments(); ++s)
      for (int i = 0; i < 2; ++i)
        for (int v : {Var(s, i), Var(s + 1, i), Var(s, i + 1), Var(s + 1, i + 1), TfIndex()}) {
          jac_.rows.push_back(2 * s + i);
          jac_.cols.push_back(v);
        }
    for (int k = 0; k < NumNodes(); ++k)
      for (const auto& [r, c] : {std::pair{Var(k, 2), Var(k, 2)}, std::pair{TfIndex(), Var(k, 1)},
                                 std::pair{TfIndex(), Var(k, 2)}}) {
        hess_.rows.push_back(r);
        hess_.cols.push_back(c);
      }
  }

  Mesh mesh_;
  SparsityPattern jac_, hess_;
};

}  // namespace cavopt::testing
