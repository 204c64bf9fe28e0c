// Solution transfer between grids (core/continuation.hpp), without solving:
// the primal is the polynomial through the node values, the multipliers are
// carried as densities lambda_k / w_k, and the scalar rows are copied.
#include "core/continuation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/lgl.hpp"

namespace cavopt {
namespace {

// A smooth node-value polynomial of degree 3 in tau for column c: near the
// nominal entry so that canonical scaling stays well conditioned.
double Poly(int c, double tau) {
  const double scale[kNodeDim] = {6.4e6, 1e6, 1e5, 100, 7000, 50, 0.2, 1.0, 0.01, 0.02};
  return scale[c] * (1.0 + 0.3 * tau - 0.2 * tau * tau + 0.1 * (c + 1) * tau * tau * tau / kNodeDim);
}

LglTrajectory PolyTrajectory(const Mesh& mesh, double tf) {
  const Eigen::VectorXd tau = NodeTaus(mesh);
  Eigen::MatrixXd v(mesh.NumNodes(), kNodeDim);
  for (int k = 0; k < mesh.NumNodes(); ++k)
    for (int c = 0; c < kNodeDim; ++c) v(k, c) = Poly(c, tau(k));
  return LglTrajectory(mesh, tf, v);
}

// A density f_j(tau) = 1 + j/10 + tau^2 on every row j of a node.
double Density(int j, double tau) { return 1.0 + 0.1 * j + tau * tau; }

// Multipliers whose densities (multiplier / quadrature weight) are the
// quadratics above: defect rows with their segment's weight, path rows and
// bound multipliers with the node's.
StartPoint WithMultipliers(const CavTranscription& t, const Eigen::VectorXd& x) {
  StartPoint s{x, Eigen::VectorXd::Zero(t.NumConstraints()), Eigen::VectorXd::Zero(t.NumVariables()),
               Eigen::VectorXd::Zero(t.NumVariables())};
  const Mesh& m = t.mesh();
  const Eigen::VectorXd tau = NodeTaus(m);
  for (int seg = 0; seg < m.NumSegments(); ++seg)
    for (int j = 0; j <= m.Degree(seg); ++j) {
      const double w = m.Fraction(seg) * t.Grid(seg).weights(j);
      const double g = m.GlobalTau(seg, t.Grid(seg).tau(j));
      for (int i = 0; i < kStateDim; ++i) s.lambda(t.DefectRow(seg, j, i)) = Density(i, g) * w;
    }
  for (int k = 0; k < t.NumNodes(); ++k) {
    const double w = t.NodeWeight(k);
    for (int p = 0; p < kNumPath; ++p) s.lambda(t.PathRow(k, p)) = Density(kStateDim + p, tau(k)) * w;
    for (int j = 0; j < kNodeDim; ++j) {
      s.z_lo(t.Var(k, j)) = Density(j, tau(k)) * w;
      s.z_up(t.Var(k, j)) = (tau(k) - 0.5) * w;  // negative on part of the grid
    }
  }
  s.lambda(t.HeatRow()) = 0.125;
  s.lambda(t.GammaRow()) = -3.5;
  s.z_lo(t.TfIndex()) = 0.25;
  s.z_up(t.TfIndex()) = 0.75;
  return s;
}

TEST(TransferSolution, SameGridIsCopiedUnchanged) {
  const CavParameters p = CavParameters::Nominal();
  const CavTranscription a(p, 24), b(p, 24);
  const StartPoint s = WithMultipliers(a, a.Sample(PolyTrajectory(a.mesh(), 650.0)));
  const StartPoint t = TransferSolution(a, s, b);
  EXPECT_EQ(t.x, s.x);
  EXPECT_EQ(t.lambda, s.lambda);
  EXPECT_EQ(t.z_lo, s.z_lo);
  EXPECT_EQ(t.z_up, s.z_up);
}

// From and to meshes: one global segment of M nodes is "M"; "K x N" are K
// equal segments of degree N (with the zero mode).
Mesh MeshNamed(const std::string& name) {
  const size_t x = name.find('x');
  if (x == std::string::npos) return Mesh::Single(std::stoi(name) - 1);
  const int k = std::stoi(name.substr(0, x)), n = std::stoi(name.substr(x + 1));
  return Mesh::Uniform(k, k * n + 1, true);
}

class TransferBetween : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(TransferBetween, PolynomialsAndDensitiesArriveExactly) {
  const Mesh mesh_from = MeshNamed(GetParam().first), mesh_to = MeshNamed(GetParam().second);
  const CavParameters p = CavParameters::Nominal();
  const CavTranscription from(p, mesh_from), to(p, mesh_to);
  const double tf = 650.0;
  const StartPoint s = WithMultipliers(from, from.Sample(PolyTrajectory(mesh_from, tf)));
  const StartPoint t = TransferSolution(from, s, to);
  ASSERT_EQ(t.x.size(), to.NumVariables());
  ASSERT_EQ(t.lambda.size(), to.NumConstraints());
  ASSERT_EQ(t.z_lo.size(), to.NumVariables());

  // Primal: a cubic is reproduced at the new nodes, tf is kept, zero modes start at 0.
  const LglTrajectory moved = to.Decode(t.x);
  const Eigen::VectorXd tau = NodeTaus(mesh_to);
  EXPECT_NEAR(moved.FinalTime(), tf, 1e-9 * tf);
  for (int k = 0; k < to.NumNodes(); ++k)
    for (int c = 0; c < kNodeDim; ++c) {
      const double want = Poly(c, tau(k));
      EXPECT_NEAR(moved.values()(k, c), want, 1e-9 * std::abs(want)) << "node " << k << " col " << c;
    }
  for (int v = to.TfIndex() + 1; v < to.NumVariables(); ++v) EXPECT_EQ(t.x(v), 0.0);
  // Duals: the quadratic densities are reproduced, times the new weights.
  for (int seg = 0; seg < mesh_to.NumSegments(); ++seg)
    for (int j = 0; j <= mesh_to.Degree(seg); ++j) {
      const double w = mesh_to.Fraction(seg) * to.Grid(seg).weights(j);
      const double g = mesh_to.GlobalTau(seg, to.Grid(seg).tau(j));
      for (int i = 0; i < kStateDim; ++i)
        EXPECT_NEAR(t.lambda(to.DefectRow(seg, j, i)) / w, Density(i, g), 1e-10) << seg << "," << j;
    }
  for (int k = 0; k < to.NumNodes(); ++k) {
    const double w = to.NodeWeight(k);
    for (int q = 0; q < kNumPath; ++q)
      EXPECT_NEAR(t.lambda(to.PathRow(k, q)) / w, Density(kStateDim + q, tau(k)), 1e-10);
    for (int j = 0; j < kNodeDim; ++j) {
      EXPECT_NEAR(t.z_lo(to.Var(k, j)) / w, Density(j, tau(k)), 1e-10);
      // Bound multipliers stay non-negative: the negative part is clipped.
      EXPECT_NEAR(t.z_up(to.Var(k, j)) / w, std::max(tau(k) - 0.5, 0.0), 1e-10);
    }
  }
  // The scalar rows and tf's bound multipliers are carried as they are.
  EXPECT_EQ(t.lambda(to.HeatRow()), 0.125);
  EXPECT_EQ(t.lambda(to.GammaRow()), -3.5);
  EXPECT_EQ(t.z_lo(to.TfIndex()), 0.25);
  EXPECT_EQ(t.z_up(to.TfIndex()), 0.75);
}

INSTANTIATE_TEST_SUITE_P(
    Grids, TransferBetween,
    ::testing::Values(std::pair<std::string, std::string>{"25", "50"}, std::pair<std::string, std::string>{"50", "100"},
                      std::pair<std::string, std::string>{"50", "25"}, std::pair<std::string, std::string>{"25", "4x6"},
                      std::pair<std::string, std::string>{"4x6", "50"}, std::pair<std::string, std::string>{"3x5", "5x4"}),
    [](const auto& info) { return "M" + info.param.first + "_to_M" + info.param.second; });

TEST(TransferSolution, PrimalOnlySeedHasNoMultipliers) {
  const CavParameters p = CavParameters::Nominal();
  const CavTranscription from(p, 24), to(p, 49);
  const StartPoint t = TransferSolution(from, {from.Sample(PolyTrajectory(from.mesh(), 600.0)), {}, {}, {}}, to);
  EXPECT_EQ(t.x.size(), to.NumVariables());
  EXPECT_FALSE(t.HasMultipliers());
}

}  // namespace
}  // namespace cavopt
