// The CAV nominal on a segmented mesh with both factorizations: the same
// optimum (J to 1e-8 relative), the same active bounds, every constraint met.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/case_solver.hpp"
#include "core/kkt_linear_solver.hpp"
#include "tests/core/solution_checks.hpp"

namespace cavopt {
namespace {

// Bounds with a multiplier well above the barrier's residue on inactive
// ones (mu ~ 1e-9 at tol 1e-8). Measured gaps: the nominal on 10 segments
// 1.4e-5 against 8.8e-11; its adaptive mesh 1.4e-7 against 4.1e-10.
std::vector<int> ActiveBounds(const IpoptSolver::Summary& s) {
  std::vector<int> active;
  for (int i = 0; i < s.z_lo.size(); ++i) {
    if (s.z_lo(i) > 1e-8) active.push_back(i);
    if (s.z_up(i) > 1e-8) active.push_back(-1 - i);
  }
  return active;
}

// Two solutions of the same case on the same mesh are the same optimum: J to
// 1e-8 relative and the same active bounds.
void ExpectSameOptimum(const CaseResult& a, const CaseResult& b) {
  EXPECT_NEAR(a.summary.objective, b.summary.objective, 1e-8 * std::abs(b.summary.objective));
  ASSERT_EQ(a.mesh.breaks(), b.mesh.breaks());
  ASSERT_EQ(a.mesh.degrees(), b.mesh.degrees());
  const std::vector<int> x = ActiveBounds(a.summary), y = ActiveBounds(b.summary);
  EXPECT_FALSE(x.empty());
  EXPECT_EQ(x, y);
}

// The case solved with MUMPS and with ours: both feasible, the same J to
// 1e-8 relative, the same active bounds (on the same final mesh), no fallback.
void ExpectTheSameOptimum(const CavParameters& p, CaseSolver::Options o, int nodes) {
  o.ipopt.linear_solver = "mumps";
  const CaseResult mumps = SolveCase(o, p, nodes);
  o.ipopt.linear_solver = kKktLinearSolver;
  const CaseResult ours = SolveCase(o, p, nodes);
  ExpectFeasible(p, mumps);
  ExpectFeasible(p, ours);
  EXPECT_EQ(ours.summary.linear_solver, "cavopt");
  EXPECT_EQ(ours.Fallbacks(), 0) << ours.FirstFallbackReason();
  EXPECT_GT(ours.TotalFactorizations(), 0);
  ExpectSameOptimum(ours, mumps);
  std::printf("mumps: %d iterations %.3f s; cavopt: %d iterations %.3f s (%d factorizations, %.3f s)\n",
              mumps.TotalIterations(), mumps.total_seconds, ours.TotalIterations(),
              ours.total_seconds, ours.TotalFactorizations(), ours.TotalFactorizationSeconds());
}

TEST(KktCaseSolve, NominalSegmentedSameOptimumWithBothFactorizations) {
  CaseSolver::Options o;
  o.mesh.segments = 10;
  ExpectTheSameOptimum(CavParameters::Nominal(), o, 81);
}

// The heat-load limit binding (2000 against the free optimum's 2304.5 MJ/m^2):
// the border row of the integral constraint active. Cold from the program's
// guess the two factorizations take different paths and here end at
// different local optima (measured: ours J = 0.0058750 in 159 iterations,
// MUMPS 0.0060257 in 224), as two runs of one solver do when a step's last
// bits change (issue 34). What must hold is that each optimum is one for
// the other factorization too: warm-started from it, each stays there.
TEST(KktCaseSolve, HeatLimitedEachOptimumIsOneForTheOtherFactorization) {
  CavParameters p = CavParameters::Nominal();
  p.heat_load_max = 2000e6;
  CaseSolver::Options o;
  o.mesh.segments = 10;
  o.ipopt.linear_solver = "mumps";
  const CaseResult mumps = SolveCase(o, p, 81);
  o.ipopt.linear_solver = kKktLinearSolver;
  const CaseResult ours = SolveCase(o, p, 81);
  ExpectFeasible(p, mumps);
  ExpectFeasible(p, ours);
  EXPECT_NEAR(ours.metrics.heat_load_mj_m2, 2000.0, 0.01);
  EXPECT_NEAR(mumps.metrics.heat_load_mj_m2, 2000.0, 0.01);
  const CaseSeed from_mumps = mumps.AsSeed(p), from_ours = ours.AsSeed(p);
  const CaseResult ours_there = SolveCase(o, p, 81, &from_mumps);
  o.ipopt.linear_solver = "mumps";
  const CaseResult mumps_there = SolveCase(o, p, 81, &from_ours);
  ExpectFeasible(p, ours_there);
  ExpectFeasible(p, mumps_there);
  EXPECT_EQ(ours_there.Fallbacks(), 0) << ours_there.FirstFallbackReason();
  ExpectSameOptimum(ours_there, mumps);
  ExpectSameOptimum(mumps_there, ours);
  std::printf("cold: mumps J %.8g, cavopt J %.8g; warm from each other: %d and %d iterations\n",
              mumps.metrics.cost_J, ours.metrics.cost_J, ours_there.TotalIterations(),
              mumps_there.TotalIterations());
}

// An adaptive mesh: every refinement pass with each factorization.
TEST(KktCaseSolve, AdaptiveSameOptimumWithBothFactorizations) {
  CaseSolver::Options o;
  o.mesh.kind = MeshOptions::Kind::kAdaptive;
  o.mesh.segments = 10;
  ExpectTheSameOptimum(CavParameters::Nominal(), o, 81);
}

// Threads change the speed only: an adaptive solve (every refinement pass,
// the analyses, the delays) with two threads ends at the same bits as with
// one, with ours and with MUMPS (whose threads run only the Hessian).
TEST(KktCaseSolve, TwoThreadsGiveTheSameBitsAsOne) {
  for (const std::string& solver : {std::string(kKktLinearSolver), std::string("mumps")}) {
    CaseSolver::Options o;
    o.mesh.kind = MeshOptions::Kind::kAdaptive;
    o.mesh.segments = 10;
    o.ipopt.linear_solver = solver;
    o.ipopt.threads = 1;
    const CaseResult one = SolveCase(o, CavParameters::Nominal(), 81);
    o.ipopt.threads = 2;
    const CaseResult two = SolveCase(o, CavParameters::Nominal(), 81);
    ASSERT_TRUE(one.Converged()) << solver;
    ExpectFeasible(CavParameters::Nominal(), two);
    EXPECT_EQ(one.TotalIterations(), two.TotalIterations()) << solver;
    EXPECT_EQ(one.summary.objective, two.summary.objective) << solver;
    ASSERT_EQ(one.summary.x.size(), two.summary.x.size());
    EXPECT_TRUE((one.summary.x.array() == two.summary.x.array()).all()) << solver;
    EXPECT_TRUE((one.summary.lambda.array() == two.summary.lambda.array()).all()) << solver;
    EXPECT_EQ(one.mesh.breaks(), two.mesh.breaks());
    EXPECT_EQ(one.mesh.degrees(), two.mesh.degrees());
    EXPECT_EQ(one.Fallbacks(), 0) << one.FirstFallbackReason();
  }
}

}  // namespace
}  // namespace cavopt
