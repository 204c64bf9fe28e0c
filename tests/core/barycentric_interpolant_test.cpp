#include "core/barycentric_interpolant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/lgl.hpp"

namespace cavopt {
namespace {

TEST(BarycentricInterpolant, ReproducesPolynomialsOfNodeDegree) {
  for (int n : {5, 40, 150}) {
    const LglGrid g = MakeLglGrid(n);
    Eigen::MatrixXd v(n + 1, 2);
    auto f0 = [n](double t) { return std::pow(t, n) - 0.5 * t + 2.0; };
    auto f1 = [](double t) { return std::sin(3 * t); };
    for (int k = 0; k <= n; ++k) v.row(k) << f0(g.tau(k)), f1(g.tau(k));
    const BarycentricInterpolant p(g.tau, v);
    for (double t : {-0.999, -0.3, 0.0123, 0.77, 1.0}) {
      EXPECT_NEAR(p(t)(0), f0(t), 1e-12) << "n=" << n << " t=" << t;
      if (n >= 40) {
        EXPECT_NEAR(p.Component(t, 1), f1(t), 1e-12);
      }
    }
    // At a node it returns the node value exactly.
    EXPECT_EQ(p(g.tau(3))(1), v(3, 1));
  }
}

// Evaluate (the RK4 hot loop's one-pass form) is the same polynomial as
// operator(), to rounding, on every size it handles in place and on one it
// hands to operator() (more than 512 nodes), and exact at a node.
TEST(BarycentricInterpolant, EvaluateAgreesWithTheVectorForm) {
  for (int n : {1, 7, 100, 600}) {
    const LglGrid g = MakeLglGrid(n);
    Eigen::MatrixXd v(n + 1, 3);
    for (int k = 0; k <= n; ++k)
      v.row(k) << std::cos(4 * g.tau(k)), 1e3 * g.tau(k) * g.tau(k), -2.0 + std::exp(g.tau(k));
    const BarycentricInterpolant p(g.tau, v);
    double out[3];
    for (double t : {-1.0, -0.61, -1e-9, 0.25, 0.9999, 1.0}) {
      p.Evaluate(t, out);
      const Eigen::VectorXd ref = p(t);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(out[c], ref(c), 1e-13 * (1 + std::abs(ref(c)))) << "n=" << n << " t=" << t;
    }
    p.Evaluate(g.tau(n / 2), out);
    EXPECT_EQ(out[2], v(n / 2, 2));
  }
}

TEST(BarycentricInterpolant, RejectsRepeatedNodes) {
  Eigen::VectorXd x(3);
  x << 0, 1, 1;
  EXPECT_THROW(BarycentricInterpolant(x, Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  EXPECT_THROW(BarycentricInterpolant(x, Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace cavopt
