#include "core/aero_scale_estimator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace cavopt {
namespace {

// A state in the flight envelope: 10-60 km, 1.5-7 km/s, any heading and
// flight-path angle within +/-30 deg, alpha 2-20 deg, any bank.
State<double> RandomState(std::mt19937& rng, const ModelConstants& c) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double lat = (u(rng) - 0.5) * 1.2, lon = u(rng) * 6.28;
  const Eigen::Vector3d up(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  const Eigen::Vector3d east = Eigen::Vector3d::UnitZ().cross(up).normalized();
  const Eigen::Vector3d north = up.cross(east);
  const double heading = u(rng) * 6.28, gamma = (u(rng) - 0.5) * 1.05;
  const double speed = 1500.0 + 5500.0 * u(rng);
  const Eigen::Vector3d r = (c.re + 10e3 + 50e3 * u(rng)) * up;
  const Eigen::Vector3d v =
      speed * (std::cos(gamma) * (std::cos(heading) * north + std::sin(heading) * east) + std::sin(gamma) * up);
  return {r.x(), r.y(), r.z(), v.x(), v.y(), v.z(), (2.0 + 18.0 * u(rng)) * M_PI / 180.0,
          (u(rng) - 0.5) * 6.28};
}

// The planner's model with the scales the dispersion implies flies exactly
// as the dispersed vehicle: the same state derivative everywhere, mass
// included (the dynamics see rho / m only).
TEST(AeroScaleEstimator, TheScaledModelFliesAsTheDispersedVehicle) {
  const CavParameters nominal = CavParameters::Nominal();
  const Dispersion d{.mass_scale = 0.987, .lift_scale = 0.983, .density_scale = 0.904};
  const AeroScales s{.drag = d.density_scale / d.mass_scale,
                     .lift = d.lift_scale * d.density_scale / d.mass_scale};
  const CavParameters planner = WithAeroScales(nominal, s);
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const State<double> x = RandomState(rng, nominal.model);
    const Control<double> u{0.01, -0.02};
    const State<double> truth = StateDerivative(x, u, nominal.model, d);
    const State<double> planned = StateDerivative(x, u, planner.model);
    for (int k = kVx; k <= kVz; ++k) EXPECT_NEAR(planned[k], truth[k], 1e-12 * 50.0) << i << " " << k;
  }
  // The polar's shape is kept: the same alpha of best L/D, L/D scaled.
  EXPECT_NEAR(planner.model.AlphaHat(), nominal.model.AlphaHat(), 1e-15);
  EXPECT_NEAR(planner.model.LdMax() / nominal.model.LdMax(), s.lift / s.drag, 1e-14);
  // ... and the planner's q is the true one's when the mass is right.
  EXPECT_NEAR(planner.model.rho0 / nominal.model.rho0, s.drag, 1e-15);
}

// The filter: each sample closes 1 - exp(-dt / tau) of the gap to its ratio,
// so the estimate converges to the true scales; no lift is sampled at
// alpha = 0.
TEST(AeroScaleEstimator, TheFilterConvergesToTheSensedScales) {
  const ModelConstants c;
  const Dispersion d{.mass_scale = 1.01, .lift_scale = 1.02, .density_scale = 1.05};
  const double drag = d.density_scale / d.mass_scale, lift = d.lift_scale * drag;
  std::mt19937 rng(11);
  AeroScaleFilter f(10.0);
  State<double> x = RandomState(rng, c);
  f.Update(x, SensedAeroAcceleration(x, c, d), c, 10.0);
  EXPECT_NEAR(f.estimate().drag, 1.0 + (drag - 1.0) * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(f.estimate().lift, 1.0 + (lift - 1.0) * (1.0 - std::exp(-1.0)), 1e-12);
  for (int i = 0; i < 300; ++i) {
    x = RandomState(rng, c);
    f.Update(x, SensedAeroAcceleration(x, c, d), c, 1.0);
  }
  EXPECT_NEAR(f.estimate().drag, drag, 1e-12);
  EXPECT_NEAR(f.estimate().lift, lift, 1e-12);
  EXPECT_EQ(f.samples(), 301);
  // At alpha = 0 there is no lift to measure: the lift estimate stays.
  AeroScaleFilter g(1.0);
  x[kAlpha] = 0.0;
  g.Update(x, SensedAeroAcceleration(x, c, d), c, 1.0);
  EXPECT_EQ(g.estimate().lift, 1.0);
  EXPECT_NE(g.estimate().drag, 1.0);
  // In vacuum neither is sampled.
  AeroScaleFilter h(1.0);
  State<double> high = x;
  for (int k = kX; k <= kZ; ++k) high[k] *= 1.2;
  h.Update(high, SensedAeroAcceleration(high, c, d), c, 1.0);
  EXPECT_EQ(h.samples(), 0);
  EXPECT_EQ(h.estimate().drag, 1.0);
}

}  // namespace
}  // namespace cavopt
