// The CAV nominal on a segmented mesh with both factorizations: the same
// optimum (J to 1e-8 relative), the same active bounds, every constraint met.
#include <gtest/gtest.h>

#include "core/case_solver.hpp"
#include "core/kkt_linear_solver.hpp"
#include "tests/core/solution_checks.hpp"

namespace cavopt {
namespace {

// Bounds with a multiplier well above the barrier's residue on inactive
// ones (mu ~ 1e-9 at tol 1e-8).
std::vector<int> ActiveBounds(const IpoptSolver::Summary& s) {
  std::vector<int> active;
  for (int i = 0; i < s.z_lo.size(); ++i) {
    if (s.z_lo(i) > 1e-5) active.push_back(i);
    if (s.z_up(i) > 1e-5) active.push_back(-1 - i);
  }
  return active;
}

TEST(KktCaseSolve, NominalSegmentedSameOptimumWithBothFactorizations) {
  const CavParameters p = CavParameters::Nominal();
  CaseSolver::Options o;
  o.mesh.segments = 10;
  const CaseResult mumps = SolveCase(o, p, 81);
  o.ipopt.linear_solver = kKktLinearSolver;
  const CaseResult ours = SolveCase(o, p, 81);
  ExpectFeasible(p, mumps);
  ExpectFeasible(p, ours);
  EXPECT_EQ(ours.summary.linear_solver, "cavopt");
  EXPECT_GT(ours.summary.factorizations, 0);
  EXPECT_NEAR(ours.summary.objective, mumps.summary.objective,
              1e-8 * std::abs(mumps.summary.objective));
  const std::vector<int> a = ActiveBounds(mumps.summary), b = ActiveBounds(ours.summary);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  std::printf("mumps: %d iterations %.3f s; cavopt: %d iterations %.3f s (%d factorizations, %.3f s)\n",
              mumps.summary.iterations, mumps.summary.solve_seconds, ours.summary.iterations,
              ours.summary.solve_seconds, ours.summary.factorizations,
              ours.summary.factorization_seconds);
}

}  // namespace
}  // namespace cavopt
