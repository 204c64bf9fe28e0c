#include "core/guidance_simulation.hpp"

#include <gtest/gtest.h>

#include "core/cav_transcription.hpp"

namespace cavopt {
namespace {

// The acceptance case of the guidance issue, at the spec's settings (M = 50,
// 10 s cycle, h = 1 s): the unperturbed closed loop lands on the target.
TEST(GuidanceSimulation, UnperturbedClosedLoopLandsOnTarget) {
  GuidanceSimulation::Options o;
  o.solver.ipopt.tolerance = 1e-6;
  const GuidanceResult g = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(g.initial_converged);
  ASSERT_TRUE(g.impacted);
  // Measured 5.3 m and 0.28 m/s (the thesis's window is 500 m/s).
  EXPECT_LT(g.e_pos_m, 20.0);
  EXPECT_LT(g.e_speed_mps, 2.0);
  EXPECT_GT(g.cycles.size(), 50u);
  // Re-solving lasted until less than a cycle of the plan was left.
  EXPECT_EQ(g.ConvergedCycles(), static_cast<int>(g.cycles.size()));
  EXPECT_LT(g.predicted_tf_s - g.t_closed_loop_s, 2 * o.cycle_s);
  EXPECT_NEAR(g.t_closed_loop_s + g.t_open_loop_s, g.impact_time_s, 1e-9);
  EXPECT_LT(std::abs(g.dtf_s), 1.0);
  // Each re-solve started where the true vehicle was, one cycle apart.
  for (size_t i = 0; i < g.cycles.size(); ++i)
    EXPECT_NEAR(g.cycles[i].t_s, o.cycle_s * double(i + 1), 1e-9);
  // The flown record is continuous and ends at the impact.
  ASSERT_TRUE(g.flown);
  EXPECT_NEAR(g.flown->FinalTime(), g.impact_time_s, 1e-9);
  const NodeVector end = g.flown->At(g.impact_time_s);
  EXPECT_NEAR(end.head<3>().norm(), CavParameters::Nominal().model.re, 1e-3);
}

TEST(GuidanceSimulation, DispersionActsOnTheEnvironmentOnly) {
  GuidanceSimulation::Options o;
  o.cycle_s = 20.0;  // fewer re-solves: a quicker test
  o.solver.ipopt.tolerance = 1e-6;
  const GuidanceResult nominal = SimulateGuidance(o, CavParameters::Nominal());
  o.dispersion.density_scale = 1.05;
  const GuidanceResult dense = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(nominal.impacted && dense.impacted);
  // Same plan before launch (the NLP does not know the dispersion) ...
  EXPECT_EQ(nominal.initial_tf_s, dense.initial_tf_s);
  // ... a different flight, still brought near the target by the loop.
  EXPECT_GT(std::abs(nominal.impact_time_s - dense.impact_time_s) +
                (nominal.flown->At(300.0) - dense.flown->At(300.0)).head<3>().norm(),
            1.0);
  // Measured 721 m (the undispersed flight at this 20 s cycle: 103 m).
  EXPECT_LT(dense.e_pos_m, 2500.0);
  EXPECT_LT(nominal.e_pos_m, 400.0);
}

// The re-solve's seed starts exactly at the true state (node 0 is fixed
// there) and keeps the plan's end, so the first defects do not see a jump.
TEST(GuidanceSimulation, ResolveSeedStartsAtTheTrueState) {
  const CavParameters nominal = CavParameters::Nominal();
  const CaseResult plan = SolveCase(CaseSolver::Options{}, nominal, 25);
  ASSERT_TRUE(plan.Converged() && plan.trajectory);
  const double t = 100.0;
  const NodeVector predicted = plan.trajectory->At(t);
  State<double> truth{};
  for (int i = 0; i < kStateDim; ++i) truth[i] = predicted(i);
  truth[kX] += 300.0;  // a dispersed vehicle: 300 m off, 2 m/s fast
  truth[kVy] += 2.0;
  const CavParameters next = ResolveParameters(nominal, truth, 0.0);
  const StartPoint seed = ResolveStart(next, Mesh::Single(24), *plan.trajectory, t, StartPoint{});
  const CavTranscription to(next, 24);
  const LglTrajectory s = to.Decode(seed.x);
  for (int i = 0; i < kStateDim; ++i)
    EXPECT_NEAR(s.Node(0)(i), truth[i], 1e-6 * (1 + std::abs(truth[i])));
  const NodeVector end = plan.trajectory->Node(plan.trajectory->NumNodes() - 1);
  for (int i = 0; i < kStateDim; ++i)
    EXPECT_NEAR(s.Node(24)(i), end(i), 1e-6 * (1 + std::abs(end(i))));
  EXPECT_NEAR(s.FinalTime(), plan.trajectory->FinalTime() - t, 1e-9);
  // The first nodes' defects are those of the undisturbed seed: the 2 m/s is
  // spread over the remaining flight. Put between node 0 and node 1 it would
  // add |D_00| * 2 m/s / v_c = 150 * 2.5e-4 = 0.04 to the node-0 defect.
  State<double> on_plan{};
  for (int i = 0; i < kStateDim; ++i) on_plan[i] = predicted(i);
  const CavParameters same = ResolveParameters(nominal, on_plan, 0.0);
  const CavTranscription to_same(same, 24);
  Eigen::VectorXd g(to.NumConstraints()), g_same(to.NumConstraints());
  to.Constraints(seed.x, &g);
  to_same.Constraints(ResolveStart(same, Mesh::Single(24), *plan.trajectory, t, StartPoint{}).x, &g_same);
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < kStateDim; ++i)
      EXPECT_LT(std::abs(g(to.DefectRow(0, k, i)) - g_same(to.DefectRow(0, k, i))), 1e-2)
          << k << " " << i;
}

// Re-solves that cannot succeed (one Ipopt iteration each: a budget free of
// the wall clock, so the same flight on any machine): the loop stays closed
// through resolve_retries failures in a row, then the vehicle flies the
// last plan open loop to a sane impact.
TEST(GuidanceSimulation, RetriesThenOpenLoop) {
  GuidanceSimulation::Options o;
  o.solver.ipopt.tolerance = 1e-6;
  o.resolve_max_iterations = 1;
  o.resolve_retries = 2;
  const GuidanceResult g = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(g.initial_converged);
  ASSERT_EQ(g.cycles.size(), 3u);  // the first failure and two retries
  for (const GuidanceCycle& c : g.cycles) {
    EXPECT_EQ(c.status, SolveStatus::kMaxIterations) << ToString(c.status);
    EXPECT_EQ(c.iterations, 1);
  }
  EXPECT_EQ(g.t_closed_loop_s, 0.0);  // no re-solve converged: the initial plan was flown
  ASSERT_TRUE(g.impacted);
  EXPECT_LT(g.impact_time_s, 1000.0);
  // The M = 50 plan flown open loop from launch: 22.6 km measured (the
  // single segment's interpolated controls; a closed loop lands within 20 m).
  EXPECT_LT(g.e_pos_m, 25e3);
}

// The iteration budget (issue 35) is a budget in work: where it binds is a
// function of the flight's inputs, not of the machine, so the same flight
// flown twice is the same to the bit, re-solves cut off at the budget
// included. (A budget of 6 cuts many of the re-solves here, and the flight
// misses by 254 km: this is a test of the budget, not of the guidance.)
TEST(GuidanceSimulation, AnIterationBudgetFliesTheSameFlightTwiceToTheBit) {
  GuidanceSimulation::Options o;
  o.cycle_s = 20.0;  // fewer re-solves: a quicker test
  o.solver.ipopt.tolerance = 1e-6;
  o.dispersion.density_scale = 1.05;
  o.resolve_max_iterations = 6;
  o.resolve_retries = 1000;  // every cycle re-solves, cut off or not
  const GuidanceResult a = SimulateGuidance(o, CavParameters::Nominal());
  const GuidanceResult b = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(a.impacted && b.impacted);
  ASSERT_EQ(a.cycles.size(), b.cycles.size());
  int cut = 0;
  for (size_t i = 0; i < a.cycles.size(); ++i) {
    const GuidanceCycle &x = a.cycles[i], &y = b.cycles[i];
    EXPECT_EQ(x.status, y.status) << i;
    EXPECT_EQ(x.iterations, y.iterations) << i;
    EXPECT_EQ(x.t_s, y.t_s) << i;
    EXPECT_EQ(x.predicted_tf_s, y.predicted_tf_s) << i;
    for (int k = 0; k < kStateDim; ++k) EXPECT_EQ(x.state[k], y.state[k]) << i << " " << k;
    EXPECT_LE(x.iterations, o.resolve_max_iterations) << i;
    if (x.status == SolveStatus::kMaxIterations) {
      EXPECT_EQ(x.iterations, o.resolve_max_iterations) << i;
      ++cut;
    } else {
      EXPECT_EQ(x.status, SolveStatus::kConverged) << i << ": " << ToString(x.status);
    }
  }
  EXPECT_GT(cut, 0);
  EXPECT_LT(cut, static_cast<int>(a.cycles.size()));
  EXPECT_EQ(a.e_pos_m, b.e_pos_m);
  EXPECT_EQ(a.e_speed_mps, b.e_speed_mps);
  EXPECT_EQ(a.impact_time_s, b.impact_time_s);
}

// A wall-clock budget of 20 ms: whether a re-solve makes it depends on the
// machine, so each cycle may go either way; one that does not stops at the
// budget (max_time when Ipopt stops itself, abandoned when the deadline
// passes first) and never holds the vehicle a whole cycle.
TEST(GuidanceSimulation, AWallClockBudgetStopsTheReSolvesThatOverrunIt) {
  GuidanceSimulation::Options o;
  o.solver.ipopt.tolerance = 1e-6;
  o.max_solve_seconds = 0.02;
  o.resolve_retries = 2;
  const GuidanceResult g = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(g.initial_converged);
  ASSERT_FALSE(g.cycles.empty());
  for (const GuidanceCycle& c : g.cycles) {
    EXPECT_TRUE(c.status == SolveStatus::kConverged || c.status == SolveStatus::kMaxTime ||
                c.status == SolveStatus::kAbandoned)
        << ToString(c.status);
    // An abandoned re-solve was waited for up to its deadline (the runner
    // wakes at or after it). How close to it is the benchmark's.
    if (c.status == SolveStatus::kAbandoned) {
      EXPECT_GE(c.solve_seconds, o.max_solve_seconds);
    }
    EXPECT_LT(c.solve_seconds, o.cycle_s);
  }
  ASSERT_TRUE(g.impacted);
  EXPECT_LT(g.e_pos_m, 50e3);
}

// A budget shorter than building the seed: the deadline has passed before
// Ipopt starts, so the re-solve is abandoned however fast it would have been,
// and with no retries the first abandoned re-solve ends the closed loop.
TEST(GuidanceSimulation, ReSolvePastItsDeadlineIsAbandoned) {
  GuidanceSimulation::Options o;
  o.solver.ipopt.tolerance = 1e-6;
  o.max_solve_seconds = 1e-6;
  const GuidanceResult g = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(g.initial_converged);
  ASSERT_EQ(g.cycles.size(), 1u);
  EXPECT_EQ(g.cycles[0].status, SolveStatus::kAbandoned);
  EXPECT_EQ(g.ConvergedCycles(), 0);
  EXPECT_EQ(g.t_closed_loop_s, 0.0);
  ASSERT_TRUE(g.impacted);
  EXPECT_LT(g.e_pos_m, 25e3);  // the plan flown open loop from launch: 22.6 km measured
}

// A flight given its initial plan (adopted from a stored solve of the same
// mission) flies exactly the flight that solves the plan itself.
TEST(GuidanceSimulation, GivenInitialPlanFliesTheSameFlight) {
  GuidanceSimulation::Options o;
  o.nodes = 25;
  o.cycle_s = 200.0;  // few re-solves: a quick test
  o.solver.ipopt.tolerance = 1e-6;
  o.dispersion.mass_scale = 1.01;
  const CavParameters p;
  const GuidanceResult own = SimulateGuidance(o, p);
  ASSERT_TRUE(own.initial_converged && own.impacted);
  const CaseResult plan = AdoptSolution(p, Mesh::Single(24), own.initial->AsSeed(p).point, "stored");
  const GuidanceResult given = SimulateGuidance(o, p, &plan);
  ASSERT_TRUE(given.initial_converged && given.impacted);
  EXPECT_EQ(given.initial->TotalIterations(), 0);
  EXPECT_EQ(given.initial_tf_s, own.initial_tf_s);
  ASSERT_EQ(given.cycles.size(), own.cycles.size());
  for (size_t i = 0; i < own.cycles.size(); ++i)
    EXPECT_EQ(given.cycles[i].iterations, own.cycles[i].iterations) << i;
  EXPECT_EQ(given.e_pos_m, own.e_pos_m);
  EXPECT_EQ(given.impact_time_s, own.impact_time_s);
}

// The terminal phase (issue 35). At the spec's settings the density +5 %
// flight's re-solve at 730 s, 17 s before impact, cannot reach
// gamma_f = -89.9 deg exactly (it reaches -89.87 deg: 1e-6 in sin gamma)
// and ends infeasible or at its budget, so the loop ends 27 s out (measured
// 788.7 m). With the window in the last 30 s every re-solve converges and
// the loop closes until less than a cycle is left (measured 356.8 m); before
// the terminal phase the two flights are the same to the bit.
TEST(GuidanceSimulation, TheTerminalPhaseKeepsTheLastReSolvesConverging) {
  GuidanceSimulation::Options o;
  o.solver.ipopt.tolerance = 1e-6;
  o.dispersion.density_scale = 1.05;
  o.terminal_gamma_window_rad = 0.0;  // as the thesis and schema v12 flew it
  const GuidanceResult exact = SimulateGuidance(o, CavParameters::Nominal());
  o = {};  // the default terminal phase: 0.1 deg in the last 30 s
  o.solver.ipopt.tolerance = 1e-6;
  o.dispersion.density_scale = 1.05;
  EXPECT_NEAR(o.terminal_gamma_window_rad, 0.1 * M_PI / 180, 1e-15);
  EXPECT_EQ(o.terminal_phase_s, 30.0);
  const GuidanceResult windowed = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(exact.impacted && windowed.impacted);
  EXPECT_LT(exact.ConvergedCycles(), static_cast<int>(exact.cycles.size()));
  EXPECT_EQ(windowed.ConvergedCycles(), static_cast<int>(windowed.cycles.size()));
  EXPECT_GT(windowed.t_closed_loop_s, exact.t_closed_loop_s);
  EXPECT_LT(windowed.predicted_tf_s - windowed.t_closed_loop_s, 2 * o.cycle_s);
  EXPECT_LT(windowed.e_pos_m, 0.75 * exact.e_pos_m);
  // Re-solves with more than 30 s of plan left are untouched.
  size_t same = 0;
  while (same < exact.cycles.size() && same < windowed.cycles.size() &&
         exact.cycles[same].predicted_tf_s - exact.cycles[same].t_s > o.terminal_phase_s + o.cycle_s &&
         exact.cycles[same].status == windowed.cycles[same].status &&
         exact.cycles[same].iterations == windowed.cycles[same].iterations &&
         exact.cycles[same].predicted_tf_s == windowed.cycles[same].predicted_tf_s)
    ++same;
  EXPECT_GT(same, exact.cycles.size() - 5);
}

TEST(GuidanceSimulation, OptionsCheckThemselves) {
  GuidanceSimulation::Options o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.step_s = 20.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("step_s", 0), 0u);
  o = {};
  o.dispersion.mass_scale = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.nodes = 2;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.budget_max_hessian_perturbation = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("budget_max_hessian_perturbation", 0), 0u);
  o = {};
  o.terminal_gamma_window_rad = -0.01;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("terminal_gamma_window_rad", 0), 0u);
  o = {};
  o.terminal_phase_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("terminal_phase_s", 0), 0u);
}

TEST(GuidanceResult, SolveTimeStatistics) {
  GuidanceResult g;
  for (double s : {0.3, 0.1, 0.2, 0.9}) {
    GuidanceCycle c;
    c.solve_seconds = s;
    g.cycles.push_back(c);
  }
  EXPECT_DOUBLE_EQ(g.MedianSolveSeconds(), 0.25);
  EXPECT_DOUBLE_EQ(g.MaxSolveSeconds(), 0.9);
  EXPECT_NEAR(g.RealTimeMargin(9.0), 10.0, 1e-12);
}

// A re-solve abandoned at its deadline did not keep real time, however short
// the deadline was (a lone abandoned re-solve reported a margin of 8447).
TEST(GuidanceResult, AnAbandonedReSolveMeansRealTimeWasNotKept) {
  GuidanceResult g;
  GuidanceCycle c;
  c.status = SolveStatus::kAbandoned;
  c.solve_seconds = 0.00118;  // the waited time up to a 1.2 ms deadline
  g.cycles.push_back(c);
  EXPECT_EQ(g.RealTimeMargin(10.0), 0.0);
  c.status = SolveStatus::kConverged;
  g.cycles.assign(1, c);
  EXPECT_GT(g.RealTimeMargin(10.0), 1.0);
}

}  // namespace
}  // namespace cavopt
