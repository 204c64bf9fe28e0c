#include "core/cav_transcription.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <set>

namespace cavopt {
namespace {

// A random point near a flyable trajectory (so that every function is
// smooth there): states around the entry/target, positive speed and alpha.
Eigen::VectorXd RandomPoint(const CavTranscription& t, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd z(t.NumVariables());
  const double dr = 1.0 / 6378.145;  // 1 km in canonical units
  for (int k = 0; k < t.NumNodes(); ++k) {
    const double s = static_cast<double>(k) / (t.NumNodes() - 1);
    const double ang = 0.44 * s;
    const double r = 1.0058 - 0.0058 * s + 5 * dr * u(rng);
    z(t.Var(k, 0)) = r * std::cos(ang);
    z(t.Var(k, 1)) = r * std::sin(ang);
    z(t.Var(k, 2)) = 20 * dr * u(rng);
    const double v = 0.9 - 0.7 * s;
    z(t.Var(k, 3)) = -v * std::sin(ang) + 0.01 * u(rng);
    z(t.Var(k, 4)) = v * std::cos(ang) + 0.01 * u(rng);
    z(t.Var(k, 5)) = 0.02 * u(rng);
    z(t.Var(k, kAlpha)) = 0.2 + 0.1 * u(rng);
    z(t.Var(k, kSigma)) = 2.0 * u(rng);
    z(t.Var(k, 8)) = 5 * u(rng);
    z(t.Var(k, 9)) = 20 * u(rng);
  }
  z(t.TfIndex()) = 0.8 + 0.1 * u(rng);
  for (int v = t.TfIndex() + 1; v < t.NumVariables(); ++v) z(v) = 1e-3 * u(rng);  // zero modes
  return z;
}

// Fourth-order central difference of a vector function along variable i. The
// density scale height is 1/922 of Re, so the functions vary on a 1e-3 scale
// in position: a two-point difference has truncation errors of ~1e-6 there,
// and a smaller step loses to roundoff (the rows carry D x terms of ~10).
template <class F>
Eigen::VectorXd FivePoint(const Eigen::VectorXd& z, int i, const F& f) {
  const bool position = i % kNodeDim < 3;  // the 1/922 scale lives there
  const double h = (position ? 1e-5 : 1e-4) * std::max(1.0, std::abs(z(i)));
  auto at = [&](double s) {
    Eigen::VectorXd x = z;
    x(i) += s * h;
    return f(x);
  };
  return (at(-2) - 8.0 * at(-1) + 8.0 * at(1) - at(2)) / (12.0 * h);
}

// The thesis's single segment (N = 6), three uneven segments with the zero
// mode, and two without it: every row and variable kind of the transcription;
// the closest-approach problem's miss term (CavParameters::
// target_miss_weight) on one and on three segments; and the lowest-heat-load
// problem's heat term (heat_load_weight) on one and on three segments.
struct DerivativeCase {
  Mesh mesh;
  double miss_weight = 0.0;
  double heat_weight = 0.0;
};

std::string DerivativeCaseName(size_t index) {
  const std::vector<std::string> names = {"Single", "ThreeSegmentsZeroMode", "TwoSegments",
                                          "SingleClosestApproach", "ThreeSegmentsClosestApproach",
                                          "SingleLowestHeat", "ThreeSegmentsLowestHeat"};
  return names.at(index);
}

class TranscriptionDerivatives : public ::testing::TestWithParam<DerivativeCase> {
 protected:
  TranscriptionDerivatives() : params_(MakeParams()), t_(params_, GetParam().mesh) {}
  static CavParameters MakeParams() {
    CavParameters p;
    p.heat_load_max = 2.0e9;
    p.k3 = 0.7;
    p.target_miss_weight = GetParam().miss_weight;
    p.heat_load_weight = GetParam().heat_weight;
    return p;
  }
  CavParameters params_;
  CavTranscription t_;
};

TEST_P(TranscriptionDerivatives, PatternsAreDuplicateFreeAndHessianIsLower) {
  std::set<std::pair<int, int>> seen;
  const SparsityPattern& j = t_.JacobianPattern();
  for (int e = 0; e < j.NumNonZeros(); ++e) {
    EXPECT_TRUE(seen.insert({j.rows[e], j.cols[e]}).second) << j.rows[e] << "," << j.cols[e];
    EXPECT_LT(j.rows[e], t_.NumConstraints());
    EXPECT_LT(j.cols[e], t_.NumVariables());
  }
  seen.clear();
  const SparsityPattern& h = t_.HessianPattern();
  for (int e = 0; e < h.NumNonZeros(); ++e) {
    EXPECT_GE(h.rows[e], h.cols[e]);
    EXPECT_TRUE(seen.insert({h.rows[e], h.cols[e]}).second);
  }
}

TEST_P(TranscriptionDerivatives, CostGradientMatchesFiniteDifferences) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd z = RandomPoint(t_, rng);
    Eigen::VectorXd g;
    t_.CostGradient(z, &g);
    for (int i = 0; i < z.size(); ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(z(i)));
      Eigen::VectorXd a = z, b = z;
      a(i) += h;
      b(i) -= h;
      const double fd = (t_.Cost(a) - t_.Cost(b)) / (2 * h);
      EXPECT_NEAR(g(i), fd, 1e-6 * (1 + std::abs(fd))) << "var " << i;
    }
  }
}

TEST_P(TranscriptionDerivatives, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  const SparsityPattern& p = t_.JacobianPattern();
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd z = RandomPoint(t_, rng);
    std::vector<double> v(p.NumNonZeros());
    t_.JacobianValues(z, v.data());
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(t_.NumConstraints(), t_.NumVariables());
    for (int e = 0; e < p.NumNonZeros(); ++e) jac(p.rows[e], p.cols[e]) = v[e];
    for (int i = 0; i < z.size(); ++i) {
      const Eigen::VectorXd fd = FivePoint(z, i, [this](const Eigen::VectorXd& x) {
        Eigen::VectorXd g;
        t_.Constraints(x, &g);
        return g;
      });
      for (int r = 0; r < fd.size(); ++r)
        ASSERT_NEAR(jac(r, i), fd(r), 1e-6 * (1 + std::abs(fd(r))))
            << "row " << r << " var " << i << " trial " << trial;
    }
  }
}

TEST_P(TranscriptionDerivatives, HessianOfLagrangianMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  const SparsityPattern& p = t_.HessianPattern();
  const SparsityPattern& jp = t_.JacobianPattern();
  for (int trial = 0; trial < 2; ++trial) {
    const Eigen::VectorXd z = RandomPoint(t_, rng);
    Eigen::VectorXd lambda(t_.NumConstraints());
    for (int i = 0; i < lambda.size(); ++i) lambda(i) = n(rng);
    const double sigma = 0.7;
    std::vector<double> hv(p.NumNonZeros());
    t_.HessianValues(z, sigma, lambda, hv.data());
    Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(z.size(), z.size());
    for (int e = 0; e < p.NumNonZeros(); ++e) {
      hess(p.rows[e], p.cols[e]) += hv[e];
      if (p.rows[e] != p.cols[e]) hess(p.cols[e], p.rows[e]) += hv[e];
    }
    // Gradient of the Lagrangian from the (separately verified) first derivatives.
    auto grad_lag = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd g;
      t_.CostGradient(x, &g);
      g *= sigma;
      std::vector<double> jv(jp.NumNonZeros());
      t_.JacobianValues(x, jv.data());
      for (int e = 0; e < jp.NumNonZeros(); ++e) g(jp.cols[e]) += lambda(jp.rows[e]) * jv[e];
      return g;
    };
    for (int i = 0; i < z.size(); ++i) {
      const Eigen::VectorXd fd = FivePoint(z, i, grad_lag);
      for (int r = 0; r < fd.size(); ++r)
        ASSERT_NEAR(hess(r, i), fd(r), 2e-5 * (1 + std::abs(fd(r))))
            << "entry " << r << "," << i << " trial " << trial;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Meshes, TranscriptionDerivatives,
    ::testing::Values(DerivativeCase{Mesh::Single(6)},
                      DerivativeCase{Mesh({0.0, 0.3, 0.55, 1.0}, {2, 3, 2}, true)},
                      DerivativeCase{Mesh({0.0, 0.4, 1.0}, {3, 2}, false)},
                      DerivativeCase{Mesh::Single(6), 3.0},
                      DerivativeCase{Mesh({0.0, 0.3, 0.55, 1.0}, {2, 3, 2}, true), 3.0},
                      DerivativeCase{Mesh::Single(6), 0.0, 40.0},
                      DerivativeCase{Mesh({0.0, 0.3, 0.55, 1.0}, {2, 3, 2}, true), 0.0, 40.0}),
    [](const auto& info) { return DerivativeCaseName(info.index); });

TEST(CavTranscription, SampleAndDecodeRoundTripInSi) {
  const CavParameters p;
  const CavTranscription t(p, 9);
  Eigen::MatrixXd values(10, kNodeDim);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < kNodeDim; ++j) values(k, j) = 1000.0 * (j + 1) + k;
  const LglTrajectory traj(t.mesh(), 650.0, values);
  const Eigen::VectorXd z = t.Sample(traj);
  EXPECT_NEAR(z(t.TfIndex()) * t.units().time, 650.0, 1e-9);
  const LglTrajectory back = t.Decode(z);
  EXPECT_LT((back.values() - values).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(CavTranscription, BoundsFixTheBoundaryConditions) {
  const CavParameters p;
  const CavTranscription t(p, 9);
  Eigen::VectorXd xl, xu, gl, gu;
  t.Bounds(&xl, &xu, &gl, &gu);
  const int last = t.NumNodes() - 1;
  EXPECT_DOUBLE_EQ(xl(t.Var(0, 0)) * t.units().length, p.r0(0));
  EXPECT_EQ(xl(t.Var(0, 4)), xu(t.Var(0, 4)));
  EXPECT_EQ(xl(t.Var(last, 1)), xu(t.Var(last, 1)));
  EXPECT_EQ(xl(t.Var(last, kAlpha)), 0.0);
  EXPECT_EQ(xu(t.Var(last, kAlpha)), 0.0);
  EXPECT_LT(xl(t.Var(0, kAlpha)), xu(t.Var(0, kAlpha)));  // alpha(t0) free
  EXPECT_NEAR(gl(t.PathRow(last, kPathSpeed)) * t.units().velocity, 1219.0, 1e-9);
  EXPECT_NEAR(gl(t.PathRow(3, kPathQ)) * 1e4, 11970.0, 1e-9);
  EXPECT_DOUBLE_EQ(gl(t.GammaRow()), std::sin(-89.9 * M_PI / 180));
  EXPECT_TRUE(std::isinf(gu(t.HeatRow())));
}

// The closest-approach problem (issue 37's reach check): r(tf) free within
// the position bounds, |r(tf)| held at |rf| by the last node's radius row,
// and w |r(tf) - rf|^2 added to the cost, zero at the target.
TEST(CavTranscription, ClosestApproachFreesTheFinalPositionOnTheTargetSphere) {
  CavParameters p;
  p.target_miss_weight = 50.0;
  const CavTranscription t(p, 9);
  Eigen::VectorXd xl, xu, gl, gu;
  t.Bounds(&xl, &xu, &gl, &gu);
  const int last = t.NumNodes() - 1;
  for (int j = 0; j < 3; ++j) EXPECT_LT(xl(t.Var(last, j)), xu(t.Var(last, j))) << j;
  EXPECT_EQ(xl(t.Var(0, 0)), xu(t.Var(0, 0)));  // the entry stays fixed
  const int radius = t.PathRow(last, kPathRadius);
  EXPECT_EQ(gl(radius), gu(radius));
  EXPECT_NEAR(gl(radius) * t.units().length, p.rf.norm(), 1e-6);
  EXPECT_GT(gu(t.PathRow(last - 1, kPathRadius)), gl(t.PathRow(last - 1, kPathRadius)));
  Eigen::VectorXd z = Eigen::VectorXd::Zero(t.NumVariables());
  for (int j = 0; j < 3; ++j) z(t.Var(last, j)) = p.rf(j) / t.units().length;
  EXPECT_EQ(t.MissCost(z), 0.0);
  z(t.Var(last, 2)) += 0.01;  // 63.8 km off the target
  EXPECT_NEAR(t.MissCost(z), 50.0 * 1e-4, 1e-15);
  // Without the weight the target is a boundary condition and costs nothing.
  EXPECT_EQ(CavTranscription(CavParameters(), 9).MissCost(z), 0.0);
  p.target_miss_weight = -1.0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_EQ(why.rfind("target_miss_weight", 0), 0u) << why;
}

// The lowest-heat-load problem (issue 36's heat check): the heat-load limit
// dropped, and w Q (the heat row's value) added to the cost.
TEST(CavTranscription, LowestHeatLoadPutsTheHeatRowInTheCost) {
  CavParameters p;
  p.heat_load_max = 1.2e9;
  const Eigen::VectorXd z = [&] {
    std::mt19937 rng(4);
    return RandomPoint(CavTranscription(p, 9), rng);
  }();
  Eigen::VectorXd xl, xu, gl, gu, g;
  const CavTranscription limited(p, 9);
  limited.Bounds(&xl, &xu, &gl, &gu);
  EXPECT_DOUBLE_EQ(gu(limited.HeatRow()), 1.2);
  EXPECT_EQ(limited.HeatCost(z), 0.0);
  p.heat_load_weight = 40.0;
  const CavTranscription lowest(p, 9);
  lowest.Bounds(&xl, &xu, &gl, &gu);
  EXPECT_TRUE(std::isinf(gu(lowest.HeatRow())));
  lowest.Constraints(z, &g);
  EXPECT_GT(g(lowest.HeatRow()), 0.0);
  EXPECT_NEAR(lowest.HeatCost(z), 40.0 * g(lowest.HeatRow()), 1e-12 * lowest.HeatCost(z));
  EXPECT_NEAR(lowest.Cost(z) - limited.Cost(z), lowest.HeatCost(z), 1e-12 * lowest.Cost(z));
  p.heat_load_weight = -1.0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_EQ(why.rfind("heat_load_weight", 0), 0u) << why;
}

// The gamma_f window of the guidance's terminal phase: sin gamma(tf) between
// the window's edges, the lower one clipped at -90 deg (sin is not monotone
// past it); none by default.
TEST(CavTranscription, GammaWindowOpensTheTerminalFlightPathAngleRow) {
  CavParameters p;
  Eigen::VectorXd xl, xu, gl, gu;
  p.gamma_f_window = 0.05 * M_PI / 180;
  CavTranscription(p, 9).Bounds(&xl, &xu, &gl, &gu);
  const int row = CavTranscription(p, 9).GammaRow();
  EXPECT_DOUBLE_EQ(gl(row), std::sin(-89.95 * M_PI / 180));
  EXPECT_DOUBLE_EQ(gu(row), std::sin(-89.85 * M_PI / 180));
  p.gamma_f_window = 0.5 * M_PI / 180;
  CavTranscription(p, 9).Bounds(&xl, &xu, &gl, &gu);
  EXPECT_DOUBLE_EQ(gl(row), -1.0);
  EXPECT_DOUBLE_EQ(gu(row), std::sin(-89.4 * M_PI / 180));
  p.gamma_f_window = -0.1;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_EQ(why.rfind("gamma_f_window", 0), 0u) << why;
}

// Guidance re-solves: alpha and sigma held at node 0, the V_f window.
TEST(CavTranscription, GuidanceBoundsHoldInitialControlsAndOpenTheSpeedWindow) {
  CavParameters p;
  p.alpha0 = 0.2;
  p.sigma0 = -1.5;
  p.speed_f_window = 500.0;
  const CavTranscription t(p, 9);
  Eigen::VectorXd xl, xu, gl, gu;
  t.Bounds(&xl, &xu, &gl, &gu);
  EXPECT_EQ(xl(t.Var(0, kAlpha)), 0.2);
  EXPECT_EQ(xu(t.Var(0, kAlpha)), 0.2);
  EXPECT_EQ(xl(t.Var(0, kSigma)), -1.5);
  EXPECT_EQ(xu(t.Var(0, kSigma)), -1.5);
  EXPECT_LT(xl(t.Var(1, kAlpha)), xu(t.Var(1, kAlpha)));  // only node 0
  const int last = t.NumNodes() - 1;
  EXPECT_NEAR(gl(t.PathRow(last, kPathSpeed)) * t.units().velocity, 719.0, 1e-9);
  EXPECT_NEAR(gu(t.PathRow(last, kPathSpeed)) * t.units().velocity, 1719.0, 1e-9);
  std::string why;
  p.speed_f_window = 2000.0;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_EQ(why.rfind("speed_f_window", 0), 0u);
}

// The Hessian node by node in any split (the chunks a solve's threads
// take): the same values, bit for bit, as in one call.
TEST(CavTranscription, TheHessianInChunksIsTheHessianInOneCall) {
  const CavTranscription t(CavParameters{}, Mesh::Uniform(6, 41, true));
  std::mt19937 rng(5);
  const Eigen::VectorXd z = RandomPoint(t, rng);
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(t.NumConstraints(), -0.7, 0.9);
  const int nnz = t.HessianPattern().NumNonZeros();
  std::vector<double> whole(nnz, -1.0), chunks(nnz, -2.0);
  t.HessianValues(z, 0.8, lambda, whole.data());
  // Three uneven chunks, in reverse order (as threads may finish).
  t.HessianValues(z, 0.8, lambda, chunks.data(), [](int n, const std::function<void(int, int)>& body) {
    body(2 * n / 3, n);
    body(n / 5, 2 * n / 3);
    body(0, n / 5);
  });
  ASSERT_TRUE(std::all_of(whole.begin(), whole.end(), [](double v) { return std::isfinite(v); }));
  EXPECT_EQ(whole, chunks);
}

}  // namespace
}  // namespace cavopt
