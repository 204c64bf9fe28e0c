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
  o.terminal_cycle_s = 0.0;  // the spec's loop: a re-solve every 10 s to the end
  o.terminal_speed_window_mps = 0.0;
  const GuidanceResult g = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(g.initial_converged);
  ASSERT_TRUE(g.impacted);
  // Measured 9.2 m and 0.59 m/s (the thesis's window is 500 m/s).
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

// The guidance studies' loop: the plan adaptive from 10 segments of 51
// nodes, each re-solve on the rest of its mesh, with our factorization.
GuidanceSimulation::Options TheStudiesLoop() {
  GuidanceSimulation::Options o;
  o.nodes = 51;
  o.solver.ipopt.tolerance = 1e-6;
  o.solver.ipopt.linear_solver = "cavopt";
  o.solver.mesh.kind = MeshOptions::Kind::kAdaptive;
  o.solver.mesh.segments = 10;
  return o;
}

// Issue 35: the initial plan on an adaptive mesh, each re-solve on the rest of
// the mesh of the plan it replaces, re-solving every second in the terminal
// phase. Unperturbed, measured 0.4 m and 0.73 m/s (9.2 m on the global
// 50-node segment), 92 re-solves of 186-151 nodes, 3 fresh analyses.
TEST(GuidanceSimulation, OnTheAdaptivePlansMeshTheReSolvesFlyTheRestOfIt) {
  GuidanceSimulation::Options o = TheStudiesLoop();
  const GuidanceResult g = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(g.initial_converged && g.impacted) << g.failure;
  EXPECT_GT(g.initial->mesh.NumSegments(), 10);  // refined
  EXPECT_LT(g.e_pos_m, 1.0);
  EXPECT_LT(g.e_speed_mps, 2.0);
  ASSERT_GT(g.cycles.size(), 60u);
  EXPECT_EQ(g.ConvergedCycles(), static_cast<int>(g.cycles.size()));
  // The first re-solve flies the plan's own mesh (less what it shed); the
  // mesh only sheds segments after that, and a pattern is analyzed once:
  // a fresh analysis only where the mesh or the terminal problem changed.
  // (Measured: 22 fresh analyses in 89 re-solves, one where a pattern's
  // pairs no longer held.)
  EXPECT_LE(g.cycles.front().nodes, g.initial->mesh.NumNodes());
  int fresh = 0, changes = 1, unchanged_but_fresh = 0;
  for (size_t i = 0; i < g.cycles.size(); ++i) {
    const GuidanceCycle& c = g.cycles[i];
    fresh += c.new_analyses;
    if (i == 0) continue;
    const GuidanceCycle& before = g.cycles[i - 1];
    EXPECT_LE(c.nodes, before.nodes) << i;
    const bool changed = c.nodes != before.nodes || c.cycle_s != before.cycle_s;
    changes += changed;
    unchanged_but_fresh += !changed && c.new_analyses > 0;
  }
  EXPECT_GE(fresh, changes);
  EXPECT_LE(unchanged_but_fresh, 2);
  EXPECT_LT(changes, static_cast<int>(g.cycles.size()) / 3);
  // 10 s cycles, then 1 s ones in the terminal phase, to the last second.
  int terminal = 0;
  for (size_t i = 1; i < g.cycles.size(); ++i) {
    const double dt = g.cycles[i].t_s - g.cycles[i - 1].t_s;
    EXPECT_NEAR(dt, g.cycles[i - 1].cycle_s, 1e-9) << i;
    terminal += g.cycles[i].cycle_s == o.terminal_cycle_s;
  }
  EXPECT_GT(terminal, 20);
  EXPECT_LT(g.t_open_loop_s, 2 * o.terminal_cycle_s + 1.0);
  EXPECT_GT(g.RealTimeMargin(o.cycle_s), 1.0);
}

TEST(GuidanceSimulation, DispersionActsOnTheEnvironmentOnly) {
  GuidanceSimulation::Options o;
  o.cycle_s = 20.0;  // fewer re-solves: a quicker test
  o.solver.ipopt.tolerance = 1e-6;
  o.aero_estimate_time_constant_s = 0.0;  // the thesis's loop: re-solves on the nominal model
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
// included. (A budget of 10 cuts some of the re-solves here; with the
// monotone barrier 6 cut every one, and with the adaptive one the flight
// missed by 254 km: this is a test of the budget, not of the guidance.)
TEST(GuidanceSimulation, AnIterationBudgetFliesTheSameFlightTwiceToTheBit) {
  GuidanceSimulation::Options o;
  o.cycle_s = 20.0;  // fewer re-solves: a quicker test
  o.solver.ipopt.tolerance = 1e-6;
  o.dispersion.density_scale = 1.05;
  o.resolve_max_iterations = 10;
  o.resolve_retries = 1000;  // every cycle re-solves, cut off or not
  // The wall-clock safety far out of reach: at its default (one 20 s cycle)
  // it fired on 4 cycles of a CI run beside a study and ended them max_time.
  o.max_solve_seconds = 600.0;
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
  o.resolve_mu_strategy = "adaptive";  // the re-solves as these numbers were measured (schema v13)
  o.terminal_gamma_window_rad = 0.0;  // as the thesis and schema v12 flew it
  o.terminal_cycle_s = 0.0;           // 10 s cycles to the end, the exact V_f (schema v15)
  o.terminal_speed_window_mps = 0.0;
  o.aero_estimate_time_constant_s = 0.0;  // the nominal model (schema v16)
  const GuidanceResult exact = SimulateGuidance(o, CavParameters::Nominal());
  o = {};  // the default terminal phase: 0.1 deg in the last 30 s
  o.solver.ipopt.tolerance = 1e-6;
  o.dispersion.density_scale = 1.05;
  o.resolve_mu_strategy = "adaptive";
  o.terminal_cycle_s = 0.0;
  o.terminal_speed_window_mps = 0.0;
  o.aero_estimate_time_constant_s = 0.0;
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

// The guidance loop on 10 segments of 51 nodes with our factorization: quick
// flights for the tests of the re-solves' barrier.
GuidanceSimulation::Options OnTenSegmentsWithOurs() {
  GuidanceSimulation::Options o;
  o.nodes = 51;
  o.solver.ipopt.tolerance = 1e-6;
  o.solver.ipopt.linear_solver = "cavopt";
  o.solver.mesh.segments = 10;
  o.terminal_cycle_s = 0.0;  // the 10 s loop to the end, as these tests measured it
  o.terminal_speed_window_mps = 0.0;
  return o;
}

// A re-solve starts at the plan it replaces, next to its optimum; Ipopt's
// monotone barrier from mu = 1e-7 stays there where the adaptive one first
// wanders off (issue 32). Measured on 10 segments of 51 nodes with our
// factorization, unperturbed: 375 iterations in all against 527, every
// re-solve converged in both, misses 0.7 m and 0.5 m.
TEST(GuidanceSimulation, MonotoneReSolvesConvergeInFewerIterations) {
  GuidanceSimulation::Options o = OnTenSegmentsWithOurs();
  EXPECT_EQ(o.resolve_mu_strategy, "monotone");
  EXPECT_EQ(o.resolve_mu_init, 1e-7);
  const GuidanceResult monotone = SimulateGuidance(o, CavParameters::Nominal());
  o.resolve_mu_strategy = "adaptive";
  const GuidanceResult adaptive = SimulateGuidance(o, CavParameters::Nominal());
  auto iterations = [](const GuidanceResult& g) {
    int n = 0;
    for (const GuidanceCycle& c : g.cycles) n += c.iterations;
    return n;
  };
  for (const GuidanceResult* g : {&monotone, &adaptive}) {
    ASSERT_TRUE(g->initial_converged && g->impacted);
    EXPECT_GT(g->cycles.size(), 40u);
    EXPECT_EQ(g->ConvergedCycles(), static_cast<int>(g->cycles.size()));
    EXPECT_LT(g->e_pos_m, 5.0);
    EXPECT_LT(g->e_speed_mps, 2.0);
  }
  EXPECT_LT(iterations(monotone), 0.8 * iterations(adaptive));
}

// A monotone re-solve that has not converged after resolve_monotone_iterations
// goes on from its seed with the adaptive barrier, inside the same budget;
// forced here for every re-solve that needs more than one iteration (and
// without the fallback's q_min relief).
TEST(GuidanceSimulation, ALongMonotoneReSolveGoesOnAdaptive) {
  GuidanceSimulation::Options o = OnTenSegmentsWithOurs();
  o.resolve_monotone_iterations = 1;
  o.resolve_fallback_iterations = o.resolve_max_iterations;  // the rest of the budget
  o.q_min_relief = 0.0;  // the fallback alone
  const GuidanceResult g = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(g.initial_converged && g.impacted);
  int fallbacks = 0;
  for (const GuidanceCycle& c : g.cycles) {
    EXPECT_EQ(c.status, SolveStatus::kConverged) << c.index << ": " << ToString(c.status);
    EXPECT_EQ(c.adaptive_fallback, c.iterations > 1) << c.index;  // the first call's 1, then the rest
    EXPECT_LE(c.iterations, o.resolve_max_iterations);
    EXPECT_FALSE(c.q_min_relieved);
    fallbacks += c.adaptive_fallback;
  }
  EXPECT_GT(fallbacks, 0);
  EXPECT_LT(g.e_pos_m, 5.0);
}

// A re-solve the monotone barrier cannot converge goes on adaptive with q_min
// relieved (issue 35). This Monte Carlo flight (density +4.9 %) re-plans at
// 680 s riding the q_min arc (35.9 km, 1878 m/s): under the nominal model no
// control keeps q >= q_min in the next seconds, so the re-solve cannot
// converge and, under the thesis's rule, the loop ends there. With 2 %
// relief it converges and the loop stays closed to the end (measured 242 m).
TEST(GuidanceSimulation, AReSolveTheMonotoneBarrierCannotConvergeGoesOnWithQminRelieved) {
  GuidanceSimulation::Options o;
  o.solver.ipopt.tolerance = 1e-6;
  o.dispersion = {.mass_scale = 1 - 0.00696455036990572, .lift_scale = 1 + 0.00130270216390096,
                  .density_scale = 1 + 0.0490091503693867};
  EXPECT_EQ(o.q_min_relief, 0.02);
  o.terminal_cycle_s = 0.0;  // the 10 s loop to the end, as measured (schema v15)
  o.terminal_speed_window_mps = 0.0;
  o.aero_estimate_time_constant_s = 0.0;  // on the nominal model (schema v16)
  const GuidanceResult relieved = SimulateGuidance(o, CavParameters::Nominal());
  o.q_min_relief = 0.0;  // the fallback without relief
  const GuidanceResult strict = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(strict.impacted && relieved.impacted);
  ASSERT_FALSE(strict.cycles.empty());
  const GuidanceCycle& lost = strict.cycles.back();  // the failure that ended the loop
  EXPECT_NE(lost.status, SolveStatus::kConverged);
  EXPECT_TRUE(lost.adaptive_fallback);
  EXPECT_FALSE(lost.q_min_relieved);
  EXPECT_LE(lost.iterations, o.resolve_monotone_iterations + o.resolve_fallback_iterations);
  ASSERT_GT(relieved.cycles.size(), strict.cycles.size());
  const GuidanceCycle& saved = relieved.cycles[strict.cycles.size() - 1];
  EXPECT_EQ(saved.t_s, lost.t_s);
  EXPECT_TRUE(saved.adaptive_fallback && saved.q_min_relieved);
  EXPECT_EQ(saved.status, SolveStatus::kConverged) << ToString(saved.status);
  EXPECT_GT(saved.iterations, o.resolve_monotone_iterations);
  // It is the first fallback of either flight: before it they are the same.
  for (size_t i = 0; i + 1 < strict.cycles.size(); ++i) {
    EXPECT_FALSE(strict.cycles[i].adaptive_fallback || relieved.cycles[i].adaptive_fallback) << i;
    EXPECT_EQ(relieved.cycles[i].iterations, strict.cycles[i].iterations) << i;
  }
  // After it the loop stays closed.
  EXPECT_EQ(relieved.ConvergedCycles(), static_cast<int>(relieved.cycles.size()));
  EXPECT_GT(relieved.t_closed_loop_s, strict.t_closed_loop_s + 20.0);
  EXPECT_LT(relieved.e_pos_m, strict.e_pos_m);
  // The flight says how low q went (schema v15). A relieved plan may go
  // under q_min by the relief; this vehicle flies a 4.9 % denser atmosphere
  // than it plans with, so the true q stays above q_min (12546 Pa, against
  // 11970), in both flights.
  const double q_min = CavParameters::Nominal().q_min;
  EXPECT_GE(relieved.flown_path.min_q_pa, (1 - 0.02) * q_min);
  EXPECT_GE(strict.flown_path.min_q_pa, q_min);
  EXPECT_GT(relieved.flown_path.max_q_pa, 10 * q_min);  // the final dive
}

// Issue 35: a vehicle with 1 % less lift than planned falls behind every plan
// made with the nominal model, until from 580 s no plan reaches the exact V_f
// under q_min and the loop is lost (measured 302 m, 80 s open loop).
// Planning with the lift and drag it is sensed to fly, every re-solve
// converges and it lands within metres (measured 1.5 m), the estimate at
// the sensed ratios; and the flight is still a function of its inputs.
TEST(GuidanceSimulation, PlanningWithTheSensedLiftAWeakerVehicleKeepsItsLoop) {
  GuidanceSimulation::Options o = TheStudiesLoop();
  o.dispersion.lift_scale = 0.99;
  EXPECT_EQ(o.aero_estimate_time_constant_s, 10.0);
  const GuidanceResult sensed = SimulateGuidance(o, CavParameters::Nominal());
  o.aero_estimate_time_constant_s = 0.0;
  const GuidanceResult nominal = SimulateGuidance(o, CavParameters::Nominal());
  ASSERT_TRUE(sensed.impacted && nominal.impacted) << sensed.failure << nominal.failure;
  EXPECT_EQ(sensed.initial_tf_s, nominal.initial_tf_s);  // the same plan before launch
  EXPECT_NE(nominal.cycles.back().status, SolveStatus::kConverged);
  EXPECT_GT(nominal.t_open_loop_s, 30.0);
  EXPECT_GT(nominal.e_pos_m, 100.0);
  EXPECT_EQ(sensed.ConvergedCycles(), static_cast<int>(sensed.cycles.size()));
  EXPECT_LT(sensed.t_open_loop_s, 5.0);
  EXPECT_LT(sensed.e_pos_m, 10.0);
  EXPECT_LT(sensed.e_speed_mps, 5.0);
  // The first re-solve planned with 1 - exp(-1) of the lift error, the last
  // with all of it; drag as modelled; the nominal flight with 1 and 1.
  EXPECT_NEAR(sensed.cycles.front().scales.lift, 1.0 - 0.01 * (1.0 - std::exp(-1.0)), 1e-9);
  EXPECT_NEAR(sensed.cycles.back().scales.lift, 0.99, 1e-9);
  for (const GuidanceCycle& c : sensed.cycles) EXPECT_NEAR(c.scales.drag, 1.0, 1e-12) << c.index;
  for (const GuidanceCycle& c : nominal.cycles) EXPECT_EQ(c.scales.lift, 1.0) << c.index;
  o.aero_estimate_time_constant_s = 10.0;
  const GuidanceResult again = SimulateGuidance(o, CavParameters::Nominal());
  EXPECT_EQ(again.e_pos_m, sensed.e_pos_m);
  EXPECT_EQ(again.cycles.size(), sensed.cycles.size());
}

// The path constraints of a flown record are those of the true environment:
// a denser atmosphere raises q in proportion and the heating rate by its
// square root, a heavier vehicle feels less acceleration; the heat load is
// the trapezoid rule over the record's times.
TEST(GuidanceSimulation, TheFlownPathIsMeasuredInTheTrueEnvironment) {
  const CavParameters p = CavParameters::Nominal();
  State<double> x0{};
  for (int k = 0; k < 3; ++k) {
    x0[kX + k] = p.r0[k];
    x0[kVx + k] = p.v0[k];
  }
  x0[kAlpha] = 0.2;  // lift as well as drag
  Eigen::MatrixXd rows(3, kNodeDim);
  for (int i = 0; i < 3; ++i) {
    rows.row(i).setZero();
    for (int k = 0; k < kStateDim; ++k) rows(i, k) = x0[k];
  }
  rows(1, kX) += 2000.0;  // 2 km higher at the second sample
  Eigen::VectorXd t(3);
  t << 0.0, 1.0, 3.0;
  const SampledTrajectory flown(t, rows);
  const FlownPathValues nominal = EvaluateFlownPath(p, {}, flown);
  const FlownPathValues denser =
      EvaluateFlownPath(p, {.mass_scale = 1.1, .lift_scale = 1.0, .density_scale = 1.05}, flown);
  const FlightPoint<double> at0 = EvaluateFlightPoint(x0, p.model);
  EXPECT_NEAR(nominal.max_q_pa, at0.q, 1e-9 * at0.q);
  EXPECT_LT(nominal.min_q_pa, nominal.max_q_pa);  // the higher sample
  EXPECT_NEAR(denser.min_q_pa, 1.05 * nominal.min_q_pa, 1e-12 * nominal.min_q_pa);
  EXPECT_NEAR(denser.max_heat_rate_w_m2, std::sqrt(1.05) * nominal.max_heat_rate_w_m2,
              1e-12 * nominal.max_heat_rate_w_m2);
  EXPECT_NEAR(denser.max_accel_mps2, 1.05 / 1.1 * nominal.max_accel_mps2,
              1e-12 * nominal.max_accel_mps2);
  const double r0 = HeatRate(at0, p.model);
  State<double> x1 = x0;
  x1[kX] += 2000.0;
  const double r1 = HeatRate(EvaluateFlightPoint(x1, p.model), p.model);
  EXPECT_NEAR(nominal.heat_load_j_m2, 0.5 * (r0 + r1) * 1.0 + 0.5 * (r1 + r0) * 2.0, 1e-9 * r0);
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
  // Each field below, set out of range alone, is named by the message.
  auto expect_invalid = [&](const char* field, auto set) {
    GuidanceSimulation::Options bad;
    set(bad);
    EXPECT_FALSE(bad.IsValid(&why)) << field;
    EXPECT_EQ(why.rfind(field, 0), 0u) << why;
  };
  using O = GuidanceSimulation::Options;
  expect_invalid("budget_max_hessian_perturbation", [](O& b) { b.budget_max_hessian_perturbation = 0.0; });
  expect_invalid("terminal_gamma_window_rad", [](O& b) { b.terminal_gamma_window_rad = -0.01; });
  expect_invalid("terminal_phase_s", [](O& b) { b.terminal_phase_s = -1.0; });
  expect_invalid("terminal_cycle_s", [](O& b) { b.terminal_cycle_s = -1.0; });
  expect_invalid("terminal_speed_window_mps", [](O& b) { b.terminal_speed_window_mps = -1.0; });
  expect_invalid("aero_estimate_time_constant_s", [](O& b) { b.aero_estimate_time_constant_s = -1.0; });
  expect_invalid("resolve_mu_strategy", [](O& b) { b.resolve_mu_strategy = "probing"; });
  expect_invalid("resolve_mu_init", [](O& b) { b.resolve_mu_init = 0.0; });
  expect_invalid("q_min_relief", [](O& b) { b.q_min_relief = 1.0; });
  expect_invalid("resolve_monotone_iterations", [](O& b) { b.resolve_monotone_iterations = -1; });
  expect_invalid("resolve_fallback_iterations", [](O& b) { b.resolve_fallback_iterations = -1; });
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
