// The reach check (issue 37; CaseSolver::Options::ReachCheck): a solve at a
// moved target that fails is followed by the closest-approach problem from
// the same start. On the thesis's 30-node segment, warm from the nominal
// solution:
// * 200 km downrange lies inside the turn the vehicle cannot make: the
//   direct solve fails, the closest approach converges 14.6 km short, and
//   the case is reported infeasible with that miss (measured 14.645 km).
// * 9000 km is reachable but the direct solve ends in a failed restoration;
//   the closest approach (0.7 m off) is a start at the target from which
//   the case converges in 4 iterations, and meets every constraint.
#include <gtest/gtest.h>

#include <string>

#include "core/boundary_geometry.hpp"
#include "tests/core/solution_checks.hpp"

namespace cavopt {
namespace {

CaseSolver::Options WithReachCheck() {
  CaseSolver::Options o;
  o.reach.enabled = true;
  return o;
}

// The nominal solution both tests start from, solved once.
const CaseResult& Nominal() {
  static const CaseResult r = SolveCase(CaseSolver::Options(), CavParameters::Nominal(), 30);
  return r;
}

class ReachCheck : public ::testing::Test {
 protected:
  static CaseSeed Seed() { return Nominal().AsSeed(CavParameters::Nominal()); }
};

TEST_F(ReachCheck, TargetTooNearIsInfeasibleByItsClosestApproach) {
  ASSERT_TRUE(Nominal().Converged());
  const CavParameters p = AtDownrange(200e3);
  const CaseSeed seed = Seed();
  const CaseResult r = SolveCase(WithReachCheck(), p, 30, &seed);
  ASSERT_EQ(r.summary.status, SolveStatus::kInfeasible) << r.Report();
  EXPECT_NE(r.summary.message.find("closest approach"), std::string::npos) << r.summary.message;
  // The direct solve's failure is kept in the record, then the closest
  // approach's converged solve.
  ASSERT_GE(r.stages.size(), 2u);
  EXPECT_NE(r.stages.front().status, SolveStatus::kConverged);
  EXPECT_EQ(r.stages.back().status, SolveStatus::kConverged);
  EXPECT_FALSE(r.certificate);  // of the relaxed problem: not the case's
  // The closest approach ends on the target's sphere, more than the check's
  // 1 km away, at V_f and gamma_f.
  ASSERT_TRUE(r.trajectory);
  const NodeVector xf = r.trajectory->Node(r.trajectory->NumNodes() - 1);
  EXPECT_NEAR(xf.head<3>().norm(), p.rf.norm(), 1e-2);
  const double miss = (xf.head<3>() - p.rf).norm();
  EXPECT_GT(miss, WithReachCheck().reach.infeasible_miss_m);
  EXPECT_LT(miss, 100e3);
  EXPECT_NEAR(xf.segment<3>(3).norm(), p.speed_f, 1e-2);
  char km[32];
  std::snprintf(km, sizeof km, "%.3f km", miss / 1e3);
  EXPECT_NE(r.summary.message.find(km), std::string::npos) << r.summary.message << " vs " << km;
}

TEST_F(ReachCheck, FailedSolveAtAReachableTargetConvergesFromItsClosestApproach) {
  ASSERT_TRUE(Nominal().Converged());
  const CavParameters p = AtDownrange(9000e3);
  const CaseSeed seed = Seed();
  const CaseResult r = SolveCase(WithReachCheck(), p, 30, &seed);
  // Ipopt's convergence test is on the scaled violation (ExpectFeasible
  // holds it to 1e-6); unscaled, this 9000 km flight's worst row measured
  // 2.9e-6 in NLP units, where the nominal's stay under 1e-6.
  ExpectFeasible(p, r, 1e-5);
  EXPECT_NE(r.summary.message.find("from the closest approach"), std::string::npos)
      << r.summary.message;
  ASSERT_GE(r.stages.size(), 3u);
  EXPECT_NE(r.stages.front().status, SolveStatus::kConverged);  // the direct solve
  // Without the check the same start fails: the check is what solved it.
  const CaseResult direct = SolveCase(CaseSolver::Options(), p, 30, &seed);
  EXPECT_FALSE(direct.Converged()) << direct.Report();
}

}  // namespace
}  // namespace cavopt
