// The covector mapping (core/costate_estimate.*) on a problem with an
// analytic costate, transcribed exactly as CavTranscription transcribes the
// CAV (shared breakpoint nodes, D x - h_s f defects, optional zero mode):
//
//   min J = int_0^tf (x^2/2 + u^2/2 + 1/2) dt,  x' = u,  x(0) = 1,
//   x(tf) = 1/2, tf free.
//
// Pontryagin: u = -lambda, lambda' = -x, H = x^2/2 - lambda^2/2 + 1/2 = 0
// (free tf, autonomous), so x = sinh(t0 - t), lambda = cosh(t0 - t) with
// t0 = asinh(1) and tf = t0 - asinh(1/2) = 0.40005.
#include <gtest/gtest.h>

#include <cmath>

#include "core/costate_estimate.hpp"
#include "core/ipopt_solver.hpp"
#include "core/lgl.hpp"
#include "core/mesh.hpp"
#include "core/nlp.hpp"
#include "core/segmented_interpolant.hpp"

namespace cavopt {
namespace {

const double kT0 = std::asinh(1.0);
const double kTf = kT0 - std::asinh(0.5);

// z = (x_0, u_0, ..., x_{M-1}, u_{M-1}, tf, [eps_s]).
class ScalarLgl final : public Nlp {
 public:
  explicit ScalarLgl(const Mesh& mesh) : mesh_(mesh), m_(mesh.NumNodes()) {
    for (int s = 0; s < mesh.NumSegments(); ++s) grids_.push_back(MakeLglGrid(mesh.Degree(s)));
    w_ = NodeWeights(mesh, grids_);
    for (int s = 0; s < mesh.NumSegments(); ++s) {
      base_.push_back(rows_);
      rows_ += mesh.Degree(s) + 1;
    }
    for (int s = 0; s < mesh.NumSegments(); ++s)
      for (int k = 0; k <= mesh.Degree(s); ++k) {
        for (int l = 0; l <= mesh.Degree(s); ++l) Add(&jac_, Row(s, k), X(mesh.Offset(s) + l));
        Add(&jac_, Row(s, k), U(mesh.Offset(s) + k));
        Add(&jac_, Row(s, k), Tf());
        if (mesh.zero_mode()) Add(&jac_, Row(s, k), Tf() + 1 + s);
      }
    for (int k = 0; k < m_; ++k) {
      Add(&hess_, X(k), X(k));
      Add(&hess_, U(k), U(k));
      Add(&hess_, Tf(), X(k));
      Add(&hess_, Tf(), U(k));
    }
  }
  int X(int k) const { return 2 * k; }
  int U(int k) const { return 2 * k + 1; }
  int Tf() const { return 2 * m_; }
  int Row(int s, int k) const { return base_[s] + k; }
  const Mesh& mesh() const { return mesh_; }
  const std::vector<LglGrid>& grids() const { return grids_; }

  int NumVariables() const override {
    return 2 * m_ + 1 + (mesh_.zero_mode() ? mesh_.NumSegments() : 0);
  }
  int NumConstraints() const override { return rows_; }
  void Bounds(Eigen::VectorXd* xl, Eigen::VectorXd* xu, Eigen::VectorXd* gl,
              Eigen::VectorXd* gu) const override {
    const double inf = std::numeric_limits<double>::infinity();
    xl->setConstant(NumVariables(), -inf);
    xu->setConstant(NumVariables(), inf);
    (*xl)(X(0)) = (*xu)(X(0)) = 1.0;
    (*xl)(X(m_ - 1)) = (*xu)(X(m_ - 1)) = 0.5;
    (*xl)(Tf()) = 0.05;
    (*xu)(Tf()) = 5.0;
    gl->setZero(rows_);
    gu->setZero(rows_);
  }
  double Cost(const Eigen::VectorXd& z) const override {
    double sum = 0.0;
    for (int k = 0; k < m_; ++k) sum += w_[k] * Integrand(z(X(k)), z(U(k)));
    return 0.5 * z(Tf()) * sum;
  }
  void CostGradient(const Eigen::VectorXd& z, Eigen::VectorXd* g) const override {
    g->setZero(NumVariables());
    double sum = 0.0;
    for (int k = 0; k < m_; ++k) {
      (*g)(X(k)) = 0.5 * z(Tf()) * w_[k] * z(X(k));
      (*g)(U(k)) = 0.5 * z(Tf()) * w_[k] * z(U(k));
      sum += w_[k] * Integrand(z(X(k)), z(U(k)));
    }
    (*g)(Tf()) = 0.5 * sum;
  }
  void Constraints(const Eigen::VectorXd& z, Eigen::VectorXd* g) const override {
    g->resize(rows_);
    for (int s = 0; s < mesh_.NumSegments(); ++s) {
      const int o = mesh_.Offset(s);
      const double hs = 0.5 * z(Tf()) * mesh_.Fraction(s);
      for (int k = 0; k <= mesh_.Degree(s); ++k) {
        double d = -hs * z(U(o + k));
        for (int l = 0; l <= mesh_.Degree(s); ++l) d += grids_[s].d(k, l) * z(X(o + l));
        if (mesh_.zero_mode()) d -= z(Tf() + 1 + s) * grids_[s].legendre(k);
        (*g)(Row(s, k)) = d;
      }
    }
  }
  const SparsityPattern& JacobianPattern() const override { return jac_; }
  void JacobianValues(const Eigen::VectorXd& z, double* v) const override {
    int e = 0;
    for (int s = 0; s < mesh_.NumSegments(); ++s) {
      const int o = mesh_.Offset(s);
      const double frac = mesh_.Fraction(s);
      for (int k = 0; k <= mesh_.Degree(s); ++k) {
        for (int l = 0; l <= mesh_.Degree(s); ++l) v[e++] = grids_[s].d(k, l);
        v[e++] = -0.5 * z(Tf()) * frac;
        v[e++] = -0.5 * frac * z(U(o + k));
        if (mesh_.zero_mode()) v[e++] = -grids_[s].legendre(k);
      }
    }
  }
  const SparsityPattern& HessianPattern() const override { return hess_; }
  void HessianValues(const Eigen::VectorXd& z, double obj, const Eigen::VectorXd& lam,
                     double* v) const override {
    std::vector<double> lam_u(m_, 0.0);  // sum over segments of fraction x Lambda
    for (int s = 0; s < mesh_.NumSegments(); ++s)
      for (int k = 0; k <= mesh_.Degree(s); ++k)
        lam_u[mesh_.Offset(s) + k] += mesh_.Fraction(s) * lam(Row(s, k));
    int e = 0;
    for (int k = 0; k < m_; ++k) {
      v[e++] = obj * 0.5 * z(Tf()) * w_[k];
      v[e++] = obj * 0.5 * z(Tf()) * w_[k];
      v[e++] = obj * 0.5 * w_[k] * z(X(k));
      v[e++] = obj * 0.5 * w_[k] * z(U(k)) - 0.5 * lam_u[k];
    }
  }

 private:
  static double Integrand(double x, double u) { return 0.5 * x * x + 0.5 * u * u + 0.5; }
  static void Add(SparsityPattern* p, int r, int c) {
    p->rows.push_back(r);
    p->cols.push_back(c);
  }
  Mesh mesh_;
  int m_;
  std::vector<LglGrid> grids_;
  std::vector<double> w_;
  std::vector<int> base_;
  int rows_ = 0;
  SparsityPattern jac_, hess_;
};

struct Solved {
  IpoptSolver::Summary summary;
  CostateEstimate costate;
  Eigen::VectorXd t, hamiltonian;
};

Solved Solve(const ScalarLgl& nlp) {
  const Mesh& mesh = nlp.mesh();
  StartPoint start;
  start.x = Eigen::VectorXd::Zero(nlp.NumVariables());
  const Eigen::VectorXd tau = NodeTaus(mesh);
  for (int k = 0; k < mesh.NumNodes(); ++k) {
    start.x(nlp.X(k)) = 1.0 - 0.25 * (tau(k) + 1.0);
    start.x(nlp.U(k)) = -1.0;
  }
  start.x(nlp.Tf()) = 1.0;
  IpoptSolver::Options options;
  options.tolerance = 1e-12;
  options.warm_start = false;
  Solved out;
  IpoptSolver::Solve(options, nlp, start, &out.summary);
  const Eigen::VectorXd& lam = out.summary.lambda;
  out.costate = EstimateCostates(mesh, nlp.grids(), 1,
                                 [&](int s, int j, int) { return lam(nlp.Row(s, j)); });
  const Eigen::VectorXd& z = out.summary.x;
  const double tf = z(nlp.Tf());
  out.t = 0.5 * (tau.array() + 1.0) * tf;
  out.hamiltonian.resize(mesh.NumNodes());
  for (int k = 0; k < mesh.NumNodes(); ++k) {
    const double x = z(nlp.X(k)), u = z(nlp.U(k));
    out.hamiltonian(k) = 0.5 * x * x + 0.5 * u * u + 0.5 + out.costate.lambda(k, 0) * u;
  }
  return out;
}

double CostateError(const Solved& s) {
  double e = 0.0;
  for (int k = 0; k < s.t.size(); ++k)
    e = std::max(e, std::abs(s.costate.lambda(k, 0) - std::cosh(kT0 - s.t(k))));
  return e;
}

// The tolerance, 1e-8 on the costate (analytic values 1.12 ... 1.41) and on
// H (analytic 0): a smooth solution, so LGL converges spectrally. Measured:
// N = 3, 5, 6, 8: costate errors 4.4e-4, 2.7e-7, 7.8e-9, 2.6e-12; the
// three-segment mesh below 6.9e-10 (H 9.0e-10, sides apart by 1.4e-9).
TEST(CostateEstimate, SingleSegmentMatchesTheAnalyticCostateAndHamiltonian) {
  const ScalarLgl nlp(Mesh::Single(8));
  const Solved s = Solve(nlp);
  ASSERT_TRUE(s.summary.Converged()) << s.summary.message;
  EXPECT_NEAR(s.summary.x(nlp.Tf()), kTf, 1e-9);
  EXPECT_LT(CostateError(s), 1e-8);
  EXPECT_LT(s.hamiltonian.cwiseAbs().maxCoeff(), 1e-8);
  // Ends: lambda(0) = cosh(t0) = sqrt(2), lambda(tf) = cosh(asinh(1/2)).
  EXPECT_NEAR(s.costate.lambda(0, 0), std::sqrt(2.0), 1e-8);
  EXPECT_NEAR(s.costate.lambda(8, 0), std::sqrt(1.25), 1e-8);
}

TEST(CostateEstimate, SegmentedMeshWithZeroModeMatchesToo) {
  const ScalarLgl nlp(Mesh({0.0, 0.3, 0.65, 1.0}, {6, 5, 6}, /*zero_mode=*/true));
  const Solved s = Solve(nlp);
  ASSERT_TRUE(s.summary.Converged()) << s.summary.message;
  EXPECT_NEAR(s.summary.x(nlp.Tf()), kTf, 1e-9);
  EXPECT_LT(CostateError(s), 1e-8);
  EXPECT_LT(s.hamiltonian.cwiseAbs().maxCoeff(), 1e-8);
  // Both sides of each breakpoint agree with each other, not only on average.
  for (int s_ = 1; s_ < 3; ++s_) EXPECT_LT(s.costate.side_jump(nlp.mesh().Offset(s_)), 1e-8);
}

TEST(CostateEstimate, ErrorFallsAsTheMeshIsRefined) {
  double previous = 1.0;
  for (int n : {3, 5, 8}) {
    const Solved s = Solve(ScalarLgl(Mesh::Single(n)));
    ASSERT_TRUE(s.summary.Converged()) << n;
    const double e = CostateError(s);
    EXPECT_LT(e, 0.1 * previous) << "N = " << n;
    previous = e;
  }
}

// The mapping's sign and weight, and the null mode: multipliers
// Lambda_j = -w_j p(tau_j) map to p itself (p of degree < N has no L_N
// component), and adding any multiple of w_j L_N(tau_j) changes nothing.
TEST(CostateEstimate, MapsByMinusMultiplierOverLocalWeightAndDropsTheNullMode) {
  const Mesh mesh({0.0, 0.5, 1.0}, {2, 3}, false);
  const std::vector<LglGrid> grids = {MakeLglGrid(2), MakeLglGrid(3)};
  // p = 1 + tau on segment 0 (2 at its end), 2 + tau on segment 1 (1 at its start).
  auto p = [](int s, double tau) { return s == 0 ? 1.0 + tau : 2.0 + tau; };
  for (double null_mode : {0.0, 7.5}) {
    const CostateEstimate e = EstimateCostates(mesh, grids, 2, [&](int s, int j, int i) {
      const LglGrid& g = grids[s];
      return -g.weights(j) * (i + 1) * p(s, g.tau(j)) + null_mode * g.weights(j) * g.legendre(j);
    });
    EXPECT_NEAR(e.lambda(0, 0), 0.0, 1e-12);
    EXPECT_NEAR(e.lambda(1, 1), 2.0, 1e-12);  // segment 0's midpoint: 2 x (1 + 0)
    // Node 2 is shared: the mean of 2 (segment 0) and 1 (segment 1), x 2 for state 1.
    EXPECT_NEAR(e.lambda(2, 1), 3.0, 1e-12);
    EXPECT_NEAR(e.side_jump(2), 2.0, 1e-12);
    EXPECT_NEAR(e.lambda(5, 0), 3.0, 1e-12);
    EXPECT_EQ(e.side_jump(1), 0.0);
  }
}

}  // namespace
}  // namespace cavopt
