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
