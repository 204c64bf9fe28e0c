// The heat check (issue 36; CaseSolver::Options::HeatCheck): a heat-limited
// solve that fails is followed by the lowest-heat-load problem from the same
// start (the limit dropped, w Q added to J). On the thesis's 30-node segment,
// warm from the nominal solution (Q = 2232 MJ/m^2), a limit of 900 MJ/m^2:
// the direct solve ends at Ipopt's infeasibility detection, the closest
// approach converges at Q = 1120.4 MJ/m^2, and the case is reported
// infeasible with that excess (measured 220.418 MJ/m^2).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/core/solution_checks.hpp"

namespace cavopt {
namespace {

TEST(HeatCheck, LimitBelowTheLowestHeatLoadIsInfeasibleByItsClosestApproach) {
  const CaseResult nominal = SolveCase(CaseSolver::Options(), CavParameters::Nominal(), 30);
  ASSERT_TRUE(nominal.Converged()) << nominal.Report();
  const CaseSeed seed = nominal.AsSeed(CavParameters::Nominal());
  CavParameters p = CavParameters::Nominal();
  p.heat_load_max = 900e6;
  CaseSolver::Options o;
  o.heat.enabled = true;
  const CaseResult r = SolveCase(o, p, 30, &seed);
  ASSERT_EQ(r.summary.status, SolveStatus::kInfeasible) << r.Report();
  EXPECT_TRUE(ShowsOutOfReach(r.summary.message)) << r.summary.message;
  EXPECT_FALSE(ShowsTargetUnreachable(r.summary.message)) << r.summary.message;
  EXPECT_TRUE(ShowsOutOfReach("not converged: infeasible (" + r.summary.message + ")"));
  // The direct solve's failure is kept in the record, then the closest
  // approach's converged solve; its certificate would be the relaxed
  // problem's, not the case's.
  ASSERT_GE(r.stages.size(), 2u);
  EXPECT_NE(r.stages.front().status, SolveStatus::kConverged);
  EXPECT_EQ(r.stages.back().status, SolveStatus::kConverged);
  EXPECT_FALSE(r.certificate);
  // The approach is a trajectory of the case without its limit: every other
  // bound, constraint and boundary value holds, and its heat load lies
  // above the limit by more than the check's margin, below the seed's.
  // Ipopt's convergence test is on the scaled violation (ExpectFeasible
  // holds it to 1e-6); unscaled, the worst row measured 1.07e-6 in NLP units.
  CavParameters unlimited = p;
  unlimited.heat_load_max.reset();
  CaseResult as_solved = r;
  as_solved.summary.status = SolveStatus::kConverged;
  ExpectFeasible(unlimited, as_solved, 1e-5);
  const double excess = r.metrics.heat_load_mj_m2 - 900.0;
  EXPECT_GT(excess, o.heat.infeasible_excess_mj_m2);
  EXPECT_LT(r.metrics.heat_load_mj_m2, nominal.metrics.heat_load_mj_m2);
  char text[64];
  std::snprintf(text, sizeof text, "%.3f MJ/m^2 of heat load above Q_max", excess);
  EXPECT_NE(r.summary.message.find(text), std::string::npos) << r.summary.message << " vs " << text;
  // Without the check the same start fails, with no verdict.
  const CaseResult direct = SolveCase(CaseSolver::Options(), p, 30, &seed);
  EXPECT_FALSE(direct.Converged()) << direct.Report();
  EXPECT_FALSE(ShowsOutOfReach(direct.summary.message)) << direct.summary.message;
}

TEST(HeatCheck, OptionsCheckThemselves) {
  CaseSolver::Options o;
  std::string why;
  o.heat.weight = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("heat.weight", 0), 0u) << why;
  o.heat.weight = 1e4;
  o.heat.infeasible_excess_mj_m2 = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("heat.infeasible_excess_mj_m2", 0), 0u) << why;
}

}  // namespace
}  // namespace cavopt
