// End-to-end solves of the CAV problem from the program's own guess: each
// answer is checked for convergence AND for every bound and constraint of the
// spec and its boundary values, not only for Ipopt's word.
#include "core/case_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <ostream>

#include "core/cav_transcription.hpp"
#include "core/lgl.hpp"
#include "tests/core/solution_checks.hpp"

namespace cavopt {
namespace {

struct Case {
  int nodes;
  double k3;
  friend void PrintTo(const Case& c, std::ostream* os) { *os << "M=" << c.nodes << " k3=" << c.k3; }
};

class ColdSolve : public ::testing::TestWithParam<Case> {};

TEST(CaseSolverOptions, CheckThemselvesNamingTheField) {
  std::string why;
  EXPECT_TRUE(CaseSolver::Options{}.IsValid(&why)) << why;
  CaseSolver::Options o;
  o.ladder = {25, 2};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "ladder: node counts must be >= 3");
  o = {};
  o.adaptive_ladder = {2};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "adaptive_ladder: node counts must be >= 3");
  o = {};
  o.ladder_tolerance = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "ladder_tolerance: must be > 0");
  // A solve with invalid options is an outcome, not an exception.
  o.adaptive_ladder = {2};
  o.ladder_tolerance = 1e-6;
  const CaseResult r = SolveCase(o, CavParameters::Nominal(), 25);
  EXPECT_EQ(r.summary.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.summary.message.find("adaptive_ladder"), std::string::npos) << r.summary.message;
}

TEST_P(ColdSolve, ConvergesFromOwnGuessAndMeetsEveryConstraint) {
  CavParameters p;
  p.k3 = GetParam().k3;
  const CaseResult r = SolveCase(CaseSolver::Options{}, p, GetParam().nodes);
  ExpectFeasible(p, r);
  EXPECT_EQ(r.seed_source, "guess");
  // No tf window here: spec §11, local optima differ in tf by over 100 s
  // (M = 25 lands near 520 s, M = 100 with k3 = 1 near 786 s); the thesis's
  // 600-700 s is checked on the nominal M = 100 answer below.
  EXPECT_NEAR(r.metrics.cost_J, SpecCost(p, *r.trajectory), 1e-9 * r.metrics.cost_J);
  EXPECT_LE(r.summary.dual_infeasibility, 1e-6);  // Ipopt's default dual_inf_tol
}

INSTANTIATE_TEST_SUITE_P(NodeCounts, ColdSolve,
                         ::testing::Values(Case{25, 0.1}, Case{50, 0.1}, Case{75, 0.1},
                                           Case{100, 0.1}, Case{25, 1.0}, Case{50, 1.0},
                                           Case{75, 1.0}, Case{100, 1.0}),
                         [](const auto& info) {
                           char name[32];  // snprintf: GCC 12 warns falsely on string +
                           std::snprintf(name, sizeof name, "M%d_k3_%s", info.param.nodes,
                                         info.param.k3 == 1.0 ? "1" : "0p1");
                           return std::string(name);
                         });

// Every Ipopt call of a solve (the continuation rungs, the final one) is in
// the log: Debian's Ipopt truncates its output file, so each call appends.
TEST(IpoptLog, KeepsEveryCallOfTheLadder) {
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("cavopt-ipopt-log-" + std::to_string(getpid()) + ".log")).string();
  std::ofstream(log) << "an earlier line\n";
  CaseSolver::Options o;
  o.ipopt.output_file = log;
  const CaseResult r = SolveCase(o, CavParameters{}, 50);
  ASSERT_TRUE(r.Converged());
  ASSERT_GE(r.stages.size(), 2u);  // 25 -> 50
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  int exits = 0;
  for (size_t at = 0; (at = text.str().find("EXIT:", at)) != std::string::npos; ++at) ++exits;
  EXPECT_EQ(exits, static_cast<int>(r.stages.size())) << text.str().substr(0, 2000);
  EXPECT_EQ(text.str().rfind("an earlier line", 0), 0u);  // appended to, not replaced
  EXPECT_FALSE(std::filesystem::exists(log + ".call"));
  std::filesystem::remove(log);
}

// The nominal M = 100 answer has the features the thesis reports.
TEST(NominalSolution, HasTheThesisFeatures) {
  const CavParameters p;
  const CaseResult r = SolveCase(CaseSolver::Options{}, p, 100);
  ExpectFeasible(p, r);
  const LglTrajectory& t = *r.trajectory;
  const Eigen::VectorXd times = t.Times();
  const int m = t.NumNodes();
  const double tf = t.FinalTime();
  EXPECT_GT(tf, 600.0);
  EXPECT_LT(tf, 700.0);
  // alpha near alpha-hat for most of the flight, its peak near the end.
  const double alpha_hat = p.model.AlphaHat();
  double near_time = 0.0, peak = 0.0, t_peak = 0.0;
  for (int k = 0; k + 1 < m; ++k) {
    const double a = t.Node(k)(kAlpha);
    if (std::abs(a - alpha_hat) < 1.0 * kDeg) near_time += times(k + 1) - times(k);
    if (a > peak) {
      peak = a;
      t_peak = times(k);
    }
  }
  EXPECT_GT(near_time / tf, 0.8);
  EXPECT_GT(t_peak / tf, 0.9);
  EXPECT_GT(peak, alpha_hat + 2 * kDeg);
  // A long bank near -90 deg (modulo full turns) and a terminal bank near -180.
  double banked = 0.0;
  for (int k = 0; k + 1 < m; ++k)
    if (std::abs(Wrap180(t.Node(k)(kSigma) / kDeg) + 90.0) < 20.0) banked += times(k + 1) - times(k);
  EXPECT_GT(banked, 150.0);
  EXPECT_LT(std::abs(Wrap180(t.Node(m - 1)(kSigma) / kDeg + 180.0)), 10.0);
  // q_min active at the local altitude maxima of the glide.
  int maxima = 0;
  for (int k = 1; k + 1 < m; ++k) {
    const double h0 = t.Node(k - 1).head<3>().norm(), h1 = t.Node(k).head<3>().norm(),
                 h2 = t.Node(k + 1).head<3>().norm();
    if (h1 > h0 && h1 >= h2 && times(k) < 0.95 * tf) {
      State<double> s;
      for (int i = 0; i < kStateDim; ++i) s[i] = t.Node(k)(i);
      const double q = EvaluateFlightPoint(s, p.model).q;
      EXPECT_LT(q, 1.05 * p.q_min) << "altitude maximum at t = " << times(k);
      ++maxima;
    }
  }
  EXPECT_GE(maxima, 1);
  // The optimum itself, pinned on both sides. J = 0.00449762 on two machines
  // (docs/results.md from another one prints the same 6 digits); Ipopt's
  // tol = 1e-8 bounds the optimality error far below that. The nearest other
  // local optimum known is J = 0.0045197 (+0.49 %), another branch +10 %
  // (spec §11). A band of 2e-5 relative admits solver and rounding noise and
  // rejects any other optimum, or a cost formula off by 0.002 %.
  EXPECT_NEAR(r.metrics.cost_J, 0.00449762, 2e-5 * 0.00449762);
  EXPECT_NEAR(tf, 668.82, 1.0);
  EXPECT_NEAR(r.metrics.heat_load_mj_m2, 2304.5, 1.0);
  EXPECT_LE(r.summary.dual_infeasibility, 1e-8);  // converged to the tol asked for
  EXPECT_NEAR(r.metrics.cost_J, SpecCost(p, t), 1e-9 * r.metrics.cost_J);
  // The thesis's global segment does not satisfy the continuous optimality
  // conditions to the certificate's 0.01 (its end-point costates are off:
  // Garg et al. 2010), and the certificate says so (issue 33: no test
  // expected one to fail). Measured: H spread 0.03 at M = 100.
  ASSERT_TRUE(r.certificate);
  EXPECT_FALSE(r.certificate->passed) << r.certificate->Report();
  EXPECT_EQ(r.certificate->verdict.rfind("fail: ", 0), 0u) << r.certificate->verdict;
  EXPECT_GT(std::max(r.certificate->hamiltonian_spread, r.certificate->MaxTransversality()),
            r.certificate->options.max_hamiltonian_spread);
}

// A heat-limited case at M = 100 (thesis §5.4): Q_max = 2000 MJ/m^2 binds
// (the free optimum loads 2304.5), so the answer sits on the limit and costs
// more than the free one; every bound and boundary value holds.
TEST(HeatLimitedSolution, SitsOnItsHeatLoadLimitAndMeetsEveryConstraint) {
  CavParameters p;
  p.heat_load_max = 2000e6;
  const CaseResult r = SolveCase(CaseSolver::Options{}, p, 100);
  ExpectFeasible(p, r);
  EXPECT_NEAR(r.metrics.heat_load_mj_m2, 2000.0, 1e-6 * 2000.0);
  EXPECT_GT(r.metrics.cost_J, 0.00449762);  // a tighter limit cannot make J better
  // Cold, this finds J = 0.0045717 (tf 622 s); the thesis study, seeded
  // from a neighbour, lands on 0.0046574 (tf 847 s; docs/results.md).
  EXPECT_LT(r.metrics.cost_J, 1.1 * 0.00449762);
  EXPECT_LE(r.summary.dual_infeasibility, 1e-6);
  EXPECT_NEAR(r.metrics.cost_J, SpecCost(p, *r.trajectory), 1e-9 * r.metrics.cost_J);
}

TEST(Verification, TerminalErrorsFallAsNodesGrow) {
  const CavParameters p;
  CaseSolver::Options o;
  o.verify = true;
  const CaseResult r50 = SolveCase(o, p, 50);
  const CaseResult r100 = SolveCase(o, p, 100);
  ASSERT_TRUE(r50.Converged() && r100.Converged());
  ASSERT_TRUE(r50.verification && r100.verification);
  EXPECT_TRUE(r50.verification->impacted);
  EXPECT_TRUE(r100.verification->impacted);
  EXPECT_LT(r100.verification->e_pos_m, r50.verification->e_pos_m);
  // Seen: 10.7 m and 1.03 m/s at M = 100 (23 km and 100 m/s at M = 50); the
  // bounds leave room for another machine's rounding, not for a regression.
  EXPECT_LT(r100.verification->e_pos_m, 20.0);
  EXPECT_LT(r100.verification->e_speed_mps, 5.0);
  EXPECT_NEAR(r100.verification->impact_time_s, r100.metrics.tf_s, 5.0);
}

TEST(Continuation, SeedsAnotherNodeCountAndAnotherParameter) {
  const CavParameters p;
  const CaseResult base = SolveCase(CaseSolver::Options{}, p, 50);
  ASSERT_TRUE(base.Converged());
  const CaseSeed seed = base.AsSeed(p);

  // Same case on 60 nodes: interpolated primal and duals.
  const CaseResult more = SolveCase(CaseSolver::Options{}, p, 60, &seed);
  ExpectFeasible(p, more);
  EXPECT_EQ(more.seed_source, "seed(M=50)");
  EXPECT_EQ(more.stages.size(), 1u);
  EXPECT_LT(more.summary.iterations, base.TotalIterations());

  // A neighbouring case: q_min doubled.
  CavParameters q = p;
  q.q_min = 23940.0;
  const CaseResult warm = SolveCase(CaseSolver::Options{}, q, 50, &seed);
  ExpectFeasible(q, warm);
  EXPECT_GT(warm.metrics.cost_J, base.metrics.cost_J);  // a tighter constraint costs
}

// Spec §11: the problem is symmetric under (z, vz, sigma) -> (-z, -vz, -sigma);
// the positive branch is the exact mirror of the default negative one.
TEST(Branch, PositiveBranchIsTheMirrorImage) {
  CavParameters neg, pos;
  pos.branch = BankBranch::kPositive;
  const CaseResult a = SolveCase(CaseSolver::Options{}, neg, 25);
  const CaseResult b = SolveCase(CaseSolver::Options{}, pos, 25);
  ExpectFeasible(neg, a);
  ExpectFeasible(pos, b);
  EXPECT_NEAR(a.metrics.cost_J, b.metrics.cost_J, 1e-6 * a.metrics.cost_J);
  const int last = a.trajectory->NumNodes() - 1;
  EXPECT_LT(a.trajectory->Node(last)(kSigma), 0.0);
  EXPECT_GT(b.trajectory->Node(last)(kSigma), 0.0);
  for (int k = 0; k <= last; k += 6) {
    EXPECT_NEAR(a.trajectory->Node(k)(kZ), -b.trajectory->Node(k)(kZ), 1.0) << "node " << k;
    EXPECT_NEAR(a.trajectory->Node(k)(kSigma), -b.trajectory->Node(k)(kSigma), 1e-4);
  }
}

// At M = 100 the positive branch reaches the mirror of the nominal optimum:
// the same J as the pinned negative one, banking the other way.
TEST(Branch, PositiveBranchAtM100ReachesTheMirroredNominalOptimum) {
  CavParameters pos;
  pos.branch = BankBranch::kPositive;
  const CaseResult r = SolveCase(CaseSolver::Options{}, pos, 100);
  ExpectFeasible(pos, r);
  EXPECT_NEAR(r.metrics.cost_J, 0.00449762, 2e-5 * 0.00449762);
  const LglTrajectory& t = *r.trajectory;
  EXPECT_GT(t.Node(t.NumNodes() - 1)(kSigma), 0.0);
  double z_min = 0.0, z_max = 0.0;
  for (int k = 0; k < t.NumNodes(); ++k) {
    z_min = std::min(z_min, t.Node(k)(kZ));
    z_max = std::max(z_max, t.Node(k)(kZ));
  }
  EXPECT_LT(z_min, -100e3);  // south of the equator all the way: the nominal's mirror
  EXPECT_LE(z_max, 1.0);
}

// (L/D)max = 2.2 by the spec §10 rule at M = 100: C_L* (so alpha-hat) kept,
// C_D0 and K rescaled; a vehicle of lower L/D needs more control, J rises.
TEST(LdMax, LowerLiftToDragAtM100KeepsAlphaHatAndCostsMore) {
  CavParameters p;
  p.SetLdMax(2.2);
  EXPECT_NEAR(p.model.LdMax(), 2.2, 1e-12);
  EXPECT_NEAR(p.model.ClStar(), std::sqrt(0.043), 1e-12);
  const CaseResult r = SolveCase(CaseSolver::Options{}, p, 100);
  ExpectFeasible(p, r);
  EXPECT_GT(r.metrics.cost_J, 0.00449762);
  EXPECT_NEAR(r.metrics.cost_J, SpecCost(p, *r.trajectory), 1e-9 * r.metrics.cost_J);
}

// A stored solution adopted for the same case is what the solve returned:
// the same trajectory, metrics and objective to the bit, with no iterations.
TEST(AdoptSolution, RebuildsTheSolvedCaseWithoutSolving) {
  const CavParameters p;
  const CaseResult solved = SolveCase(CaseSolver::Options{}, p, 25);
  ASSERT_TRUE(solved.Converged() && solved.trajectory);
  const CaseResult a = AdoptSolution(p, Mesh::Single(24), solved.AsSeed(p).point, "plan of job 7");
  ASSERT_TRUE(a.Converged());
  ASSERT_TRUE(a.trajectory);
  EXPECT_EQ(a.TotalIterations(), 0);
  EXPECT_EQ(a.seed_source, "plan of job 7");
  // Ipopt reports the objective of its internal iterate, which it then moves
  // back inside the original bounds (bound_relax_factor 1e-8): equal to that.
  EXPECT_NEAR(a.summary.objective, solved.summary.objective,
              1e-8 * std::abs(solved.summary.objective));
  EXPECT_EQ(a.summary.max_violation, solved.summary.max_violation);
  EXPECT_EQ(a.metrics.cost_J, solved.metrics.cost_J);
  EXPECT_EQ(a.metrics.tf_s, solved.metrics.tf_s);
  EXPECT_EQ(a.metrics.heat_load_mj_m2, solved.metrics.heat_load_mj_m2);
  EXPECT_EQ(a.summary.lambda, solved.summary.lambda);
  for (int k = 0; k < 25; ++k) EXPECT_EQ(a.trajectory->Node(k), solved.trajectory->Node(k)) << k;
  // A point of the wrong grid is refused, not adopted.
  const CaseResult wrong = AdoptSolution(p, Mesh::Single(29), solved.AsSeed(p).point, "x");
  EXPECT_EQ(wrong.summary.status, SolveStatus::kInvalidInput);
  EXPECT_FALSE(wrong.trajectory);
}

TEST(SolveCase, InvalidInputIsReportedNotThrown) {
  CavParameters p;
  p.k1 = -1;
  const CaseResult r = SolveCase(CaseSolver::Options{}, p, 25);
  EXPECT_EQ(r.summary.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.summary.message.find("k1"), std::string::npos);
  EXPECT_FALSE(r.Converged());
  const CaseResult r2 = SolveCase(CaseSolver::Options{}, CavParameters{}, 2);
  EXPECT_EQ(r2.summary.status, SolveStatus::kInvalidInput);
}

}  // namespace
}  // namespace cavopt
