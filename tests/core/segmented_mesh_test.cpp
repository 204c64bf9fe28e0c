// The segmented LGL mesh (issue 12): the mesh itself, its interpolant, the
// transcription's layout on one and on many segments, and the convergence of
// its defects and error estimate on a known solution.
#include <gtest/gtest.h>

#include <cmath>

#include "core/barycentric_interpolant.hpp"
#include "core/cav_transcription.hpp"
#include "core/lgl.hpp"
#include "core/mesh.hpp"
#include "core/mesh_error.hpp"
#include "core/mesh_refinement.hpp"
#include "core/rk4_propagator.hpp"
#include "core/segmented_interpolant.hpp"

namespace cavopt {
namespace {

TEST(Mesh, UniformSharesTheNodesEvenly) {
  const Mesh m = Mesh::Uniform(4, 23, true);  // 22 = 6 + 6 + 5 + 5
  EXPECT_EQ(m.NumSegments(), 4);
  EXPECT_EQ(m.NumNodes(), 23);
  EXPECT_EQ(m.degrees(), (std::vector<int>{6, 6, 5, 5}));
  EXPECT_EQ(m.Offset(2), 12);
  EXPECT_EQ(m.Break(0), 0.0);
  EXPECT_EQ(m.Break(4), 1.0);
  EXPECT_DOUBLE_EQ(m.Fraction(1), 0.25);
  EXPECT_TRUE(m.zero_mode());
  EXPECT_EQ(Mesh::Uniform(1, 25, false), Mesh::Single(24));
  EXPECT_THROW(Mesh::Uniform(5, 5, true), std::invalid_argument);
  EXPECT_THROW(Mesh({0.0, 0.5, 0.5, 1.0}, {3, 3, 3}), std::invalid_argument);
  EXPECT_THROW(Mesh({0.0, 0.5}, {3}), std::invalid_argument);
  EXPECT_THROW(Mesh({0.0, 1.0}, {0}), std::invalid_argument);
}

TEST(Mesh, FindsTheSegmentOfATimeAndOfANode) {
  const Mesh m({0.0, 0.25, 0.5, 1.0}, {3, 4, 2});
  EXPECT_EQ(m.SegmentAt(-1.0), 0);
  EXPECT_EQ(m.SegmentAt(2 * 0.2 - 1), 0);
  EXPECT_EQ(m.SegmentAt(2 * 0.25 - 1), 1);  // a break belongs to the later segment
  EXPECT_EQ(m.SegmentAt(2 * 0.75 - 1), 2);
  EXPECT_EQ(m.SegmentAt(1.0), 2);
  EXPECT_EQ(m.SegmentOfNode(3), 0);  // the shared node: the earlier segment
  EXPECT_EQ(m.SegmentOfNode(4), 1);
  EXPECT_EQ(m.SegmentOfNode(9), 2);
  EXPECT_DOUBLE_EQ(m.LocalTau(1, m.GlobalTau(1, 0.3)), 0.3);
}

// A guidance re-solve's mesh (issue 35): the rest of the plan's mesh on its
// own normalized time; the segment the flight is in keeps what is left of it
// until less than half is, then joins the next at the larger degree.
TEST(Mesh, TheRemainingMeshRescalesTheBreaksAhead) {
  const Mesh m({0.0, 0.25, 0.5, 1.0}, {3, 6, 4});
  EXPECT_EQ(RemainingMesh(m, 0.0), m);
  const Mesh early = RemainingMesh(m, 0.1);  // 0.15 of segment 0's 0.25 left
  EXPECT_EQ(early.degrees(), (std::vector<int>{3, 6, 4}));
  ASSERT_EQ(early.NumSegments(), 3);
  EXPECT_DOUBLE_EQ(early.Break(1), 0.15 / 0.9);
  EXPECT_DOUBLE_EQ(early.Break(2), 0.4 / 0.9);
  EXPECT_TRUE(early.zero_mode());
  const Mesh late = RemainingMesh(m, 0.2);  // 0.05 left: joins segment 1
  EXPECT_EQ(late.degrees(), (std::vector<int>{6, 4}));
  EXPECT_DOUBLE_EQ(late.Break(1), 0.3 / 0.8);
  EXPECT_EQ(RemainingMesh(m, 0.25).degrees(), (std::vector<int>{6, 4}));  // on a break
  EXPECT_EQ(RemainingMesh(m, 0.9), Mesh({0.0, 1.0}, {4}, true));
  EXPECT_EQ(RemainingMesh(Mesh({0.0, 0.5, 1.0}, {5, 3}), 0.3).degrees(), (std::vector<int>{5}));
  EXPECT_THROW(RemainingMesh(m, 1.0), std::invalid_argument);
  EXPECT_THROW(RemainingMesh(m, -0.1), std::invalid_argument);
}

// A different cubic on each segment is reproduced exactly, and a smooth
// function's interpolation error falls like h^(N+1) as segments are halved.
TEST(SegmentedInterpolant, IsThePolynomialOfEachSegment) {
  const Mesh m({0.0, 0.3, 1.0}, {3, 5});
  const Eigen::VectorXd tau = NodeTaus(m);
  const double gb = 2 * 0.3 - 1;  // the break in global tau
  auto a = [](double g) { return 1 + g * g * g; };
  auto b = [&](double g) { return a(gb) + 2 * (g - gb) + (g - gb) * (g - gb); };
  Eigen::MatrixXd v(m.NumNodes(), 1);
  for (int k = 0; k < m.NumNodes(); ++k) v(k, 0) = k <= 3 ? a(tau(k)) : b(tau(k));
  EXPECT_EQ(tau(3), gb);
  const SegmentedInterpolant f(m, v);
  for (double g : {-0.9, -0.6, -0.45}) EXPECT_NEAR(f.Component(g, 0), a(g), 1e-13);
  for (double g : {-0.39, 0.1, 0.99}) EXPECT_NEAR(f.Component(g, 0), b(g), 1e-13);
  for (double g : {-1.5, -0.45, -0.39, 0.99}) {  // Evaluate picks the same segment (and clamps)
    double out = 0.0;
    f.Evaluate(g, &out);
    EXPECT_NEAR(out, f.Component(g, 0), 1e-13) << g;
  }

  double last = 0.0;
  for (int k : {4, 8, 16, 32}) {  // from 2 to 4 segments it is not yet asymptotic (order 3)
    const Mesh u = Mesh::Uniform(k, 4 * k + 1, true);  // degree 4
    const Eigen::VectorXd t = NodeTaus(u);
    Eigen::MatrixXd s(u.NumNodes(), 1);
    for (int j = 0; j < u.NumNodes(); ++j) s(j, 0) = std::sin(3 * t(j));
    const SegmentedInterpolant p(u, s);
    double err = 0.0;
    for (int i = 0; i <= 1000; ++i) {
      const double g = -1 + 2e-3 * i;
      err = std::max(err, std::abs(p.Component(g, 0) - std::sin(3 * g)));
    }
    if (last > 0) {
      EXPECT_GT(std::log2(last / err), 4.5) << k << " segments";  // order N + 1 = 5
    }
    last = err;
  }
}

// One segment is the thesis's NLP, bit for bit: its rows are node-major (8
// defects, 4 path rows), no zero mode, and the defects are D X - (tf/2) f.
TEST(SegmentedTranscription, OneSegmentIsTheThesisNlp) {
  const CavParameters p = CavParameters::Nominal();
  const CavTranscription t(p, Mesh::Single(9));
  const int m = 10;
  EXPECT_EQ(t.NumVariables(), 10 * m + 1);
  EXPECT_EQ(t.NumConstraints(), 12 * m + 2);
  for (int k = 0; k < m; ++k) {
    for (int i = 0; i < kStateDim; ++i) EXPECT_EQ(t.DefectRow(0, k, i), 12 * k + i);
    for (int q = 0; q < kNumPath; ++q) EXPECT_EQ(t.PathRow(k, q), 12 * k + 8 + q);
  }
  EXPECT_EQ(t.HeatRow(), 12 * m);
  EXPECT_EQ(t.GammaRow(), 12 * m + 1);
  Eigen::VectorXd z(t.NumVariables());
  for (int v = 0; v < z.size(); ++v) z(v) = 0.9 + 0.001 * std::sin(0.37 * v);
  Eigen::VectorXd g;
  t.Constraints(z, &g);
  const LglGrid grid = MakeLglGrid(9);
  Eigen::MatrixXd x(m, kStateDim);
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < kStateDim; ++i) x(k, i) = z(t.Var(k, i));
  const Eigen::MatrixXd dx = grid.d * x;
  const double h = 0.5 * z(t.TfIndex());
  for (int k = 0; k < m; ++k) {
    const NodeValues<double> n = EvaluateNode(t.NodeVars(z, k), t.context());
    for (int i = 0; i < kStateDim; ++i) EXPECT_EQ(g(12 * k + i), dx(k, i) - h * n.f[i]);
    EXPECT_EQ(t.NodeWeight(k), grid.weights(k));
  }
}

TEST(SegmentedTranscription, ManySegmentsShareNodesAndCarryZeroModes) {
  const CavParameters p = CavParameters::Nominal();
  const Mesh mesh({0.0, 0.2, 0.7, 1.0}, {4, 6, 3}, true);
  const CavTranscription t(p, mesh);
  const int m = mesh.NumNodes();  // 14
  EXPECT_EQ(m, 14);
  EXPECT_EQ(t.NumVariables(), 10 * m + 1 + 8 * 3);
  EXPECT_EQ(t.NumConstraints(), 8 * (5 + 7 + 4) + 4 * m + 2);
  // The weights integrate a linear function of time exactly: sum W_k = 2.
  double sum = 0.0, first = 0.0;
  const Eigen::VectorXd tau = NodeTaus(mesh);
  for (int k = 0; k < m; ++k) {
    sum += t.NodeWeight(k);
    first += t.NodeWeight(k) * tau(k);
  }
  EXPECT_NEAR(sum, 2.0, 1e-14);
  EXPECT_NEAR(first, 0.0, 1e-14);
  Eigen::VectorXd lo, up, glo, gup;
  t.Bounds(&lo, &up, &glo, &gup);
  for (int v = t.TfIndex() + 1; v < t.NumVariables(); ++v) {
    EXPECT_TRUE(std::isinf(lo(v)) && std::isinf(up(v))) << "zero mode " << v << " is free";
  }
}

// The segmented defects and the error estimate on a known solution of the
// dynamics (an accurate RK4 flight at fixed alpha and sigma): as segments of
// degree 4 are halved, the defects per unit time fall like h^4 (the
// derivative of a degree-4 interpolant) and the estimate like h^5.
// 200 s of an accurate RK4 flight from the nominal start at fixed alpha
// 0.25 rad and sigma -0.3 rad, sampled every 1e-3 s (the samples are joined
// by lines: that error stays far below the meshes' here).
PropagationResult KnownFlight(const CavParameters& p) {
  State<double> x0{};
  for (int i = 0; i < 3; ++i) {
    x0[i] = p.r0(i);
    x0[3 + i] = p.v0(i);
  }
  x0[kAlpha] = 0.25;
  x0[kSigma] = -0.3;
  PropagationOptions env;
  env.step = 1e-3;
  env.sample_interval = 1e-3;
  env.max_time = 200.0;
  return PropagateToImpact(
      p, x0, 0.0, [](double, const State<double>&) { return Control<double>{0.0, 0.0}; }, env);
}

TEST(SegmentedTranscription, DefectsAndEstimateConvergeOnAKnownSolution) {
  CavParameters p = CavParameters::Nominal();
  const PropagationResult flight = KnownFlight(p);
  ASSERT_TRUE(flight.samples);
  const SampledTrajectory& known = *flight.samples;
  ASSERT_NEAR(known.FinalTime(), 200.0, 1e-6);

  // Halvings from 8 to 128 segments: the observed order over the whole
  // range, and no halving below order 3 (the flight's own time scales make
  // single halvings bumpy: 3.2 to 3.9 for the defects here).
  std::vector<double> defects, estimates;
  for (int k : {8, 16, 32, 64, 128}) {
    const Mesh mesh = Mesh::Uniform(k, 4 * k + 1, true);
    const CavTranscription t(p, mesh);
    const Eigen::VectorXd z = t.Sample(known);
    Eigen::VectorXd g;
    t.Constraints(z, &g);
    double defect = 0.0;
    for (int s = 0; s < k; ++s) {
      const double hs = 0.5 * z(t.TfIndex()) * mesh.Fraction(s);
      for (int j = 0; j <= 4; ++j)
        for (int i = 0; i < 6; ++i) defect = std::max(defect, std::abs(g(t.DefectRow(s, j, i))) / hs);
    }
    double estimate = 0.0;
    for (double e : EstimateMeshError(t, z)) estimate = std::max(estimate, e);
    if (!defects.empty()) {
      EXPECT_GT(std::log2(defects.back() / defect), 3.0) << k << " segments";
      EXPECT_GT(std::log2(estimates.back() / estimate), 4.0) << k << " segments";
    }
    defects.push_back(defect);
    estimates.push_back(estimate);
  }
  EXPECT_GT(std::log2(defects.front() / defects.back()) / 4, 3.5);      // order N = 4
  EXPECT_GT(std::log2(estimates.front() / estimates.back()) / 4, 4.5);  // order N + 1 = 5
  EXPECT_LT(estimates.back(), 1e-10);
}

// The estimate's size, not only its order (issue 33: scaled by 0.1 it
// passed every mesh test while a heat-limited case missed by 583 m): on the
// known flight sampled at each segment's nodes, the estimate is the actual
// difference between the segment's polynomial and the true flight at the
// N + 2 points where it is measured, relative as the estimate is, within
// 15 % (measured: 0.93 to 1.07 over 12 segments whose errors span 4e-4 to
// 4e-11).
TEST(SegmentedTranscription, EstimateIsTheActualErrorOfEachSegment) {
  const CavParameters p = CavParameters::Nominal();
  const PropagationResult flight = KnownFlight(p);
  ASSERT_TRUE(flight.samples);
  for (int k : {4, 8}) {
    const Mesh mesh = Mesh::Uniform(k, 4 * k + 1, true);
    std::vector<int> finer(k, 5);  // the same segments at degree N + 1: the estimate's points
    const Mesh fine_mesh(mesh.breaks(), finer, true);
    const CavTranscription t(p, mesh), fine(p, fine_mesh);
    const Eigen::VectorXd z = t.Sample(*flight.samples), truth = fine.Sample(*flight.samples);
    const std::vector<double> estimate = EstimateMeshError(t, z);
    for (int s = 0; s < k; ++s) {
      Eigen::MatrixXd nodes(5, kStateDim);
      for (int j = 0; j <= 4; ++j)
        for (int i = 0; i < kStateDim; ++i) nodes(j, i) = z(t.Var(mesh.Offset(s) + j, i));
      const BarycentricInterpolant poly(t.Grid(s).tau, nodes);
      Eigen::MatrixXd x(6, kStateDim), xt(6, kStateDim);
      for (int l = 0; l <= 5; ++l) {
        x.row(l) = poly(fine.Grid(s).tau(l)).transpose();
        for (int i = 0; i < kStateDim; ++i) xt(l, i) = truth(fine.Var(fine_mesh.Offset(s) + l, i));
      }
      double actual = 0.0;
      for (int i = 0; i < kStateDim; ++i)
        actual = std::max(actual, (xt.col(i) - x.col(i)).cwiseAbs().maxCoeff() /
                                      (1.0 + x.col(i).cwiseAbs().maxCoeff()));
      ASSERT_GT(actual, 1e-11) << "segment " << s << ": too small to compare";
      EXPECT_NEAR(estimate[s] / actual, 1.0, 0.15)
          << k << " segments, segment " << s << ": estimate " << estimate[s] << ", actual " << actual;
    }
  }
}

TEST(LglIntegrationMatrix, IntegratesPolynomialsOfItsDegreeExactly) {
  const int n = 6;
  const LglGrid g = MakeLglGrid(n);
  const Eigen::MatrixXd integrate = LglIntegrationMatrix(n);
  Eigen::VectorXd f(n + 1);
  for (int k = 0; k <= n; ++k) f(k) = 1 + 2 * g.tau(k) - 3 * std::pow(g.tau(k), 5) + std::pow(g.tau(k), 6);
  const Eigen::VectorXd F = integrate * f;
  for (int k = 0; k <= n; ++k) {
    const double x = g.tau(k);
    auto prim = [](double y) { return y + y * y - 0.5 * std::pow(y, 6) + std::pow(y, 7) / 7; };
    EXPECT_NEAR(F(k), prim(x) - prim(-1.0), 1e-13);
  }
}

MeshRefinement::Options Rule() {
  MeshRefinement::Options o;
  o.tolerance = 1e-6;
  o.min_degree = 4;
  o.max_degree = 10;
  return o;
}

TEST(RefineMesh, KeepsRaisesOrSplitsEachSegment) {
  const Mesh m({0.0, 0.5, 0.75, 1.0}, {6, 6, 9}, true);
  // Within tolerance: kept. e/tol = 100 on 7 nodes: P = ceil(ln 100 / ln 7) = 3,
  // 6 + 3 <= 10: degree 9. e/tol = 1e4 on 10 nodes: P = 4, 13 > 10: split in
  // max(ceil(14 / 5), 2) = 3 segments of degree 4.
  const Mesh r = RefineMesh(m, {1e-7, 1e-4, 1e-2}, Rule());
  EXPECT_EQ(r.degrees(), (std::vector<int>{6, 9, 4, 4, 4}));
  EXPECT_EQ(r.Break(1), 0.5);
  EXPECT_EQ(r.Break(2), 0.75);
  EXPECT_NEAR(r.Break(3), 0.75 + 0.25 / 3, 1e-15);
  EXPECT_TRUE(r.zero_mode());
  EXPECT_EQ(RefineMesh(m, {1e-7, 1e-7, 1e-6}, Rule()), m);
  // A NaN estimate (no usable solution) refines too.
  EXPECT_GT(RefineMesh(m, {NAN, 1e-7, 1e-7}, Rule()).NumNodes(), m.NumNodes());
}

TEST(RefineMesh, PutsABreakAtTheResidualPeak) {
  const Mesh m({0.0, 0.5, 1.0}, {9, 9}, true);
  // P = ceil(ln 2 / ln 10) = 1 and 9 + 1 > 9: segment 1 splits in
  // ceil(11 / 5) = 3 around local tau 0.2, i.e. 0.5 + 0.25 * 1.2 = 0.8: two
  // pieces on the left (0.6 of its length), one on the right.
  const std::vector<double> peaks = {0.0, 0.2};
  MeshRefinement::Options o = Rule();
  o.max_degree = 9;
  const Mesh s = RefineMesh(m, {1e-7, 2e-6}, o, &peaks);
  ASSERT_EQ(s.NumSegments(), 4);
  EXPECT_NEAR(s.Break(2), 0.65, 1e-15);
  EXPECT_NEAR(s.Break(3), 0.8, 1e-15);
  // Near the segment's end the peak is ignored: even thirds.
  const std::vector<double> edge = {0.0, 0.95};
  EXPECT_NEAR(RefineMesh(m, {1e-7, 2e-6}, o, &edge).Break(2), 0.5 + 0.5 / 3, 1e-15);
}

}  // namespace
}  // namespace cavopt
