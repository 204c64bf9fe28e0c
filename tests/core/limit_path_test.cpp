// The limit path (issue 34): a heat-limited case solved alone from the
// program's guess converges where the direct solve was reported infeasible,
// and a limit no trajectory can meet ends infeasible with the last limit the
// path reached in its message. With from_seeds, a seed over the case's
// limit is tightened to it from its own heat load.
#include "core/limit_path.hpp"

#include <gtest/gtest.h>

#include "core/case_solver.hpp"
#include "tests/core/solution_checks.hpp"

namespace cavopt {
namespace {

CavParameters HeatLimited(double q_mj_m2) {
  CavParameters p = CavParameters::Nominal();
  p.k3 = 0.1;  // the thesis's Q_max study (spec §10)
  p.heat_load_max = q_mj_m2 * 1e6;
  return p;
}

TEST(LimitPath, AHeatLimitedCaseAloneConvergesWhereTheDirectSolveFailed) {
  const CavParameters p = HeatLimited(1100);
  CaseSolver::Options direct;
  direct.limit_path.enabled = false;
  const CaseResult without = SolveCase(direct, p, 50);
  // Measured: Infeasible_Problem_Detected at the M = 25 rung.
  EXPECT_FALSE(without.Converged()) << without.Report();

  const CaseResult r = SolveCase(CaseSolver::Options{}, p, 50);
  // Ipopt's own measure (scaled) holds to 1e-12; in NLP units the defect
  // rows of the first nodes' control rates hold to 1.8e-6 (gradient scaling
  // of ~1e-6 there). The thesis study's stored 1100 MJ/m^2 case at M = 100
  // holds to 1.7e-5 in NLP units: this is the tight limit, not the path.
  EXPECT_LE(r.summary.scaled_violation, 1e-9);
  ExpectFeasible(p, r, /*max_violation=*/1e-5);
  EXPECT_NEAR(r.metrics.heat_load_mj_m2, 1100.0, 0.01);  // the limit binds
  // The path: the case without the limit, then limits falling by at most
  // step_ratio a step to the case's, then the solve at its tolerance.
  std::vector<double> limits;
  bool unlimited_first = false;
  for (const StageRecord& s : r.stages)
    if (s.stage == "limit") {
      if (!s.heat_load_max) unlimited_first = limits.empty();
      else limits.push_back(*s.heat_load_max);
    }
  EXPECT_TRUE(unlimited_first) << r.Report();
  ASSERT_GE(limits.size(), 2u) << r.Report();
  for (size_t i = 1; i < limits.size(); ++i) {
    EXPECT_LT(limits[i], limits[i - 1]);
    EXPECT_GE(limits[i], limits[i - 1] * LimitPath::Options{}.step_ratio * (1 - 1e-12));
  }
  EXPECT_DOUBLE_EQ(limits.back(), 1100e6);
  EXPECT_EQ(r.stages.back().stage, "pass");
}

TEST(LimitPath, ALimitNoTrajectoryMeetsEndsInfeasibleNamingTheLastFeasibleLimit) {
  CaseSolver::Options o;
  o.limit_path.step_ratio = 0.7;  // fewer steps: the test is about the end
  o.limit_path.max_halvings = 1;
  const CaseResult r = SolveCase(o, HeatLimited(200), 30);
  EXPECT_FALSE(r.Converged());
  EXPECT_NE(r.summary.message.find("the last feasible limit on the path is"), std::string::npos)
      << r.summary.message;
  EXPECT_EQ(r.stages.back().stage, "limit");
}

// The limits of a result's "limit" stages, in order (none for the unlimited
// step).
std::vector<double> PathLimits(const CaseResult& r) {
  std::vector<double> limits;
  for (const StageRecord& s : r.stages)
    if (s.stage == "limit" && s.heat_load_max) limits.push_back(*s.heat_load_max);
  return limits;
}

CaseSolver::Options FromSeeds() {
  CaseSolver::Options o;
  o.limit_path.from_seeds = true;
  return o;
}

TEST(LimitPath, ASeedOverTheCasesLimitIsTightenedFromItsOwnHeatLoad) {
  const CaseResult loose = SolveCase(CaseSolver::Options{}, HeatLimited(1700), 30);
  ASSERT_TRUE(loose.Converged()) << loose.Report();
  ASSERT_GT(loose.metrics.heat_load_mj_m2, 1400.0);
  const CaseSeed seed = loose.AsSeed(HeatLimited(1700));
  const CavParameters p = HeatLimited(1400);

  const CaseResult r = SolveCase(FromSeeds(), p, 30, &seed);
  ASSERT_TRUE(r.Converged()) << r.Report();
  ExpectFeasible(p, r, /*max_violation=*/1e-5);
  EXPECT_LE(r.metrics.heat_load_mj_m2, 1400.0 + 0.01);
  EXPECT_NEAR(r.metrics.heat_load_mj_m2, 1400.0, 0.01);  // the limit binds
  // No unlimited step and no solve at the case's limit first: the first
  // limit one step below the seed's load, each later one at most one step
  // below the last, the last the case's, then the solve at its tolerance.
  const std::vector<double> limits = PathLimits(r);
  ASSERT_GE(limits.size(), 2u) << r.Report();
  const double ratio = LimitPath::Options{}.step_ratio;
  EXPECT_EQ(r.stages.front().stage, "limit");
  for (const StageRecord& s : r.stages)
    if (s.stage == "limit") {
      EXPECT_TRUE(s.heat_load_max.has_value());
    }
  EXPECT_NEAR(limits.front(), loose.metrics.heat_load_mj_m2 * 1e6 * ratio, 1e3);
  for (size_t i = 1; i < limits.size(); ++i) {
    EXPECT_LT(limits[i], limits[i - 1]);
    EXPECT_GE(limits[i], limits[i - 1] * ratio * (1 - 1e-12));
  }
  EXPECT_DOUBLE_EQ(limits.back(), 1400e6);
  EXPECT_EQ(r.stages.back().stage, "pass");

  // Off (the default), the seed goes straight to the case's limit.
  const CaseResult direct = SolveCase(CaseSolver::Options{}, p, 30, &seed);
  ASSERT_TRUE(direct.Converged()) << direct.Report();
  EXPECT_TRUE(PathLimits(direct).empty()) << direct.Report();
  EXPECT_EQ(direct.stages.size(), 1u) << direct.Report();
}

TEST(LimitPath, ASeedWithinTheCasesLimitTakesNoPath) {
  const CaseResult tight = SolveCase(CaseSolver::Options{}, HeatLimited(1400), 30);
  ASSERT_TRUE(tight.Converged()) << tight.Report();
  const CaseSeed seed = tight.AsSeed(HeatLimited(1400));
  const CaseResult r = SolveCase(FromSeeds(), HeatLimited(1700), 30, &seed);
  ASSERT_TRUE(r.Converged()) << r.Report();
  EXPECT_TRUE(PathLimits(r).empty()) << r.Report();
  EXPECT_EQ(r.stages.size(), 1u) << r.Report();
}

TEST(LimitPath, OptionsCheckThemselves) {
  std::string why;
  LimitPath::Options o;
  EXPECT_TRUE(o.IsValid(&why));
  o.step_ratio = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("step_ratio"), std::string::npos);
  CaseSolver::Options c;
  c.limit_path.max_halvings = -1;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_EQ(why.rfind("limit_path.max_halvings", 0), 0u) << why;
}

}  // namespace
}  // namespace cavopt
