// Solves on segmented and adaptive meshes (issue 12): each answer checked for
// convergence and every constraint and boundary value (solution_checks.hpp),
// and the refinement loop for where it stops.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/case_solver.hpp"
#include "core/mesh_error.hpp"
#include "core/mesh_refinement.hpp"
#include "tests/core/solution_checks.hpp"

namespace cavopt {
namespace {

CaseSolver::Options Adaptive(int segments, double tolerance) {
  CaseSolver::Options o;
  o.mesh.kind = MeshOptions::Kind::kAdaptive;
  o.mesh.segments = segments;
  o.mesh.refinement.tolerance = tolerance;
  return o;
}

// A solution on one segmented mesh warm-starts a neighbouring case on
// another: interpolated primal and duals, far fewer iterations than cold.
TEST(SegmentedSolve, ASeedOnOneMeshWarmStartsAnother) {
  const CavParameters p = CavParameters::Nominal();
  CaseSolver::Options four;
  four.mesh.segments = 4;
  const CaseResult base = SolveCase(four, p, 41);
  ExpectFeasible(p, base);
  EXPECT_EQ(base.mesh, Mesh::Uniform(4, 41, true));
  EXPECT_NEAR(base.metrics.cost_J, SpecCost(p, *base.trajectory), 1e-9 * base.metrics.cost_J);

  CavParameters q = p;
  q.q_min *= 1.02;
  CaseSolver::Options six;
  six.mesh.segments = 6;
  const CaseSeed seed = base.AsSeed(p);
  const CaseResult warm = SolveCase(six, q, 49, &seed);
  ExpectFeasible(q, warm);
  EXPECT_EQ(warm.mesh, Mesh::Uniform(6, 49, true));
  EXPECT_EQ(warm.seed_source, "seed(M=41,K=4)");
  EXPECT_EQ(warm.stages.size(), 1u);  // no continuation ladder from a seed
  const CaseResult cold = SolveCase(six, q, 49);
  ExpectFeasible(q, cold);
  EXPECT_LT(warm.TotalIterations(), cold.summary.iterations);
}

TEST(AdaptiveMesh, StopsWhenEverySegmentMeetsTheTolerance) {
  const CavParameters p = CavParameters::Nominal();
  const CaseResult r = SolveCase(Adaptive(4, 1e-3), p, 41);
  ExpectFeasible(p, r);
  EXPECT_TRUE(r.mesh_tolerance_met) << r.Report();
  EXPECT_LE(r.MaxMeshError(), 1e-3);
  ASSERT_GE(r.passes.size(), 2u);  // the 4 x 10 start is ~1e-1 off
  EXPECT_GT(r.passes.front().max_error, 1e-3);
  EXPECT_LE(r.passes.back().max_error, 1e-3);
  for (size_t i = 0; i + 1 < r.passes.size(); ++i) {  // every pass before the last was over
    EXPECT_GT(r.passes[i].max_error, 1e-3) << "pass " << i;
    EXPECT_GE(r.passes[i + 1].mesh.NumNodes(), r.passes[i].mesh.NumNodes());
  }
  EXPECT_EQ(r.mesh, r.passes.back().mesh);
  // The stored estimate is that of the final solution on the final mesh.
  const CavTranscription t(p, r.mesh);
  EXPECT_EQ(EstimateMeshError(t, r.summary.x), r.mesh_errors);
  EXPECT_NEAR(r.metrics.cost_J, SpecCost(p, *r.trajectory), 1e-9 * r.metrics.cost_J);
}

// A polishing start (start_on_seed_mesh) refines from the seed's own mesh;
// a first solve starts on the case's starting mesh.
TEST(AdaptiveMesh, ASeedsMeshIsTheStartWhenAsked) {
  const CavParameters p = CavParameters::Nominal();
  const CaseResult base = SolveCase(Adaptive(4, 1e-3), p, 41);
  ExpectFeasible(p, base);
  ASSERT_NE(base.mesh, Mesh::Uniform(4, 41, true));  // refined
  CavParameters q = p;
  q.q_min *= 1.02;
  const CaseSeed seed = base.AsSeed(p);
  CaseSolver::Options o = Adaptive(4, 1e-3);
  const CaseResult own = SolveCase(o, q, 41, &seed);
  ExpectFeasible(q, own);
  EXPECT_EQ(own.passes.front().mesh, Mesh::Uniform(4, 41, true));
  o.start_on_seed_mesh = true;
  const CaseResult on_seed = SolveCase(o, q, 41, &seed);
  ExpectFeasible(q, on_seed);
  EXPECT_EQ(on_seed.passes.front().mesh, base.mesh);
  EXPECT_TRUE(on_seed.mesh_tolerance_met);
  EXPECT_LE(on_seed.passes.size(), own.passes.size());
}

TEST(AdaptiveMesh, StopsAtItsPassLimitAndSaysSo) {
  const CavParameters p = CavParameters::Nominal();
  CaseSolver::Options o = Adaptive(4, 1e-9);
  o.mesh.refinement.max_passes = 1;
  const CaseResult r = SolveCase(o, p, 41);
  ExpectFeasible(p, r);  // the answer of the last pass, converged
  EXPECT_FALSE(r.mesh_tolerance_met);
  EXPECT_EQ(r.passes.size(), 2u);
  EXPECT_GT(r.MaxMeshError(), 1e-9);
  EXPECT_NE(r.summary.message.find("mesh tolerance not met after 1 refinement passes"),
            std::string::npos)
      << r.summary.message;
}

// A refinement pass that does not converge (here: one Ipopt iteration
// allowed) is followed by one damped step from the last converged pass
// (issue 34): the mesh the rule makes at the tolerance sqrt(estimate x
// target), recorded as such. When that fails too, the loop ends with the
// last converged pass's answer and says so.
TEST(AdaptiveMesh, AFailedPassIsRetriedWithADampedStepThenKeepsTheLastConvergedOne) {
  const CavParameters p = CavParameters::Nominal();
  CaseSolver::Options o = Adaptive(4, 1e-9);
  o.mesh.refinement.pass_max_iterations = 1;
  const CaseResult r = SolveCase(o, p, 41);
  ExpectFeasible(p, r);
  ASSERT_EQ(r.passes.size(), 3u);
  EXPECT_EQ(r.passes[1].status, SolveStatus::kMaxIterations);
  EXPECT_TRUE(r.passes[1].start.empty());
  EXPECT_EQ(r.passes[2].status, SolveStatus::kMaxIterations);
  EXPECT_EQ(r.passes[2].start, "damped step from pass 0 (pass 1 ended max_iterations)");
  // The damped mesh: the rule's at the geometric mean of estimate and target.
  MeshRefinement::Options damped = o.mesh.refinement;
  damped.tolerance = std::sqrt(r.passes[0].max_error * damped.tolerance);
  EXPECT_EQ(r.passes[2].mesh, RefineMesh(r.passes[0].mesh, r.passes[0].errors, damped, &r.passes[0].peaks));
  EXPECT_NE(r.passes[2].mesh, r.passes[1].mesh);
  EXPECT_LT(r.passes[2].mesh.NumNodes(), r.passes[1].mesh.NumNodes());
  EXPECT_EQ(r.mesh, r.passes[0].mesh);
  EXPECT_EQ(r.summary.objective, r.passes[0].cost);
  EXPECT_FALSE(r.mesh_tolerance_met);
  EXPECT_NE(r.summary.message.find("refinement pass 2 ended max_iterations; the solution of pass 0 is kept"
                                   " (a damped step was tried)"),
            std::string::npos)
      << r.summary.message;
  EXPECT_NE(r.Report().find("damped step from pass 0"), std::string::npos) << r.Report();
}

// Issue 34: a cold start on a mesh too coarse for its first solve (41 nodes
// on 10 segments, degree 4: the iteration limit, here 400) starts again on
// the same breaks at the highest degree and is refined from there: it
// converges, meets the tolerance and is recorded, its passes numbered after
// the failed one. (Measured: J = 0.00450793, the optimum the 81-node start
// reaches, 163 nodes; the first start alone ended at 3000 iterations.)
TEST(AdaptiveMesh, ACoarseStartThatFailsStartsAgainAtTheHighestDegree) {
  const CavParameters p = CavParameters::Nominal();
  CaseSolver::Options o = Adaptive(10, 1e-5);
  o.ipopt.max_iterations = 400;
  o.ipopt.linear_solver = "cavopt";
  const CaseResult r = SolveCase(o, p, 41);
  ExpectFeasible(p, r);
  EXPECT_TRUE(r.mesh_tolerance_met) << r.summary.message;
  ASSERT_GE(r.passes.size(), 2u);
  EXPECT_EQ(r.passes[0].status, SolveStatus::kMaxIterations);
  EXPECT_EQ(r.passes[0].mesh, Mesh::Uniform(10, 41, true));
  EXPECT_EQ(r.passes[1].mesh, Mesh(r.passes[0].mesh.breaks(), std::vector<int>(10, 10), true));
  EXPECT_EQ(r.passes[1].start, "the starting mesh at degree 10 (the first start ended max_iterations)");
  for (size_t i = 0; i < r.passes.size(); ++i) EXPECT_EQ(r.passes[i].pass, static_cast<int>(i));
  EXPECT_EQ(r.mesh, r.passes.back().mesh);
  EXPECT_NEAR(r.metrics.cost_J, 0.00450793, 1e-6);
  // A start that asks for no refinement is not retried.
  CaseSolver::Options no_retry = o;
  no_retry.mesh.refinement.max_passes = 0;
  const CaseResult once = SolveCase(no_retry, p, 41);
  EXPECT_EQ(once.passes.size(), 1u);
  EXPECT_EQ(once.summary.status, SolveStatus::kMaxIterations);
}

// Issue 34: an adaptive answer that meets its tolerance but misses the target
// by more than verify_max_miss_m in the RK4 check is refined further at a
// third of the tolerance. Q_max = 2000 MJ/m^2 from the guess met 1e-5
// (estimate 7.9e-6) and missed by 43.4 m (measured); refined at 3.3e-6 it
// verifies to 0.4 m on the same optimum.
TEST(AdaptiveMesh, AnAnswerThatMissesTheTargetInTheRk4CheckIsRefinedFurther) {
  CavParameters p = CavParameters::Nominal();
  p.heat_load_max = 2000e6;
  CaseSolver::Options o = Adaptive(10, 1e-5);
  o.ipopt.linear_solver = "cavopt";
  o.verify = true;
  o.verify_max_miss_m = 0.0;  // off: the answer as refinement leaves it
  const CaseResult once = SolveCase(o, p, 81);
  ExpectFeasible(p, once);
  ASSERT_TRUE(once.verification);
  EXPECT_TRUE(once.mesh_tolerance_met);
  EXPECT_GT(once.verification->e_pos_m, 10.0);
  o.verify_max_miss_m = 10.0;
  EXPECT_EQ(o.verify_max_miss_m, CaseSolver::Options{}.verify_max_miss_m);
  const CaseResult r = SolveCase(o, p, 81);
  ExpectFeasible(p, r);
  ASSERT_TRUE(r.verification);
  EXPECT_LT(r.verification->e_pos_m, 10.0);
  EXPECT_TRUE(r.mesh_tolerance_met);
  EXPECT_LE(r.MaxMeshError(), 1e-5 / 3.0);
  EXPECT_NE(r.summary.message.find("RK4 missed by"), std::string::npos) << r.summary.message;
  EXPECT_NEAR(r.metrics.cost_J, once.metrics.cost_J, 1e-4 * once.metrics.cost_J);  // the same optimum
  ASSERT_GT(r.passes.size(), once.passes.size());
  for (size_t i = 0; i < r.passes.size(); ++i) EXPECT_EQ(r.passes[i].pass, static_cast<int>(i));
  EXPECT_EQ(r.seed_source, "guess");
  EXPECT_EQ(r.mesh, r.passes.back().mesh);
}

TEST(AdaptiveMesh, StopsBeforeTheNodeLimit) {
  const CavParameters p = CavParameters::Nominal();
  CaseSolver::Options o = Adaptive(4, 1e-9);
  o.mesh.refinement.max_nodes = 60;
  const CaseResult r = SolveCase(o, p, 41);
  ExpectFeasible(p, r);
  EXPECT_FALSE(r.mesh_tolerance_met);
  EXPECT_LE(r.nodes, 60);
  EXPECT_NE(r.summary.message.find("mesh_max_nodes 60"), std::string::npos) << r.summary.message;
}

// The acceptance case: the nominal mission on an adaptive mesh reaches the
// 100-node global optimum (J = 0.00449762, within 0.5 %) and verifies by RK4
// to <= 10 m at the default tolerance (1e-5) and <= 1 m at 1e-6 (which
// takes more than the default 12 passes: the last ones add a node or two
// to the terminal dive's segments).
struct Accuracy {
  double tolerance, e_pos_max;
  int max_passes;
};
class NominalAdaptive : public ::testing::TestWithParam<Accuracy> {};

TEST_P(NominalAdaptive, ReachesTheGlobalOptimumAndVerifies) {
  const auto [tolerance, e_pos_max, max_passes] = GetParam();
  const CavParameters p = CavParameters::Nominal();
  CaseSolver::Options o = Adaptive(10, tolerance);
  o.mesh.refinement.max_passes = max_passes;
  o.verify = true;
  const CaseResult r = SolveCase(o, p, 81);
  ExpectFeasible(p, r);
  EXPECT_TRUE(r.mesh_tolerance_met) << r.Report();
  EXPECT_NEAR(r.metrics.cost_J, 0.00449762, 0.005 * 0.00449762) << r.Report();
  // From the guess: one global rung (adaptive_ladder, M = 25), then the
  // segmented starting mesh; no dense M = 50 rung.
  ASSERT_GE(r.stages.size(), 2u);
  EXPECT_EQ(r.stages[0].nodes, 25);
  EXPECT_EQ(r.stages[0].segments, 1);
  EXPECT_EQ(r.stages[1].nodes, 81);
  EXPECT_EQ(r.stages[1].segments, 10);
  // Each stage records the settings it ran with beside those asked for
  // (issue 31): the rung its looser tolerance, the segmented passes QAMD,
  // later passes the pass iteration cap.
  EXPECT_EQ(r.given, StageSettings::Of(o.ipopt));
  EXPECT_EQ(r.stages[0].stage, "rung");
  EXPECT_EQ(r.stages[0].used.tolerance, std::max(o.ipopt.tolerance, o.ladder_tolerance));
  EXPECT_EQ(r.stages[0].used.mumps_pivot_order, o.ipopt.mumps_pivot_order);
  EXPECT_EQ(r.stages[1].stage, "pass");
  EXPECT_EQ(r.stages[1].used.mumps_pivot_order, o.segmented_mumps_pivot_order);
  EXPECT_EQ(r.stages[1].used.max_iterations, o.ipopt.max_iterations);
  for (size_t i = 2; i < r.stages.size(); ++i)
    EXPECT_EQ(r.stages[i].used.max_iterations,
              std::min(o.ipopt.max_iterations, o.mesh.refinement.pass_max_iterations));
  EXPECT_NE(r.Report().find("used: mumps (ordering 6)"), std::string::npos) << r.Report();
  ASSERT_TRUE(r.verification);
  EXPECT_TRUE(r.verification->impacted);
  EXPECT_LE(r.verification->e_pos_m, e_pos_max) << r.Report();
  EXPECT_LE(r.verification->e_speed_mps, 1.0);
  // The optimality conditions of the continuous problem hold too (issue 15):
  // H constant (zero, tf free) and the transversality conditions, within
  // the certificate's 0.01.
  ASSERT_TRUE(r.certificate);
  EXPECT_TRUE(r.certificate->passed) << r.certificate->Report();
  EXPECT_NEAR(r.certificate->hamiltonian_target, 0.0, 1e-9);  // the tf bound does not hold
}

INSTANTIATE_TEST_SUITE_P(Tolerances, NominalAdaptive,
                         ::testing::Values(Accuracy{1e-5, 10.0, 12}, Accuracy{1e-6, 1.0, 24}),
                         [](const auto& info) { return info.index == 0 ? "Default" : "Tight"; });

// With the heat limit holding, H = g + nu_Q Qdot + lambda' f is constant only
// with the limit's multiplier adjoined: the certificate passes, and the
// limit's sensitivity is its multiplier (a tighter limit costs).
TEST(AdaptiveMesh, AHeatLimitedOptimumIsCertified) {
  CavParameters p = CavParameters::Nominal();
  p.heat_load_max = 2000e6;
  CaseSolver::Options o = Adaptive(5, 1e-5);
  o.verify = true;  // issue 33: no heat-limited adaptive solve was verified by RK4
  const CaseResult r = SolveCase(o, p, 60);
  ExpectFeasible(p, r);
  ASSERT_TRUE(r.verification);
  EXPECT_TRUE(r.verification->impacted);
  // Measured 0.28 m and 0.0065 m/s (the estimate scaled by 0.1 let the
  // mesh stop coarse: 583 m on a heat-limited case).
  EXPECT_LE(r.verification->e_pos_m, 2.0) << r.Report();
  EXPECT_LE(r.verification->e_speed_mps, 0.05) << r.Report();
  // The limit holds: to 5e-6 relative, as an interior point meets it (seen
  // 2000.0000 and 1999.9958 in two runs of this test).
  EXPECT_NEAR(r.metrics.heat_load_mj_m2, 2000.0, 0.01);
  ASSERT_TRUE(r.certificate);
  EXPECT_TRUE(r.certificate->passed) << r.certificate->Report();
  const CostSensitivity& q = r.sensitivities[int(CaseParameter::kHeatLoadMax)];
  EXPECT_EQ(q.active, 1);
  EXPECT_LT(q.dj_dp, 0.0);
}

// A solve is a function of its inputs: the same warm solve on a large
// segmented mesh twice gives the same iterate to the bit. (MUMPS's SCOTCH
// ordering, which its automatic choice took at this size, is randomly seeded:
// three such solves once took 73, 34 and 79 iterations.)
TEST(SegmentedSolve, TheSameSolveTwiceGivesTheSameBits) {
  const CavParameters p = CavParameters::Nominal();
  CaseSolver::Options coarse;
  coarse.mesh.segments = 10;
  const CaseResult seed_result = SolveCase(coarse, p, 101);
  ASSERT_TRUE(seed_result.Converged()) << seed_result.summary.message;
  const CaseSeed seed = seed_result.AsSeed(p);
  CavParameters q = p;
  q.q_min = 23940.0;
  CaseSolver::Options fine;
  fine.mesh.segments = 40;
  const CaseResult a = SolveCase(fine, q, 401, &seed);
  const CaseResult b = SolveCase(fine, q, 401, &seed);
  ASSERT_TRUE(a.Converged() && b.Converged()) << a.summary.message << " / " << b.summary.message;
  ExpectFeasible(q, a);
  EXPECT_EQ(a.summary.iterations, b.summary.iterations);
  ASSERT_EQ(a.summary.x.size(), b.summary.x.size());
  EXPECT_EQ(std::memcmp(a.summary.x.data(), b.summary.x.data(), sizeof(double) * a.summary.x.size()), 0);
}

}  // namespace
}  // namespace cavopt

namespace cavopt {
namespace {

// The refine stage's rule is the caller's strategy (issue 31): whatever mesh
// it returns is the next pass's, and it is asked once per pass that goes on.
TEST(RefineStage, TheRefinementRuleIsTheCallersStrategy) {
  CaseSolver::Options o = Adaptive(3, 1e-12);  // a tolerance no mesh meets
  o.mesh.refinement.max_passes = 1;
  int calls = 0;
  const Mesh six = Mesh::Uniform(6, 37, true);
  o.refinement_rule = [&](const Mesh& mesh, const std::vector<double>& errors,
                          const MeshRefinement::Options&, const std::vector<double>* peaks) {
    ++calls;
    EXPECT_EQ(static_cast<int>(errors.size()), mesh.NumSegments());
    EXPECT_TRUE(peaks != nullptr);
    return six;
  };
  const CaseResult r = SolveCase(o, CavParameters::Nominal(), 30);
  EXPECT_EQ(calls, 1);
  ASSERT_EQ(r.passes.size(), 2u) << r.Report();
  EXPECT_EQ(r.passes[0].mesh, Mesh::Uniform(3, 30, true));
  EXPECT_EQ(r.passes[1].mesh, six);
  EXPECT_FALSE(r.mesh_tolerance_met);
  EXPECT_NE(r.summary.message.find("mesh tolerance not met after 1 refinement passes"),
            std::string::npos)
      << r.summary.message;

  o.refinement_rule = nullptr;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "refinement_rule: must be set");
}

}  // namespace
}  // namespace cavopt
