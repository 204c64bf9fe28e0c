// Our factorization (kkt/) as Ipopt's linear solver: Debian's loader
// behaviour it relies on, and the same optimum as MUMPS.
#include "core/kkt_linear_solver.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "core/ipopt_solver.hpp"
#include "kkt/hsl_ma57_interface.hpp"
#include "tests/core/hs71.hpp"

namespace cavopt {
namespace {

// Fails if Debian's Ipopt changes what this route relies on: after
// LSL_setMA57 the loader reports MA57 available without any library file,
// and `linear_solver ma57` then calls our functions (counted by the context).
TEST(KktLinearSolver, DebianLoaderTakesOurMa57) {
  RegisterKktWithIpopt();
  ASSERT_TRUE(IpoptHasMa57());
  testing::Hs71 nlp;
  IpoptSolver::Options o;
  o.linear_solver = kKktLinearSolver;
  IpoptSolver::Summary sum;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &sum);
  ASSERT_TRUE(sum.Converged()) << sum.Report();
  EXPECT_EQ(sum.linear_solver, "cavopt");
  EXPECT_GE(sum.analyses, 1);
  EXPECT_GE(sum.factorizations, sum.iterations);  // at least one per iteration
  EXPECT_GE(sum.linear_solves, sum.factorizations);
  // MUMPS is not counted (and not ours).
  IpoptSolver::Summary mumps;
  IpoptSolver::Solve(IpoptSolver::Options{}, nlp, testing::Hs71Start(), &mumps);
  EXPECT_EQ(mumps.linear_solver, "mumps");
  EXPECT_EQ(mumps.factorizations, 0);
}

TEST(KktLinearSolver, Hs71SameOptimumAsMumps) {
  testing::Hs71 nlp;
  IpoptSolver::Options ours;
  ours.linear_solver = kKktLinearSolver;
  IpoptSolver::Summary a, b;
  IpoptSolver::Solve(ours, nlp, testing::Hs71Start(), &a);
  IpoptSolver::Solve(IpoptSolver::Options{}, nlp, testing::Hs71Start(), &b);
  ASSERT_TRUE(a.Converged()) << a.Report();
  ASSERT_TRUE(b.Converged()) << b.Report();
  EXPECT_NEAR(a.objective, b.objective, 1e-8 * std::abs(b.objective));
  EXPECT_NEAR(a.objective, 17.0140173, 1e-6);
  EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(KktLinearSolver, ThreadsHaveTheirOwnContext) {
  testing::Hs71 nlp;
  IpoptSolver::Options o;
  o.linear_solver = kKktLinearSolver;
  IpoptSolver::Summary s1, s2;
  std::thread t1([&] { IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &s1); });
  std::thread t2([&] { IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &s2); });
  t1.join();
  t2.join();
  ASSERT_TRUE(s1.Converged());
  ASSERT_TRUE(s2.Converged());
  EXPECT_EQ(s1.objective, s2.objective);  // deterministic, whatever the other thread does
  EXPECT_EQ(s1.factorizations, s2.factorizations);
  EXPECT_EQ(kkt::Ma57Context::Current(), nullptr);  // nothing left installed
}

// Issue 32 item 3: a factorization of ours that fails (planted: the third
// one reports non-finite values) makes the call solve again with MUMPS from
// the same start, and the summary says so; without the fallback the same
// failure ends the call.
TEST(KktLinearSolver, AFailedFactorizationFallsBackToMumpsAndSaysSo) {
  testing::Hs71 nlp;
  IpoptSolver::Options o;
  o.linear_solver = kKktLinearSolver;
  o.kkt_planted_failure = 3;
  IpoptSolver::Summary s;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &s);
  ASSERT_TRUE(s.Converged()) << s.Report();
  EXPECT_NEAR(s.objective, 17.0140173, 1e-6);
  EXPECT_EQ(s.linear_solver, "mumps");
  EXPECT_EQ(s.fallback_reason.rfind("cavopt: ", 0), 0u) << s.fallback_reason;
  EXPECT_NE(s.fallback_reason.find("factorization failure"), std::string::npos) << s.fallback_reason;
  EXPECT_EQ(s.factorizations, 2);  // ours, before the planted failure
  EXPECT_GE(s.failed_factorizations, 1);
  EXPECT_NE(s.Report().find("Fallback to MUMPS"), std::string::npos);

  o.fallback_to_mumps = false;
  IpoptSolver::Summary none;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &none);
  EXPECT_FALSE(none.Converged()) << none.Report();
  EXPECT_EQ(none.linear_solver, "cavopt");
  EXPECT_TRUE(none.fallback_reason.empty());

  // A call a budget ends (here 2 iterations) is not solved again, failure or not.
  o.fallback_to_mumps = true;
  o.max_iterations = 2;
  IpoptSolver::Summary budget;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &budget);
  EXPECT_FALSE(budget.Converged());
  EXPECT_EQ(budget.status, SolveStatus::kMaxIterations);
  EXPECT_GE(budget.failed_factorizations, 1);  // its second iteration's factorization failed
  EXPECT_TRUE(budget.fallback_reason.empty()) << budget.Report();
  o.max_iterations = IpoptSolver::Options{}.max_iterations;

  // An unplanted solve of ours takes no fallback.
  o.fallback_to_mumps = true;
  o.kkt_planted_failure = 0;
  IpoptSolver::Summary clean;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &clean);
  ASSERT_TRUE(clean.Converged());
  EXPECT_EQ(clean.linear_solver, "cavopt");
  EXPECT_TRUE(clean.fallback_reason.empty());
}

// Issue 32 item 4: the watchdog ends a call at its bound with its own
// status and reason; a bound the solve does not reach changes nothing.
TEST(KktLinearSolver, TheWatchdogEndsACallAtItsBound) {
  testing::Hs71 nlp;
  IpoptSolver::Options o;
  IpoptSolver::Summary free_run;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &free_run);
  ASSERT_TRUE(free_run.Converged());
  ASSERT_GT(free_run.iterations, 3);
  o.watchdog_iterations = 3;
  IpoptSolver::Summary cut;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &cut);
  EXPECT_EQ(cut.status, SolveStatus::kWatchdog) << cut.Report();
  EXPECT_EQ(cut.iterations, 3);
  EXPECT_EQ(cut.watchdog_reason, "watchdog: 3 iterations passed");
  EXPECT_STREQ(ToString(cut.status), "watchdog");
  o.watchdog_iterations = free_run.iterations + 1;
  IpoptSolver::Summary loose;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &loose);
  ASSERT_TRUE(loose.Converged());
  EXPECT_EQ(loose.iterations, free_run.iterations);
  EXPECT_TRUE(loose.watchdog_reason.empty());
  // A plain iteration limit below the watchdog is an iteration limit.
  o.max_iterations = 2;
  o.watchdog_iterations = 3;
  IpoptSolver::Summary limit;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &limit);
  EXPECT_EQ(limit.status, SolveStatus::kMaxIterations);
}

// Calls that share an analysis cache analyze a pattern once (a case's rungs
// and passes, a flight's re-solves); the answer is the same to the bit.
TEST(KktLinearSolver, CallsSharingACacheAnalyzeOnceAndAgreeToTheBit) {
  testing::Hs71 nlp;
  IpoptSolver::Options o;
  o.linear_solver = kKktLinearSolver;
  IpoptSolver::Summary alone, first, second;
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &alone);
  o.kkt_analysis_cache = std::make_shared<kkt::AnalysisCache>();
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &first);
  IpoptSolver::Solve(o, nlp, testing::Hs71Start(), &second);
  ASSERT_TRUE(alone.Converged() && first.Converged() && second.Converged());
  EXPECT_EQ(alone.reused_analyses, 0);
  EXPECT_EQ(first.reused_analyses, 0);
  EXPECT_GE(second.reused_analyses, 1);
  EXPECT_EQ(o.kkt_analysis_cache->Size(), 1);
  EXPECT_EQ(second.x, alone.x);
  EXPECT_EQ(second.iterations, alone.iterations);
}

TEST(KktLinearSolver, UnknownSolversAreRejectedBeforeIpopt) {
  IpoptSolver::Options o;
  std::string why;
  for (const char* name : {"ma27", "ma57", "pardiso", "Mumps"}) {
    o.linear_solver = name;
    EXPECT_FALSE(o.IsValid(&why)) << name;
    EXPECT_NE(why.find("linear_solver"), std::string::npos);
  }
  o.linear_solver = "cavopt";
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.kkt.pivot_threshold = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("kkt.pivot_threshold"), std::string::npos);
  testing::Hs71 nlp;
  IpoptSolver::Options bad;
  bad.linear_solver = "ma27";
  IpoptSolver::Summary sum;
  IpoptSolver::Solve(bad, nlp, testing::Hs71Start(), &sum);
  EXPECT_EQ(sum.status, SolveStatus::kInvalidInput);
}

}  // namespace
}  // namespace cavopt
