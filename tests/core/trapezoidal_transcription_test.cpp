// The Transcription seam is real (issue 31): a second transcription, not of
// the CAV and not LGL, implements it, passes the same structure check as the
// CAV's, has derivatives that match finite differences, and solves with the
// same Ipopt adapter to its known optimum at the scheme's order.
#include <gtest/gtest.h>

#include "core/ipopt_solver.hpp"
#include "tests/core/trapezoidal_double_integrator.hpp"

namespace cavopt {
namespace {

using testing::TrapezoidalDoubleIntegrator;

Eigen::VectorXd SomePoint(const TrapezoidalDoubleIntegrator& t) {
  Eigen::VectorXd z(t.NumVariables());
  for (int i = 0; i < z.size(); ++i) z(i) = std::sin(1.0 + 0.7 * i);
  z(t.TfIndex()) = 1.3;
  return z;
}

TEST(TrapezoidalTranscription, StructureAndDerivativesCheck) {
  const TrapezoidalDoubleIntegrator t(Mesh({0.0, 0.3, 0.5, 1.0}, {1, 1, 1}, false));
  EXPECT_EQ(t.Scheme(), CollocationScheme::kTrapezoidal);
  EXPECT_STREQ(ToString(t.Scheme()), "trapezoidal");
  std::string why;
  EXPECT_TRUE(t.BlockStructure().IsConsistent(t.NumVariables(), t.NumConstraints(),
                                              t.JacobianPattern(), t.HessianPattern(), &why))
      << why;

  // Gradient, Jacobian and the Hessian of the Lagrangian against central
  // differences (all functions are polynomials of degree <= 3: h = 1e-5
  // leaves ~1e-10 of truncation and roundoff).
  const Eigen::VectorXd z = SomePoint(t);
  Eigen::VectorXd lambda(t.NumConstraints());
  for (int i = 0; i < lambda.size(); ++i) lambda(i) = 0.3 - 0.2 * i;
  const double obj = 0.7, h = 1e-5;
  const int n = t.NumVariables();
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(t.NumConstraints(), n), hess = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> jv(t.JacobianPattern().NumNonZeros()), hv(t.HessianPattern().NumNonZeros());
  t.JacobianValues(z, jv.data());
  t.HessianValues(z, obj, lambda, hv.data());
  for (int e = 0; e < int(jv.size()); ++e) jac(t.JacobianPattern().rows[e], t.JacobianPattern().cols[e]) += jv[e];
  for (int e = 0; e < int(hv.size()); ++e) hess(t.HessianPattern().rows[e], t.HessianPattern().cols[e]) += hv[e];
  Eigen::VectorXd grad;
  t.CostGradient(z, &grad);
  auto lagrangian_grad = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd gc;
    t.CostGradient(x, &gc);
    std::vector<double> v(jv.size());
    t.JacobianValues(x, v.data());
    Eigen::VectorXd out = obj * gc;
    for (int e = 0; e < int(v.size()); ++e)
      out(t.JacobianPattern().cols[e]) += lambda(t.JacobianPattern().rows[e]) * v[e];
    return out;
  };
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd p = z, m = z;
    p(i) += h;
    m(i) -= h;
    EXPECT_NEAR(grad(i), (t.Cost(p) - t.Cost(m)) / (2 * h), 1e-8) << "variable " << i;
    Eigen::VectorXd gp, gm;
    t.Constraints(p, &gp);
    t.Constraints(m, &gm);
    for (int r = 0; r < t.NumConstraints(); ++r)
      EXPECT_NEAR(jac(r, i), (gp(r) - gm(r)) / (2 * h), 1e-8) << "row " << r << " variable " << i;
    const Eigen::VectorXd dl = (lagrangian_grad(p) - lagrangian_grad(m)) / (2 * h);
    for (int r = i; r < n; ++r)  // the lower triangle
      EXPECT_NEAR(hess(r, i), dl(r), 1e-8) << "Hessian (" << r << ", " << i << ")";
  }
}

// min integral u^2 with x(1) = 1 from rest to rest: J = 12, u = 6 - 12 t.
// Trapezoidal collocation is second order: halving the intervals quarters
// J's error.
TEST(TrapezoidalTranscription, SolvesToTheKnownOptimumAtSecondOrder) {
  double previous_error = 0.0;
  for (int intervals : {10, 20, 40}) {
    const TrapezoidalDoubleIntegrator t(Mesh::Uniform(intervals, intervals + 1, false));
    IpoptSolver::Summary s;
    IpoptSolver::Solve({}, t, StartPoint{Eigen::VectorXd::Constant(t.NumVariables(), 0.5), {}, {}, {}}, &s);
    ASSERT_TRUE(s.Converged()) << s.message;
    EXPECT_LT(MaxViolation(t, s.x), 1e-8);
    const int last = t.NumNodes() - 1;
    EXPECT_EQ(s.x(t.Var(0, 0)), 0.0);
    EXPECT_EQ(s.x(t.Var(last, 0)), 1.0);
    EXPECT_EQ(s.x(t.Var(last, 1)), 0.0);
    const double error = std::abs(t.Cost(s.x) - 12.0);
    // Measured: error x K^2 = 46.1 at K = 10, 20 and 40 (the scheme's
    // leading error term); a bound just above it, and the rate below.
    EXPECT_LT(error, 50.0 / (intervals * intervals)) << intervals << " intervals";
    if (previous_error > 0) {
      EXPECT_GT(previous_error / error, 3.5) << intervals << " intervals";
      EXPECT_LT(previous_error / error, 4.5) << intervals << " intervals";
    }
    previous_error = error;
    // The state follows x = 3 t^2 - 2 t^3 to the scheme's accuracy.
    for (int k = 0; k <= last; ++k) {
      const double tk = static_cast<double>(k) / last;
      EXPECT_NEAR(s.x(t.Var(k, 0)), 3 * tk * tk - 2 * tk * tk * tk, 2.0 / (intervals * intervals));
    }
  }
}

}  // namespace
}  // namespace cavopt
