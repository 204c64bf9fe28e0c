#include "core/mesh_error.hpp"

#include <algorithm>
#include <cmath>

#include "core/barycentric_interpolant.hpp"
#include "core/lgl.hpp"

namespace cavopt {

Eigen::MatrixXd LglIntegrationMatrix(int n) {
  // A degree-n polynomial through the LGL values f_k is sum_m c_m P_m with
  // c_m = sum_k w_k f_k P_m(tau_k) / gamma_m, gamma_m = 2 / (2m + 1) for
  // m < n and 2 / n for m = n (the LGL quadrature's one inexact norm);
  // integral_{-1}^x P_0 = x + 1 and integral_{-1}^x P_m = (P_{m+1} - P_{m-1}) / (2m + 1).
  const LglGrid g = MakeLglGrid(n);
  const int m = n + 1;
  Eigen::MatrixXd coeff(m, m);  // coeff(mm, k): c_mm per unit value at node k
  for (int mm = 0; mm <= n; ++mm) {
    const double gamma = mm < n ? 2.0 / (2.0 * mm + 1.0) : 2.0 / n;
    for (int k = 0; k < m; ++k) coeff(mm, k) = g.weights(k) * LegendreP(mm, g.tau(k)) / gamma;
  }
  Eigen::MatrixXd ip(m, m);  // ip(l, mm): integral of P_mm from -1 to tau_l
  for (int l = 0; l < m; ++l) {
    const double x = g.tau(l);
    ip(l, 0) = x + 1.0;
    for (int mm = 1; mm <= n; ++mm)
      ip(l, mm) = (LegendreP(mm + 1, x) - LegendreP(mm - 1, x)) / (2.0 * mm + 1.0);
  }
  return ip * coeff;
}

std::vector<double> EstimateMeshError(const CavTranscription& t, const Eigen::VectorXd& z,
                                      std::vector<double>* peaks) {
  const Mesh& mesh = t.mesh();
  const double tf = z(t.TfIndex());
  std::vector<double> errors(mesh.NumSegments(), 0.0);
  if (peaks) peaks->assign(mesh.NumSegments(), 0.0);
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const int n = mesh.Degree(s), o = mesh.Offset(s);
    Eigen::MatrixXd nodes(n + 1, kNodeDim);
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j < kNodeDim; ++j) nodes(k, j) = z(t.Var(o + k, j));
    const BarycentricInterpolant poly(t.Grid(s).tau, nodes);
    const LglGrid fine = MakeLglGrid(n + 1);
    const Eigen::MatrixXd integrate = LglIntegrationMatrix(n + 1);
    Eigen::MatrixXd x(n + 2, kStateDim), f(n + 2, kStateDim);
    for (int l = 0; l <= n + 1; ++l) {
      const Eigen::VectorXd v = poly(fine.tau(l));
      std::array<double, kNodeDim> zl;
      for (int j = 0; j < kNodeDim; ++j) zl[j] = v(j);
      const NodeValues<double> nv = EvaluateNode(zl, t.context());
      for (int i = 0; i < kStateDim; ++i) {
        x(l, i) = v(i);
        f(l, i) = nv.f[i];
      }
    }
    const double hs = 0.5 * tf * mesh.Fraction(s);
    const Eigen::MatrixXd integrated =
        Eigen::MatrixXd::Ones(n + 2, 1) * x.row(0) + hs * (integrate * f);
    double e = 0.0;
    for (int i = 0; i < kStateDim; ++i) {
      const double scale = 1.0 + x.col(i).cwiseAbs().maxCoeff();
      e = std::max(e, (integrated.col(i) - x.col(i)).cwiseAbs().maxCoeff() / scale);
    }
    errors[s] = e;
    if (peaks) {  // the polynomial's degree N <= N + 1: fine.d differentiates it exactly
      // Interior points only: at the ends the residual is the zero mode's
      // eps L_N(+-1) = +-eps, the largest it gets on the coarse nodes.
      const Eigen::MatrixXd residual = fine.d * x - hs * f;
      double worst = -1.0;
      for (int l = 1; l <= n; ++l)
        for (int i = 0; i < kStateDim; ++i) {
          const double r = std::abs(residual(l, i)) / (1.0 + x.col(i).cwiseAbs().maxCoeff());
          if (r > worst) {
            worst = r;
            (*peaks)[s] = fine.tau(l);
          }
        }
    }
  }
  return errors;
}

}  // namespace cavopt
