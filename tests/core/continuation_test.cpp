// Solution transfer between grids (core/continuation.hpp), without solving:
// the primal is the polynomial through the node values, the multipliers are
// carried as densities lambda_k / w_k, and the scalar rows are copied.
#include "core/continuation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/lgl.hpp"

namespace cavopt {
namespace {

constexpr int kRows = CavTranscription::kRowsPerNode;

// A smooth node-value polynomial of degree 3 in tau for column c: near the
// nominal entry so that canonical scaling stays well conditioned.
double Poly(int c, double tau) {
  const double scale[kNodeDim] = {6.4e6, 1e6, 1e5, 100, 7000, 50, 0.2, 1.0, 0.01, 0.02};
  return scale[c] * (1.0 + 0.3 * tau - 0.2 * tau * tau + 0.1 * (c + 1) * tau * tau * tau / kNodeDim);
}

LglTrajectory PolyTrajectory(int nodes, double tf) {
  const LglGrid g = MakeLglGrid(nodes - 1);
  Eigen::MatrixXd v(nodes, kNodeDim);
  for (int k = 0; k < nodes; ++k)
    for (int c = 0; c < kNodeDim; ++c) v(k, c) = Poly(c, g.tau(k));
  return LglTrajectory(g.tau, tf, v);
}

// A density f_j(tau) = 1 + j/10 + tau^2 on every row j of a node.
double Density(int j, double tau) { return 1.0 + 0.1 * j + tau * tau; }

StartPoint WithMultipliers(const CavTranscription& t, const Eigen::VectorXd& x) {
  StartPoint s{x, Eigen::VectorXd(t.NumConstraints()), Eigen::VectorXd(t.NumVariables()),
               Eigen::VectorXd(t.NumVariables())};
  for (int k = 0; k < t.NumNodes(); ++k) {
    const double w = t.grid().weights(k), tau = t.grid().tau(k);
    for (int j = 0; j < kRows; ++j) s.lambda(kRows * k + j) = Density(j, tau) * w;
    for (int j = 0; j < kNodeDim; ++j) {
      s.z_lo(kNodeDim * k + j) = Density(j, tau) * w;
      s.z_up(kNodeDim * k + j) = (tau - 0.5) * w;  // negative on part of the grid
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
  const StartPoint s = WithMultipliers(a, a.Sample(PolyTrajectory(25, 650.0)));
  const StartPoint t = TransferSolution(a, s, b);
  EXPECT_EQ(t.x, s.x);
  EXPECT_EQ(t.lambda, s.lambda);
  EXPECT_EQ(t.z_lo, s.z_lo);
  EXPECT_EQ(t.z_up, s.z_up);
}

class TransferBetween : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(TransferBetween, PolynomialsAndDensitiesArriveExactly) {
  const auto [m_from, m_to] = GetParam();
  const CavParameters p = CavParameters::Nominal();
  const CavTranscription from(p, m_from - 1), to(p, m_to - 1);
  const double tf = 650.0;
  const StartPoint s = WithMultipliers(from, from.Sample(PolyTrajectory(m_from, tf)));
  const StartPoint t = TransferSolution(from, s, to);
  ASSERT_EQ(t.x.size(), to.NumVariables());
  ASSERT_EQ(t.lambda.size(), to.NumConstraints());
  ASSERT_EQ(t.z_lo.size(), to.NumVariables());

  // Primal: a cubic is reproduced at the new nodes, tf is kept.
  const LglTrajectory moved = to.Decode(t.x);
  EXPECT_NEAR(moved.FinalTime(), tf, 1e-9 * tf);
  for (int k = 0; k < m_to; ++k)
    for (int c = 0; c < kNodeDim; ++c) {
      const double want = Poly(c, to.grid().tau(k));
      EXPECT_NEAR(moved.values()(k, c), want, 1e-9 * std::abs(want)) << "node " << k << " col " << c;
    }
  // Duals: the quadratic densities are reproduced, times the new weights.
  for (int k = 0; k < m_to; ++k) {
    const double w = to.grid().weights(k), tau = to.grid().tau(k);
    for (int j = 0; j < kRows; ++j)
      EXPECT_NEAR(t.lambda(kRows * k + j) / w, Density(j, tau), 1e-10) << k << "," << j;
    for (int j = 0; j < kNodeDim; ++j) {
      EXPECT_NEAR(t.z_lo(kNodeDim * k + j) / w, Density(j, tau), 1e-10);
      // Bound multipliers stay non-negative: the negative part is clipped.
      EXPECT_NEAR(t.z_up(kNodeDim * k + j) / w, std::max(tau - 0.5, 0.0), 1e-10);
    }
  }
  // The scalar rows and tf's bound multipliers are carried as they are.
  EXPECT_EQ(t.lambda(to.HeatRow()), 0.125);
  EXPECT_EQ(t.lambda(to.GammaRow()), -3.5);
  EXPECT_EQ(t.z_lo(to.TfIndex()), 0.25);
  EXPECT_EQ(t.z_up(to.TfIndex()), 0.75);
}

INSTANTIATE_TEST_SUITE_P(Grids, TransferBetween,
                         ::testing::Values(std::pair{25, 50}, std::pair{50, 100},
                                           std::pair{50, 25}));

TEST(TransferSolution, PrimalOnlySeedHasNoMultipliers) {
  const CavParameters p = CavParameters::Nominal();
  const CavTranscription from(p, 24), to(p, 49);
  const StartPoint t = TransferSolution(from, {from.Sample(PolyTrajectory(25, 600.0)), {}, {}, {}}, to);
  EXPECT_EQ(t.x.size(), to.NumVariables());
  EXPECT_FALSE(t.HasMultipliers());
}

}  // namespace
}  // namespace cavopt
