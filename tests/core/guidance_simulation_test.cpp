#include "core/guidance_simulation.hpp"

#include <gtest/gtest.h>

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
  EXPECT_LT(g.e_pos_m, 100.0);      // tens of metres
  EXPECT_LT(g.e_speed_mps, 500.0);  // inside the thesis's window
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
  EXPECT_LT(dense.e_pos_m, 5000.0);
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

}  // namespace
}  // namespace cavopt
