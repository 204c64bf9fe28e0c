// Checks of a solved case shared by the solve tests: convergence AND every
// bound, constraint and boundary value of the spec, and J by the spec's own
// formula, on any mesh.
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "core/boundary_geometry.hpp"
#include "core/case_solver.hpp"
#include "core/lgl.hpp"

namespace cavopt {

inline constexpr double kDeg = M_PI / 180;

/// The nominal case with its target moved along the nominal ground track
/// to `downrange_m` (issue 37).
inline CavParameters AtDownrange(double downrange_m) {
  CavParameters p = CavParameters::Nominal();
  SetEntryAndTarget(EntryOf(p), {downrange_m, 0.0}, &p);
  return p;
}

inline double Wrap180(double deg) { return deg - 360.0 * std::floor((deg + 180.0) / 360.0); }

/// `max_violation` in NLP units (1e-6 unless a test says why not).
inline void ExpectFeasible(const CavParameters& p, const CaseResult& r, double max_violation = 1e-6) {
  ASSERT_TRUE(r.Converged()) << r.Report();
  ASSERT_TRUE(r.trajectory);
  EXPECT_LE(r.summary.scaled_violation, 1e-6);
  EXPECT_LE(r.summary.max_violation, max_violation);
  const LglTrajectory& t = *r.trajectory;
  const int last = t.NumNodes() - 1;
  const NodeVector x0 = t.Node(0), xf = t.Node(last);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(x0(i), p.r0(i), 1e-6);
    EXPECT_NEAR(x0(3 + i), p.v0(i), 1e-6);
    EXPECT_NEAR(xf(i), p.rf(i), 1e-3);  // a fixed bound, exact up to unit conversion
  }
  EXPECT_NEAR(xf.segment<3>(3).norm(), p.speed_f, 1e-6 * 7905.36);
  const double sin_gamma = xf.head<3>().dot(xf.segment<3>(3)) / (xf.head<3>().norm() * xf.segment<3>(3).norm());
  EXPECT_NEAR(sin_gamma, std::sin(p.gamma_f), 1e-6);
  EXPECT_NEAR(xf(kAlpha), p.alpha_f, 1e-12);
  constexpr double kPosMax = 9.6227e6, kVelMax = 10706.85;  // spec §4
  for (int k = 0; k <= last; ++k) {
    const NodeVector v = t.Node(k);
    EXPECT_GE(v(kAlpha), -1e-9) << "node " << k;
    EXPECT_LE(v(kAlpha), 25 * kDeg + 1e-9) << "node " << k;
    EXPECT_LE(std::abs(v(kSigma)), 6 * M_PI + 1e-9) << "node " << k;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(v(i)), kPosMax) << "node " << k;
      EXPECT_LE(std::abs(v(3 + i)), kVelMax) << "node " << k;
    }
    State<double> s;
    for (int i = 0; i < kStateDim; ++i) s[i] = v(i);
    const FlightPoint<double> fp = EvaluateFlightPoint(s, p.model);
    EXPECT_GE(fp.q, p.q_min * (1 - 1e-6)) << "node " << k;
    EXPECT_GE(fp.radius, p.model.re * (1 - 1e-9)) << "node " << k;
    EXPECT_LE(fp.radius, kPosMax) << "node " << k;
    EXPECT_GE(fp.speed, 10.0 * (1 - 1e-6)) << "node " << k;
    EXPECT_LE(fp.speed, kVelMax * (1 + 1e-9)) << "node " << k;
    EXPECT_LE(SensedAcceleration(fp, p.model), p.accel_max_g * p.model.g0 * (1 + 1e-6));
    EXPECT_LE(std::abs(v(kStateDim + kUAlpha)), p.u_alpha_max * (1 + 1e-9));
    EXPECT_LE(std::abs(v(kStateDim + kUSigma)), p.u_sigma_max * (1 + 1e-9));
  }
  if (p.heat_load_max) {
    EXPECT_LE(r.metrics.heat_load_mj_m2 * 1e6, *p.heat_load_max * (1 + 1e-6));
  }
}

// J by the spec's formula (§5, Eq. 2.28) written out here in SI, on the LGL
// quadrature of each segment of the trajectory's mesh, with time in the
// canonical unit sqrt(Re^3/mu): an evaluation independent of the
// transcription's cost code.
inline double SpecCost(const CavParameters& p, const LglTrajectory& t) {
  const double time_unit = std::sqrt(std::pow(p.model.re, 3) / p.model.mu);
  const double alpha_hat = std::sqrt(p.model.cd0 / p.model.k_polar) / p.model.cl_alpha;
  const Mesh& mesh = t.mesh();
  double sum = 0.0;
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const LglGrid g = MakeLglGrid(mesh.Degree(s));
    for (int j = 0; j <= g.n; ++j) {
      const NodeVector v = t.Node(mesh.Offset(s) + j);
      const double a = (v(kAlpha) - alpha_hat) / (p.alpha_max / 2);
      const double ua = v(kStateDim + kUAlpha) / p.u_alpha_max;
      const double us = v(kStateDim + kUSigma) / p.u_sigma_max;
      sum += mesh.Fraction(s) * g.weights(j) * (p.k1 * a * a + p.k2 * ua * ua + p.k3 * us * us);
    }
  }
  return 0.5 * t.FinalTime() / time_unit * sum;
}

}  // namespace cavopt
