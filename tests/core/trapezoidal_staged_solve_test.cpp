// The staged solve is not the CAV's alone (issue 31): a second problem, of
// another scheme, goes through the same refine loop (passes, its own
// refinement rule, transfers between meshes), is decoded as an interpolant,
// and is certified by the same finish.
#include <gtest/gtest.h>

#include "core/case_solve_stages.hpp"
#include "tests/core/trapezoidal_double_integrator_problem.hpp"

namespace cavopt {
namespace {

using testing::HalveIntervals;
using testing::TrapezoidalDoubleIntegrator;
using testing::TrapezoidalDoubleIntegratorProblem;

CaseSolver::Options ToyOptions() {
  CaseSolver::Options o;
  o.mesh.kind = MeshOptions::Kind::kAdaptive;
  // The estimate is h^3 / 2 here (u is linear, |u0 - u1| = 12 h, 1 + max|x|
  // = 2): 2e-6 is met at 80 intervals, not at 40 (7.8e-6).
  o.mesh.refinement.tolerance = 2e-6;
  o.mesh.refinement.max_passes = 6;
  o.refinement_rule = HalveIntervals;
  return o;
}

RefinedSolve SolveToy(const CaseSolver::Options& o, std::vector<StageRecord>* stages,
                      std::vector<MeshPass>* passes) {
  const TrapezoidalDoubleIntegratorProblem problem;
  std::unique_ptr<Transcription> first = problem.Transcribe(Mesh::Uniform(5, 6, false));
  StartPoint start{Eigen::VectorXd::Constant(first->NumVariables(), 0.5), {}, {}, {}};
  return RefineLoop(o, problem, std::move(first), start, stages, passes);
}

TEST(TrapezoidalStagedSolve, RefinesToItsToleranceWithItsOwnRule) {
  std::vector<StageRecord> stages;
  std::vector<MeshPass> passes;
  const RefinedSolve done = SolveToy(ToyOptions(), &stages, &passes);
  ASSERT_TRUE(done.summary.Converged()) << done.summary.message;
  EXPECT_EQ(done.note, "");
  // 5 -> 10 -> 20 -> 40 -> 80 intervals, each pass a converged solve whose
  // estimate falls 8-fold as h -> 0 (third order; measured 8.92, 8.23 from
  // the coarsest meshes, where u is not yet linear, then nearer 8).
  ASSERT_EQ(passes.size(), 5u);
  ASSERT_EQ(stages.size(), 5u);
  for (size_t p = 0; p < passes.size(); ++p) {
    EXPECT_EQ(passes[p].mesh.NumSegments(), 5 << p);
    EXPECT_EQ(passes[p].status, SolveStatus::kConverged);
    EXPECT_EQ(stages[p].stage, "pass");
    if (p > 0) {
      EXPECT_GT(passes[p - 1].max_error / passes[p].max_error, 7.5) << "pass " << p;
      EXPECT_LT(passes[p - 1].max_error / passes[p].max_error, 9.5) << "pass " << p;
    }
  }
  EXPECT_GT(passes[3].max_error, 2e-6);
  EXPECT_LE(passes[4].max_error, 2e-6);

  const Transcription& t = *done.kept;
  EXPECT_EQ(t.Scheme(), CollocationScheme::kTrapezoidal);
  EXPECT_EQ(t.mesh(), passes.back().mesh);
  const Eigen::VectorXd& x = done.summary.x;
  EXPECT_LT(MaxViolation(t, x), 1e-8);
  EXPECT_LT(std::abs(t.Cost(x) - 12.0), 50.0 / (80 * 80));  // 46.1 / K^2 measured

  // Decoded: the boundary values exactly, the interior to the scheme's accuracy
  // (x = 3 t^2 - 2 t^3, v = 6 t - 6 t^2, u = 6 - 12 t).
  const DecodedSolution d(t, x);
  EXPECT_EQ(d.FinalTime(), 1.0);
  EXPECT_EQ(d.At(0.0)(0), 0.0);
  EXPECT_EQ(d.At(0.0)(1), 0.0);
  EXPECT_EQ(d.At(1.0)(0), 1.0);
  EXPECT_EQ(d.At(1.0)(1), 0.0);
  for (double tt : {0.25, 0.5, 0.8}) {
    const Eigen::VectorXd v = d.At(tt);
    EXPECT_NEAR(v(0), 3 * tt * tt - 2 * tt * tt * tt, 1e-3) << tt;
    EXPECT_NEAR(v(1), 6 * tt - 6 * tt * tt, 2e-3) << tt;
    EXPECT_NEAR(v(2), 6 - 12 * tt, 2e-2) << tt;
  }
}

TEST(TrapezoidalStagedSolve, TheSameFinishCertifiesIt) {
  const CaseSolver::Options o = ToyOptions();
  std::vector<StageRecord> stages;
  std::vector<MeshPass> passes;
  RefinedSolve done = SolveToy(o, &stages, &passes);
  ASSERT_TRUE(done.summary.Converged()) << done.summary.message;
  const TrapezoidalDoubleIntegratorProblem problem;
  CaseResult r;
  r.summary = done.summary;
  FinishSolve(o.certificate, problem, *done.kept, done.errors, &r);
  EXPECT_EQ(r.scheme, CollocationScheme::kTrapezoidal);
  EXPECT_EQ(r.layout, 1);
  EXPECT_EQ(r.mesh, done.kept->mesh());
  EXPECT_EQ(r.mesh_errors, done.errors);
  ASSERT_TRUE(r.certificate.has_value());
  // H = u^2 + lambda_x v + lambda_v u = -36 along the optimum (lambda_x =
  // -24, lambda_v = 24 t - 12), and so is dL/dtf.
  EXPECT_TRUE(r.certificate->passed) << r.certificate->verdict;
  EXPECT_NEAR(r.certificate->hamiltonian_target, -36.0, 0.05);
  EXPECT_LT(r.certificate->hamiltonian_spread, 1e-3);
  const Eigen::MatrixXd& lam = r.certificate->costate;
  const int mid = done.kept->NumNodes() / 2;
  EXPECT_NEAR(lam(mid, 0), -24.0, 0.05);
  EXPECT_NEAR(lam(mid, 1), 0.0, 0.05);

  // Multipliers that are not the solution's fail it.
  IpoptSolver::Summary wrong = done.summary;
  for (int i = 0; i < wrong.lambda.size(); i += 2) wrong.lambda(i) *= 0.5;
  CaseResult bad;
  bad.summary = wrong;
  FinishSolve(o.certificate, problem, *done.kept, std::nullopt, &bad);
  ASSERT_TRUE(bad.certificate.has_value());
  EXPECT_FALSE(bad.certificate->passed);

  // An unconverged iterate has no certificate.
  CaseResult unconverged;
  unconverged.summary = done.summary;
  unconverged.summary.status = SolveStatus::kMaxIterations;
  FinishSolve(o.certificate, problem, *done.kept, std::nullopt, &unconverged);
  EXPECT_FALSE(unconverged.certificate.has_value());
  EXPECT_EQ(unconverged.mesh_errors.size(), static_cast<size_t>(done.kept->mesh().NumSegments()));
}

}  // namespace
}  // namespace cavopt
