#include "core/ipopt_solver.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stop_token>
#include <thread>
#include <utility>

#include "tests/core/hs71.hpp"

namespace cavopt {
namespace {

using testing::Hs71;
using testing::Hs71Start;

TEST(IpoptSolver, SolvesHs71AndReportsIt) {
  Hs71 nlp;
  const StartPoint s = Hs71Start();
  IpoptSolver::Summary sum;
  IpoptSolver::Solve(IpoptSolver::Options{}, nlp, s, &sum);
  ASSERT_TRUE(sum.Converged()) << sum.Report();
  EXPECT_NEAR(sum.objective, 17.0140173, 1e-6);
  EXPECT_LT(sum.max_violation, 1e-6);  // constr_viol_tol
  EXPECT_GT(sum.iterations, 0);
  EXPECT_NE(sum.Report().find("converged"), std::string::npos);

  // A warm start from the solution with its multipliers takes fewer iterations.
  StartPoint warm{sum.x, sum.lambda, sum.z_lo, sum.z_up};
  IpoptSolver::Summary again;
  IpoptSolver::Solve(IpoptSolver::Options{}, nlp, warm, &again);
  ASSERT_TRUE(again.Converged());
  EXPECT_LT(again.iterations, sum.iterations);

  // The limited-memory Hessian stays available.
  IpoptSolver::Options lbfgs;
  lbfgs.exact_hessian = false;
  IpoptSolver::Summary lm;
  IpoptSolver::Solve(lbfgs, nlp, s, &lm);
  EXPECT_TRUE(lm.Converged());
  EXPECT_NEAR(lm.objective, 17.0140173, 1e-5);
}

// HS71 that runs `hook` at every Hessian evaluation (once per iteration):
// to slow iterations down or to act in the middle of a solve.
class HookedHs71 final : public Nlp {
 public:
  explicit HookedHs71(std::function<void()> hook) : hook_(std::move(hook)) {}
  int NumVariables() const override { return nlp_.NumVariables(); }
  int NumConstraints() const override { return nlp_.NumConstraints(); }
  void Bounds(Eigen::VectorXd* xl, Eigen::VectorXd* xu, Eigen::VectorXd* gl,
              Eigen::VectorXd* gu) const override {
    nlp_.Bounds(xl, xu, gl, gu);
  }
  double Cost(const Eigen::VectorXd& x) const override { return nlp_.Cost(x); }
  void CostGradient(const Eigen::VectorXd& x, Eigen::VectorXd* g) const override {
    nlp_.CostGradient(x, g);
  }
  void Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) const override {
    nlp_.Constraints(x, g);
  }
  const SparsityPattern& JacobianPattern() const override { return nlp_.JacobianPattern(); }
  void JacobianValues(const Eigen::VectorXd& x, double* v) const override {
    nlp_.JacobianValues(x, v);
  }
  const SparsityPattern& HessianPattern() const override { return nlp_.HessianPattern(); }
  void HessianValues(const Eigen::VectorXd& x, double s, const Eigen::VectorXd& l,
                     double* v) const override {
    hook_();
    nlp_.HessianValues(x, s, l, v);
  }

 private:
  Hs71 nlp_;
  std::function<void()> hook_;
};

TEST(IpoptSolver, WallClockBudgetStopsTheSolveInTime) {
  // 20 ms per iteration: long enough to see the budget act.
  HookedHs71 nlp([] { std::this_thread::sleep_for(std::chrono::milliseconds(20)); });
  const StartPoint s = Hs71Start();
  IpoptSolver::Summary full;
  IpoptSolver::Solve(IpoptSolver::Options{}, nlp, s, &full);
  ASSERT_TRUE(full.Converged());
  ASSERT_GT(full.iterations, 4);  // > 80 ms of Hessians: longer than the budget below

  IpoptSolver::Options o;
  o.max_wall_seconds = 0.07;
  IpoptSolver::Summary cut;
  IpoptSolver::Solve(o, nlp, s, &cut);
  EXPECT_EQ(cut.status, SolveStatus::kMaxTime) << cut.Report();
  EXPECT_FALSE(cut.Converged());
  EXPECT_LT(cut.iterations, full.iterations);
  EXPECT_GE(cut.iterations, 1);
  // Not asserted: that the budget is never overrun. The solver does not
  // promise it (one iteration can run past its forecast; DeadlineRunner is
  // what keeps a deadline), and a loaded machine would make it flaky.
  EXPECT_EQ(cut.x.size(), 4);  // the last iterate is still reported
}

// A stop requested during the third iteration ends the solve after it, as
// abandoned; a stop requested before the solve ends it at once.
TEST(IpoptSolver, StopRequestEndsTheSolveAfterTheIterationInProgress) {
  std::stop_source source;
  int hessians = 0;
  HookedHs71 nlp([&] {
    if (++hessians == 3) source.request_stop();
  });
  const StartPoint s = Hs71Start();
  IpoptSolver::Options o;
  o.stop = source.get_token();
  IpoptSolver::Summary sum;
  IpoptSolver::Solve(o, nlp, s, &sum);
  EXPECT_EQ(sum.status, SolveStatus::kAbandoned) << sum.Report();
  EXPECT_EQ(sum.iterations, 3);
  EXPECT_EQ(hessians, 3);
  EXPECT_EQ(sum.x.size(), 4);  // the last iterate is still reported

  IpoptSolver::Summary none;
  IpoptSolver::Solve(o, nlp, s, &none);  // the stop is still requested
  EXPECT_EQ(none.status, SolveStatus::kAbandoned);
  EXPECT_EQ(none.iterations, 0);
}

TEST(IpoptSolver, BadInputIsAStatusNotAnException) {
  Hs71 nlp;
  IpoptSolver::Summary sum;
  StartPoint wrong;
  wrong.x = Eigen::VectorXd::Ones(3);
  IpoptSolver::Solve(IpoptSolver::Options{}, nlp, wrong, &sum);
  EXPECT_EQ(sum.status, SolveStatus::kInvalidInput);

  IpoptSolver::Options o;
  o.mu_strategy = "sideways";
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("mu_strategy"), std::string::npos);
  const StartPoint s = Hs71Start();
  IpoptSolver::Solve(o, nlp, s, &sum);
  EXPECT_EQ(sum.status, SolveStatus::kInvalidInput);

  IpoptSolver::Options no_shift;
  no_shift.max_hessian_perturbation = 0.0;
  EXPECT_FALSE(no_shift.IsValid(&why));
  EXPECT_EQ(why.rfind("max_hessian_perturbation", 0), 0u);

  IpoptSolver::Options few;
  few.max_iterations = 2;
  IpoptSolver::Solve(few, nlp, s, &sum);
  EXPECT_EQ(sum.status, SolveStatus::kMaxIterations);
  EXPECT_EQ(sum.ipopt_status, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(sum.message, sum.ipopt_status);
  EXPECT_FALSE(sum.Converged());
  EXPECT_TRUE(sum.IsSolutionUsable());  // an iterate to look at, not an optimum
}

// HS71 with its product constraint raised to x1 x2 x3 x4 >= 700: on the
// sphere sum x^2 = 40 the product is at most 100 (AM-GM), so no point is feasible.
class InfeasibleHs71 final : public Hs71 {
 public:
  void Bounds(Eigen::VectorXd* xl, Eigen::VectorXd* xu, Eigen::VectorXd* gl,
              Eigen::VectorXd* gu) const override {
    Hs71::Bounds(xl, xu, gl, gu);
    (*gl)(0) = 700.0;
  }
};

// Ipopt's outcomes map to our statuses, with Ipopt's name kept beside ours.
TEST(IpoptSolver, IpoptOutcomesMapToStatusesWithTheirNames) {
  IpoptSolver::Summary sum;
  IpoptSolver::Solve(IpoptSolver::Options{}, InfeasibleHs71(), Hs71Start(), &sum);
  EXPECT_EQ(sum.status, SolveStatus::kInfeasible) << sum.Report();
  EXPECT_EQ(sum.ipopt_status, "Infeasible_Problem_Detected");
  EXPECT_FALSE(sum.Converged());
  EXPECT_GT(sum.max_violation, 1.0);  // the constraint it cannot meet

  IpoptSolver::Solve(IpoptSolver::Options{}, Hs71(), Hs71Start(), &sum);
  EXPECT_EQ(sum.status, SolveStatus::kConverged);
  EXPECT_EQ(sum.ipopt_status, "Solve_Succeeded");
  EXPECT_STREQ(ToString(SolveStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(ToString(SolveStatus::kMaxIterations), "max_iterations");
}

// Extra options reach Ipopt by type (integer, number, text); an unknown one
// is refused as input, before anything is solved, and named.
TEST(IpoptSolver, ExtraOptionsAreParsedByTypeAndUnknownOnesNamed) {
  IpoptSolver::Options o;
  o.extra = {{"max_iter", "3"}, {"tol", "1e-3"}, {"mu_strategy", "monotone"}};
  IpoptSolver::Summary sum;
  IpoptSolver::Solve(o, Hs71(), Hs71Start(), &sum);
  EXPECT_LE(sum.iterations, 3);  // the integer arrived as max_iter
  EXPECT_NE(sum.status, SolveStatus::kInvalidInput) << sum.message;  // and 1e-3 as tol
  // A number that is not an integer reaches Ipopt as a number: loose
  // tolerances end the solve in fewer iterations than the default ones.
  // (A CPU budget of 1 ns did not always stop HS71: the clock's resolution.)
  IpoptSolver::Summary strict;
  IpoptSolver::Solve(IpoptSolver::Options{}, Hs71(), Hs71Start(), &strict);
  o.extra = {{"tol", "0.5"}, {"dual_inf_tol", "1e6"}, {"constr_viol_tol", "0.5"},
             {"compl_inf_tol", "1e6"}};
  IpoptSolver::Solve(o, Hs71(), Hs71Start(), &sum);
  EXPECT_EQ(sum.status, SolveStatus::kConverged) << sum.message;
  EXPECT_LT(sum.iterations, strict.iterations);
  o.extra = {{"no_such_ipopt_option", "1"}};
  IpoptSolver::Solve(o, Hs71(), Hs71Start(), &sum);
  EXPECT_EQ(sum.status, SolveStatus::kInvalidInput);
  EXPECT_EQ(sum.iterations, 0);
  EXPECT_TRUE(sum.ipopt_status.empty());  // Ipopt did not run
  EXPECT_NE(sum.message.find("no_such_ipopt_option"), std::string::npos) << sum.message;
}

// An ipopt.opt where the solve runs is not read: the options are the
// solve's own (max_iter 1 in the file would stop HS71 unconverged).
TEST(IpoptSolver, AnOptionsFileInTheWorkingDirectoryIsNotRead) {
  const std::filesystem::path here = std::filesystem::current_path();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("cavopt_ipopt_opt_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "ipopt.opt") << "max_iter 1\n";
  std::filesystem::current_path(dir);
  IpoptSolver::Summary sum;
  IpoptSolver::Solve(IpoptSolver::Options{}, Hs71(), Hs71Start(), &sum);
  std::filesystem::current_path(here);
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(sum.Converged()) << sum.Report();
  EXPECT_GT(sum.iterations, 1);
}

// HS71 with two threads: the same bits as with one (it has no threaded
// parts; the call must not change anything by having them), and threads
// out of range named.
TEST(IpoptSolver, ThreadsChangeNoResultAndAreChecked) {
  Hs71 nlp;
  IpoptSolver::Options o;
  IpoptSolver::Summary one, two;
  IpoptSolver::Solve(o, nlp, Hs71Start(), &one);
  o.threads = 2;
  IpoptSolver::Solve(o, nlp, Hs71Start(), &two);
  ASSERT_EQ(one.status, SolveStatus::kConverged);
  EXPECT_EQ(one.iterations, two.iterations);
  EXPECT_TRUE((one.x.array() == two.x.array()).all());
  o.threads = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("threads"), std::string::npos) << why;
}

// A process's share of the CPUs: at least 1, at most 4, smaller for more
// processes.
TEST(IpoptSolver, SolveThreadsAreTheCpusSharedAmongTheProcesses) {
  const int alone = SolveThreadsFor(1), pair = SolveThreadsFor(2);
  EXPECT_GE(alone, 1);
  EXPECT_LE(alone, 4);
  EXPECT_LE(pair, alone);
  EXPECT_GE(pair, 1);
  EXPECT_EQ(SolveThreadsFor(100000), 1);
  EXPECT_EQ(SolveThreadsFor(0), alone);  // no processes named: as one
}

}  // namespace
}  // namespace cavopt
