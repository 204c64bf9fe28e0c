// A target moved along the nominal ground track (issue 37): to 2500 and
// 3100 km downrange, on the adaptive mesh the design studies use (81 nodes
// in 10 segments). Each converges, meets every constraint and boundary
// value, flies to its target by RK4, and the certificate's dJ/d(downrange)
// agrees with a central difference of two solves on the same mesh.
#include <gtest/gtest.h>

#include "core/boundary_geometry.hpp"
#include "core/cost_sensitivity.hpp"
#include "core/derived_outputs.hpp"
#include "tests/core/solution_checks.hpp"

namespace cavopt {
namespace {

CaseSolver::Options AdaptiveVerified() {
  CaseSolver::Options o;
  o.mesh.kind = MeshOptions::Kind::kAdaptive;
  o.mesh.segments = 10;
  o.verify = true;
  return o;
}

// J of the case at downrange d + side on `centre`'s final mesh, warm from it.
double SolveOnTheMesh(const CaseResult& centre, const CavParameters& at, double downrange_m) {
  const CaseSeed seed = centre.AsSeed(at);
  CaseSolver::Options on_its_mesh;  // the seed's mesh, not refined
  on_its_mesh.mesh.kind = MeshOptions::Kind::kAdaptive;
  on_its_mesh.start_on_seed_mesh = true;
  on_its_mesh.mesh.refinement.max_passes = 0;
  const CaseResult r = SolveCase(on_its_mesh, AtDownrange(downrange_m), centre.nodes, &seed);
  EXPECT_TRUE(r.Converged()) << r.summary.message;
  EXPECT_EQ(r.mesh, centre.mesh);
  // The same optimum: tf within 1 % of the centre's.
  EXPECT_NEAR(r.trajectory->FinalTime(), centre.trajectory->FinalTime(), 0.01 * centre.trajectory->FinalTime());
  return r.summary.objective;
}

class MovedTarget : public ::testing::TestWithParam<double> {};

TEST_P(MovedTarget, ConvergesFliesToItAndItsSensitivityMatchesTwoSolves) {
  const double downrange = GetParam() * 1e3;
  const CavParameters p = AtDownrange(downrange);
  const CaseResult r = SolveCase(AdaptiveVerified(), p, 81);
  ExpectFeasible(p, r);
  // The last node is the moved target: spec §9's downtrack says so.
  const TrackFrame frame(p.r0, p.v0, p.model.re);
  const NodeVector xf = r.trajectory->Node(r.trajectory->NumNodes() - 1);
  EXPECT_NEAR(frame.DowntrackM(xf.head<3>()), downrange, 1e-3);
  EXPECT_NEAR(frame.SignedCrosstrackM(xf.head<3>()), 0.0, 1e-3);
  // RK4 flies the solution's controls there (measured 0.257 m at both:
  // the 0.256 m the target sits above Re, spec §11; on one segment of 100
  // nodes 153 m and 434 m).
  ASSERT_TRUE(r.verification);
  EXPECT_TRUE(r.verification->impacted);
  EXPECT_LT(r.verification->e_pos_m, 10.0);
  ASSERT_TRUE(r.certificate);
  EXPECT_TRUE(r.certificate->passed) << r.Report();

  const double dj = r.sensitivities[int(CaseParameter::kTargetDownrange)].dj_dp;
  const double step = 2e3;  // 0.07 % of the range
  const double fd = (SolveOnTheMesh(r, p, downrange + step) - SolveOnTheMesh(r, p, downrange - step)) / (2 * step);
  // Measured: 6.5e-4 (2500 km, dJ/dd = +1.86e-8 per km) and 2.7e-4 (3100
  // km, -3.44e-8 per km).
  EXPECT_NEAR(dj, fd, 0.01 * std::abs(fd));
  // Not a vanishing number compared: J changes by more than 1e-4 of itself
  // per 100 km.
  EXPECT_GT(std::abs(fd) * 100e3, 1e-4 * r.summary.objective);
}

INSTANTIATE_TEST_SUITE_P(AlongTheTrack, MovedTarget, ::testing::Values(2500.0, 3100.0),
                         [](const auto& info) { return "km" + std::to_string(int(info.param)); });

}  // namespace
}  // namespace cavopt
