// The toy problem of trapezoidal_double_integrator.hpp as a
// TranscribedProblem (issue 31), so that it goes through the same refine
// loop, finish and store as the CAV: a transfer between meshes (linear
// interpolation; the duals start cold), a Hermite-Simpson error estimate per
// interval, a certificate from the defect multipliers, and a refinement rule
// that halves the intervals whose error is above tolerance.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/mesh_refinement.hpp"
#include "core/transcribed_problem.hpp"
#include "tests/core/trapezoidal_double_integrator.hpp"

namespace cavopt::testing {

class TrapezoidalDoubleIntegratorProblem final : public TranscribedProblem {
 public:
  static const TrapezoidalDoubleIntegrator& Of(const Transcription& t) {
    const auto* toy = dynamic_cast<const TrapezoidalDoubleIntegrator*>(&t);
    if (!toy) throw std::invalid_argument("double integrator: another problem's transcription");
    return *toy;
  }

  std::unique_ptr<Transcription> Transcribe(const Mesh& mesh) const override {
    return std::make_unique<TrapezoidalDoubleIntegrator>(mesh);
  }

  StartPoint Transfer(const Transcription& from, const StartPoint& solution,
                      const Transcription& to) const override {
    const DecodedSolution f(from, solution.x);
    const TrapezoidalDoubleIntegrator& t = Of(to);
    Eigen::VectorXd x(t.NumVariables());
    for (int k = 0; k < t.NumNodes(); ++k) {
      const Eigen::VectorXd v = f.At(t.mesh().Break(k) * f.FinalTime());
      for (int j = 0; j < 3; ++j) x(t.Var(k, j)) = v(j);
    }
    x(t.TfIndex()) = f.FinalTime();
    return StartPoint{x, {}, {}, {}};
  }

  // Per interval of length h: the Hermite-Simpson residual of the
  // trapezoidal solution, x1 - x0 - h/6 (v0 + 4 v_mid + v1) with the cubic
  // Hermite midpoint v_mid = (v0 + v1)/2 + h/8 (u0 - u1), relative to
  // 1 + max |x|. (v's residual vanishes: u is linear on the interval.)
  std::vector<double> EstimateMeshError(const Transcription& on, const Eigen::VectorXd& z,
                                        std::vector<double>* peaks) const override {
    const TrapezoidalDoubleIntegrator& t = Of(on);
    double x_max = 0.0;
    for (int k = 0; k < t.NumNodes(); ++k) x_max = std::max(x_max, std::abs(z(t.Var(k, 0))));
    std::vector<double> e;
    for (int s = 0; s < t.mesh().NumSegments(); ++s) {
      const double h = z(t.TfIndex()) * t.mesh().Fraction(s);
      const double v0 = z(t.Var(s, 1)), v1 = z(t.Var(s + 1, 1));
      const double u0 = z(t.Var(s, 2)), u1 = z(t.Var(s + 1, 2));
      const double v_mid = 0.5 * (v0 + v1) + h / 8 * (u0 - u1);
      const double r = z(t.Var(s + 1, 0)) - z(t.Var(s, 0)) - h / 6 * (v0 + 4 * v_mid + v1);
      e.push_back(std::abs(r) / (1.0 + x_max));
    }
    if (peaks) peaks->assign(e.size(), 0.0);  // a split belongs at the midpoint
    return e;
  }

  // The costates lambda = -nu (nu the defect multipliers: the Lagrangian's
  // nu (x1 - x0 - h f) stands for -lambda (x' - f)), averaged onto the
  // nodes (linearly extrapolated at the ends), and H = u^2 + lambda' f,
  // which must be constant along the optimum and equal the tf component of
  // the Lagrangian's gradient (dJ/dtf with tf free; its bound multiplier here).
  SolutionCertificate Certify(const SolutionCertificate::Options& options,
                              const Transcription& on, const StartPoint& point) const override {
    const TrapezoidalDoubleIntegrator& t = Of(on);
    SolutionCertificate c;
    c.options = options;
    const int m = t.NumNodes(), k = t.mesh().NumSegments();
    const Eigen::VectorXd& z = point.x;
    c.costate.resize(m, 2);
    for (int i = 0; i < 2; ++i) {
      auto nu = [&](int s) { return point.lambda(t.DefectRow(s, i)); };
      c.costate(0, i) = -(1.5 * nu(0) - 0.5 * nu(1));
      c.costate(m - 1, i) = -(1.5 * nu(k - 1) - 0.5 * nu(k - 2));
      for (int n = 1; n + 1 < m; ++n) c.costate(n, i) = -0.5 * (nu(n - 1) + nu(n));
    }
    c.path_multiplier = Eigen::MatrixXd::Zero(m, 0);
    c.hamiltonian.resize(m);
    for (int n = 0; n < m; ++n) {
      const double v = z(t.Var(n, 1)), u = z(t.Var(n, 2));
      const double terms[] = {u * u, c.costate(n, 0) * v, c.costate(n, 1) * u};
      c.hamiltonian(n) = terms[0] + terms[1] + terms[2];
      c.hamiltonian_scale = std::max(
          c.hamiltonian_scale, std::abs(terms[0]) + std::abs(terms[1]) + std::abs(terms[2]));
    }
    c.hamiltonian_target = LagrangianTfDerivative(t, point);
    c.hamiltonian_spread = (c.hamiltonian.maxCoeff() - c.hamiltonian.minCoeff()) / c.hamiltonian_scale;
    c.hamiltonian_deviation =
        (c.hamiltonian.array() - c.hamiltonian_target).abs().maxCoeff() / c.hamiltonian_scale;
    c.passed = c.hamiltonian_spread <= options.max_hamiltonian_spread &&
               c.hamiltonian_deviation <= options.max_hamiltonian_spread;
    c.verdict = c.passed ? "pass" : "fail: H spread or deviation above the limit";
    return c;
  }

 private:
  static double LagrangianTfDerivative(const TrapezoidalDoubleIntegrator& t, const StartPoint& p) {
    Eigen::VectorXd grad;
    t.CostGradient(p.x, &grad);
    double d = grad(t.TfIndex());
    std::vector<double> jv(t.JacobianPattern().NumNonZeros());
    t.JacobianValues(p.x, jv.data());
    for (int e = 0; e < static_cast<int>(jv.size()); ++e)
      if (t.JacobianPattern().cols[e] == t.TfIndex()) d += p.lambda(t.JacobianPattern().rows[e]) * jv[e];
    return d;
  }
};

/// A refinement rule for degree-1 meshes: every interval whose error is
/// above the tolerance is split at its peak (local tau; the midpoint here).
inline Mesh HalveIntervals(const Mesh& mesh, const std::vector<double>& errors,
                           const MeshRefinement::Options& options,
                           const std::vector<double>* peaks) {
  std::vector<double> breaks = {0.0};
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    if (errors[s] > options.tolerance) {
      const double at = peaks ? (*peaks)[s] : 0.0;
      breaks.push_back(mesh.Break(s) + 0.5 * (at + 1.0) * mesh.Fraction(s));
    }
    breaks.push_back(mesh.Break(s + 1));
  }
  return Mesh(breaks, std::vector<int>(breaks.size() - 1, 1), false);
}

}  // namespace cavopt::testing
