#include "core/lgl.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cavopt {
namespace {

// A random polynomial of degree `deg` and its derivative, by Horner.
struct Poly {
  Eigen::VectorXd c;
  double operator()(double t) const {
    double v = 0;
    for (int i = static_cast<int>(c.size()) - 1; i >= 0; --i) v = v * t + c(i);
    return v;
  }
  double Deriv(double t) const {
    double v = 0;
    for (int i = static_cast<int>(c.size()) - 1; i >= 1; --i) v = v * t + i * c(i);
    return v;
  }
  double Integral() const {  // over [-1, 1]
    double s = 0;
    for (int i = 0; i < c.size(); i += 2) s += 2.0 * c(i) / (i + 1);
    return s;
  }
};

Poly RandomPoly(int deg, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Poly p{Eigen::VectorXd(deg + 1)};
  for (int i = 0; i <= deg; ++i) p.c(i) = u(rng);
  return p;
}

class LglDegrees : public ::testing::TestWithParam<int> {};

TEST_P(LglDegrees, NodesAreEndpointsAndRootsOfLegendreDerivative) {
  const int n = GetParam();
  const LglGrid g = MakeLglGrid(n);
  ASSERT_EQ(g.NumNodes(), n + 1);
  EXPECT_EQ(g.tau(0), -1.0);
  EXPECT_EQ(g.tau(n), 1.0);
  for (int k = 1; k < n; ++k) {
    EXPECT_LT(g.tau(k - 1), g.tau(k));
    // (1 - t^2) L'_N(t) = N (L_{N-1}(t) - t L_N(t)) vanishes at interior nodes.
    const double r = n * (LegendreP(n - 1, g.tau(k)) - g.tau(k) * LegendreP(n, g.tau(k)));
    EXPECT_NEAR(r, 0.0, 1e-12) << "node " << k;
    EXPECT_NEAR(g.tau(k), -g.tau(n - k), 1e-14);  // symmetric
  }
}

TEST_P(LglDegrees, DifferentiationMatrixIsExactUpToDegreeN) {
  const int n = GetParam();
  const LglGrid g = MakeLglGrid(n);
  std::mt19937 rng(n);
  for (int deg : {0, 1, n / 2, n}) {
    const Poly p = RandomPoly(deg, rng);
    Eigen::VectorXd f(n + 1), df(n + 1);
    for (int k = 0; k <= n; ++k) {
      f(k) = p(g.tau(k));
      df(k) = p.Deriv(g.tau(k));
    }
    const double scale = 1.0 + df.cwiseAbs().maxCoeff();
    EXPECT_LT((g.d * f - df).cwiseAbs().maxCoeff() / scale, 1e-12 * n * n / 10.0 + 1e-13)
        << "degree " << deg;
  }
}

TEST_P(LglDegrees, WeightsIntegrateUpToDegree2NMinus1) {
  const int n = GetParam();
  const LglGrid g = MakeLglGrid(n);
  EXPECT_NEAR(g.weights.sum(), 2.0, 1e-13);
  std::mt19937 rng(7 * n);
  for (int deg : {1, n, 2 * n - 1}) {
    const Poly p = RandomPoly(deg, rng);
    double q = 0;
    for (int k = 0; k <= n; ++k) q += g.weights(k) * p(g.tau(k));
    EXPECT_NEAR(q, p.Integral(), 1e-12) << "degree " << deg;
  }
  // Degree 2N is NOT integrated exactly: sum w L_N^2 = 2/N, not 2/(2N+1).
  double q = 0;
  for (int k = 0; k <= n; ++k) q += g.weights(k) * g.legendre(k) * g.legendre(k);
  EXPECT_NEAR(q, 2.0 / n, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Degrees, LglDegrees, ::testing::Values(2, 5, 24, 49, 99, 200));

TEST(Lgl, SpecDiagonalEntries) {
  const LglGrid g = MakeLglGrid(10);
  EXPECT_DOUBLE_EQ(g.d(0, 0), -10 * 11 / 4.0);
  EXPECT_DOUBLE_EQ(g.d(10, 10), 10 * 11 / 4.0);
  for (int k = 1; k < 10; ++k) EXPECT_EQ(g.d(k, k), 0.0);
  // Rows differentiate constants to zero.
  EXPECT_LT(g.d.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Lgl, RejectsDegreeZero) { EXPECT_THROW(MakeLglGrid(0), std::invalid_argument); }

}  // namespace
}  // namespace cavopt
