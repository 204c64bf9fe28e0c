#include "core/rk4_propagator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cavopt {
namespace {

State<double> Entry(const CavParameters& p) {
  return {p.r0(0), p.r0(1), p.r0(2), p.v0(0), p.v0(1), p.v0(2), p.model.AlphaHat(), -1.2};
}

// Fourth order: halving h divides the error at a fixed time by ~16.
TEST(Rk4, IsFourthOrder) {
  const CavParameters p;
  const ControlLaw law = [](double t, const State<double>&) {
    return Control<double>{0.0, 0.01 * std::cos(0.05 * t)};
  };
  auto run = [&](double h) {
    State<double> x = Entry(p);
    const int n = static_cast<int>(std::lround(40.0 / h));
    for (int i = 0; i < n; ++i) x = Rk4Step(x, i * h, h, p.model, law, {});
    return x;
  };
  const State<double> ref = run(0.0625), a = run(2.0), b = run(1.0);
  const double ea = std::abs(a[kX] - ref[kX]) + std::abs(a[kVy] - ref[kVy]);
  const double eb = std::abs(b[kX] - ref[kX]) + std::abs(b[kVy] - ref[kVy]);
  EXPECT_GT(ea / eb, 12.0);
  EXPECT_LT(ea / eb, 20.0);
}

TEST(Rk4, FindsImpactAtZeroAltitude) {
  const CavParameters p;
  const ControlLaw law = [](double, const State<double>&) { return Control<double>{0, 0}; };
  State<double> x = Entry(p);
  x[kSigma] = M_PI;  // lift down: a quick dive
  PropagationOptions o;
  o.step = 0.5;
  const PropagationResult r = PropagateToImpact(p, x, 0.0, law, o);
  ASSERT_TRUE(r.impacted);
  const double alt = std::sqrt(r.final_state[0] * r.final_state[0] +
                               r.final_state[1] * r.final_state[1]) - p.model.re;
  EXPECT_NEAR(alt, 0.0, 1e-6);
  EXPECT_GT(r.impact_time, 10.0);
  ASSERT_TRUE(r.samples);
  EXPECT_DOUBLE_EQ(r.samples->FinalTime(), r.impact_time);
}

// The control law of a solution: interpolated up to tf; past it the final
// rates are held, and alpha stops at its bounds instead of winding on.
TEST(InterpolatedControl, HoldsTheFinalRatesPastTfWithAlphaBounded) {
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(3, kNodeDim);
  values.col(kStateDim) << 0.01, 0.02, 0.05;      // u_alpha
  values.col(kStateDim + 1) << -0.1, 0.0, 0.1;    // u_sigma
  const LglTrajectory sol(Mesh::Single(2), 100.0, values);  // LGL N = 2: tau = -1, 0, 1
  const double amin = 0.0, amax = 0.4;
  const ControlLaw law = InterpolatedControl(sol, amin, amax);
  State<double> x{};
  x[kAlpha] = 0.2;
  EXPECT_NEAR(law(50.0, x)[0], 0.02, 1e-12);  // the middle node
  EXPECT_NEAR(law(50.0, x)[1], 0.0, 1e-12);
  EXPECT_NEAR(law(300.0, x)[0], 0.05, 1e-12);  // held past tf
  EXPECT_NEAR(law(300.0, x)[1], 0.1, 1e-12);
  x[kAlpha] = amax;  // at its upper bound: a positive rate stops, sigma rolls on
  EXPECT_EQ(law(300.0, x)[0], 0.0);
  EXPECT_NEAR(law(300.0, x)[1], 0.1, 1e-12);
  x[kAlpha] = amax;  // before tf the solution's own rates apply as they are
  EXPECT_NEAR(law(100.0, x)[0], 0.05, 1e-12);
}

TEST(PropagationOptions, Validate) {
  PropagationOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.step = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("step"), std::string::npos);
}

}  // namespace
}  // namespace cavopt
