#include "core/cav_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/canonical_units.hpp"
#include "core/rk4_propagator.hpp"

namespace cavopt {
namespace {

TEST(ModelConstants, DerivedValuesOfSpecSection1) {
  const ModelConstants c;
  EXPECT_NEAR(c.CircularSpeed(), 7905.36, 0.01);
  EXPECT_NEAR(c.AlphaHat() * 180 / M_PI, 11.881, 1e-3);
  EXPECT_NEAR(c.LdMax(), 2.411, 1e-3);
  EXPECT_NEAR(CanonicalUnits(c).time, 806.813, 1e-3);
}

TEST(CavParameters, LdMaxRuleKeepsAlphaHat) {
  for (double ld : {2.0, 2.3, 2.5}) {
    CavParameters p;
    const double alpha_hat = p.model.AlphaHat();
    p.SetLdMax(ld);
    EXPECT_NEAR(p.model.LdMax(), ld, 1e-12);
    EXPECT_NEAR(p.model.AlphaHat(), alpha_hat, 1e-12);
  }
}

TEST(CavParameters, ValidationNamesTheField) {
  std::string why;
  EXPECT_TRUE(CavParameters::Nominal().IsValid(&why)) << why;
  CavParameters p;
  p.k2 = -1;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("k2"), std::string::npos);
  p = CavParameters{};
  p.q_min = 2e5;  // above the entry q of 148 kPa
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("q_min"), std::string::npos);
}

State<double> EntryState() {
  const CavParameters p;
  return {p.r0(0), p.r0(1), p.r0(2), p.v0(0), p.v0(1), p.v0(2), 0.2, -0.5};
}

TEST(CavModel, CanonicalDynamicsAreTheSiDynamicsRescaled) {
  const ModelConstants si;
  const CanonicalUnits u(si);
  const ModelConstants cn = u.Scale(si);
  State<double> x = EntryState();
  x[kVz] = 150.0;  // out of plane, so every term is exercised
  const Control<double> uc{0.01, -0.02};
  const State<double> f = StateDerivative(x, uc, si);
  State<double> xc = x;
  for (int i = 0; i < 3; ++i) {
    xc[i] /= u.length;
    xc[3 + i] /= u.velocity;
  }
  const State<double> fc = StateDerivative(xc, Control<double>{uc[0] * u.time, uc[1] * u.time}, cn);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(fc[i] * u.velocity, f[i], 1e-9 * std::abs(f[i]) + 1e-9);
    EXPECT_NEAR(fc[3 + i] * u.accel, f[3 + i], 1e-9 * std::abs(f[3 + i]) + 1e-9);
  }
  EXPECT_NEAR(fc[kAlpha] / u.time, f[kAlpha], 1e-15);
  // Heating and q in canonical units convert back to SI.
  const FlightPoint<double> p = EvaluateFlightPoint(x, si), pc = EvaluateFlightPoint(xc, cn);
  EXPECT_NEAR(pc.q * u.pressure, p.q, 1e-9 * p.q);
  EXPECT_NEAR(HeatRate(pc, cn) * u.heat_flux, HeatRate(p, si), 1e-9 * HeatRate(p, si));
}

TEST(CavModel, LiftIsNormalToVelocityAndSigmaZeroIsUp) {
  const ModelConstants c;
  State<double> x = EntryState();
  x[kSigma] = 0.0;
  const FlightPoint<double> p = EvaluateFlightPoint(x, c);
  EXPECT_NEAR(Dot(p.lift_vec, Velocity(x)), 0.0, 1e-6 * p.lift * 7000);
  // Entry is horizontal at (R, 0, 0): "up" lift points along +x.
  EXPECT_GT(p.lift_vec.x, 0.99 * p.lift);
  EXPECT_NEAR(p.drag_vec.y, -p.drag, 1e-9 * p.drag);
  EXPECT_NEAR(SensedAcceleration(p, c), std::hypot(p.lift, p.drag) / c.mass, 1e-12);
}

// With the atmosphere off, the rotating-frame Jacobi integral
// C = V^2/2 - mu/|r| - Omega^2 (x^2 + y^2)/2 is a constant of the motion.
TEST(CavModel, JacobiIntegralIsConservedByRk4WithoutAtmosphere) {
  CavParameters p;
  p.model.rho0 = 0.0;
  State<double> x = EntryState();
  x[kVz] = 900.0;
  x[kX] += 150e3;  // above ground all the way
  const ModelConstants& c = p.model;
  auto jacobi = [&c](const State<double>& s) {
    const double v2 = s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
    const double r = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    return 0.5 * v2 - c.mu / r - 0.5 * c.omega * c.omega * (s[0] * s[0] + s[1] * s[1]);
  };
  const double c0 = jacobi(x);
  const ControlLaw none = [](double, const State<double>&) { return Control<double>{0, 0}; };
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    x = Rk4Step(x, i * 1.0, 1.0, c, none, {});
    worst = std::max(worst, std::abs(jacobi(x) - c0) / std::abs(c0));
  }
  EXPECT_LT(worst, 1e-9);
  // And the integral is not trivially constant: the energy alone changes.
  EXPECT_GT(std::abs(0.5 * (x[3] * x[3] + x[4] * x[4] + x[5] * x[5]) - 0.5 * 7137.9 * 7137.9 -
                     0.5 * 900.0 * 900.0),
            1e3);
}

}  // namespace
}  // namespace cavopt

namespace cavopt {
namespace {

// The aerodynamics and heating against values computed by hand (Python,
// from spec §1-§2 with its constants) at one point: 40 km above the
// equator, 6000 m/s due east, alpha = 10 deg. The derivative tests check the
// code against itself; these check the formulas (the 3.15 of the heating
// law, the squared C_L of the polar, the direction of lift and drag).
TEST(CavModel, AerodynamicsAndHeatingMatchHandComputedValues) {
  const ModelConstants c;
  State<double> x{};
  x[kX] = c.re + 40000.0;
  x[kVy] = 6000.0;
  x[kAlpha] = 10.0 * M_PI / 180.0;
  const FlightPoint<double> p = EvaluateFlightPoint(x, c);
  auto near = [](double got, double want) { EXPECT_NEAR(got, want, 1e-12 * std::abs(want)); };
  near(c.CircularSpeed(), 7905.356380163582);  // sqrt(mu / Re) [m/s]
  near(p.rho, 0.0037634387154999492);          // rho0 exp(-h / H) [kg/m^3]
  near(p.q, 67741.89687899909);                // rho V^2 / 2 [Pa]
  near(p.lift, 7093.914852510029);             // q S C_La alpha [N]
  near(p.drag, 2985.8626498024555);            // q S (C_D0 + K C_L^2) [N]
  near(HeatRate(p, c), 4647248.049322949);     // K_q sqrt(rho/rho0) (V/v_c)^3.15 [W/m^2]
  near(SensedAcceleration(p, c), 11.203330188447827);  // sqrt(L^2 + D^2) / m [m/s^2]
  // Drag opposes v; with sigma = 0 lift points up (radially out here).
  EXPECT_NEAR(p.drag_vec.y, -p.drag, 1e-9);
  EXPECT_NEAR(p.drag_vec.x, 0.0, 1e-9);
  EXPECT_NEAR(p.lift_vec.x, p.lift, 1e-9);
  EXPECT_NEAR(p.lift_vec.z, 0.0, 1e-9);
  // sigma = +90 deg turns it toward r x v (+z: north of this eastward flight).
  x[kSigma] = M_PI / 2;
  const FlightPoint<double> banked = EvaluateFlightPoint(x, c);
  EXPECT_NEAR(banked.lift_vec.z, p.lift, 1e-9);
  EXPECT_NEAR(banked.lift_vec.x, 0.0, 1e-9);
  // Eq. 2.21 in the rotating frame, term by term.
  x[kSigma] = 0.0;
  const State<double> f = StateDerivative(x, Control<double>{0.01, -0.02}, c);
  const double r = c.re + 40000.0, w = c.omega;
  near(f[kVx], 7093.914852510029 / c.mass - c.mu / (r * r) + 2 * w * 6000.0 + w * w * r);
  near(f[kVy], -2985.8626498024555 / c.mass);
  EXPECT_EQ(f[kVz], 0.0);
  EXPECT_EQ(f[kX], 0.0);
  EXPECT_EQ(f[kY], 6000.0);
  EXPECT_EQ(f[kAlpha], 0.01);
  EXPECT_EQ(f[kSigma], -0.02);
}

}  // namespace
}  // namespace cavopt
