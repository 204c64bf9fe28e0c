// Everything the LGL transcription evaluates at one node, in canonical units:
// the dynamics, the four path constraints, the heating rate and the cost
// integrand, as templates so that Jets give their exact derivatives.
#pragma once

#include <array>

#include "core/cav_model.hpp"

namespace cavopt {

/// Canonical constants and scale factors shared by all nodes.
struct NodeContext {
  ModelConstants c;        // canonical model constants (spec §7)
  double alpha_hat = 0.0;  // rad
  double half_alpha_max = 0.0;
  double u_alpha_max = 0.0, u_sigma_max = 0.0;  // rad per canonical time
  double k1 = 1.0, k2 = 1.0, k3 = 0.1;
  // Row scales: q in units of 10 kPa, a in g0, heat load in GJ/m^2. They only
  // make the constraint rows O(1) for the solver; bounds are scaled alike.
  double q_scale = 1.0, accel_scale = 1.0, heat_load_scale = 1.0;
};

enum PathIndex { kPathRadius = 0, kPathSpeed, kPathQ, kPathAccel, kNumPath };

template <class T>
struct NodeValues {
  State<T> f;                    // dx/dt (canonical time)
  std::array<T, kNumPath> path;  // |r|, V, q*q_scale, a*accel_scale
  T heat_rate;                   // Qdot * heat_load_scale (per canonical time)
  T integrand;                   // spec §5 integrand
};

/// z = (x, u) of one node.
template <class T>
NodeValues<T> EvaluateNode(const std::array<T, kNodeDim>& z, const NodeContext& ctx) {
  State<T> x;
  for (int i = 0; i < kStateDim; ++i) x[i] = z[i];
  const Control<T> u{z[kStateDim + kUAlpha], z[kStateDim + kUSigma]};
  NodeValues<T> n;
  n.f = StateDerivative(x, u, ctx.c);
  const FlightPoint<T> p = EvaluateFlightPoint(x, ctx.c);
  n.path[kPathRadius] = p.radius;
  n.path[kPathSpeed] = p.speed;
  n.path[kPathQ] = ctx.q_scale * p.q;
  n.path[kPathAccel] = ctx.accel_scale * SensedAcceleration(p, ctx.c);
  n.heat_rate = ctx.heat_load_scale * HeatRate(p, ctx.c);
  // spec §5, Eq. 2.28
  const T ea = (x[kAlpha] - ctx.alpha_hat) / ctx.half_alpha_max;
  const T ua = u[kUAlpha] / ctx.u_alpha_max;
  const T us = u[kUSigma] / ctx.u_sigma_max;
  n.integrand = ctx.k1 * (ea * ea) + ctx.k2 * (ua * ua) + ctx.k3 * (us * us);
  return n;
}

/// The three unweighted cost integrands (Term1-3 of Eq. 4.37), in double.
inline std::array<double, 3> CostTerms(const std::array<double, kNodeDim>& z,
                                       const NodeContext& ctx) {
  const double ea = (z[kAlpha] - ctx.alpha_hat) / ctx.half_alpha_max;
  const double ua = z[kStateDim + kUAlpha] / ctx.u_alpha_max;
  const double us = z[kStateDim + kUSigma] / ctx.u_sigma_max;
  return {ea * ea, ua * ua, us * us};
}

}  // namespace cavopt
