// Everything the LGL transcription evaluates at one node, in canonical units:
// the dynamics, the four path constraints, the heating rate and the cost
// integrand, as templates so that Jets give their exact derivatives.
#pragma once

#include <array>

#include "core/canonical_units.hpp"
#include "core/cav_model.hpp"

namespace cavopt {

/// Canonical constants and scale factors shared by all nodes. S is double in
/// the NLP, a Jet in the post-optimal sensitivities (cost_sensitivity.hpp).
template <class S>
struct BasicNodeContext {
  BasicModelConstants<S> c;  // canonical model constants (spec §7)
  S alpha_hat = 0.0;         // rad
  S half_alpha_max = 0.0;
  S u_alpha_max = 0.0, u_sigma_max = 0.0;  // rad per canonical time
  S k1 = 1.0, k2 = 1.0, k3 = 0.1;
  // Row scales: q in units of 10 kPa, a in g0, heat load in GJ/m^2. They only
  // make the constraint rows O(1) for the solver; bounds are scaled alike.
  S q_scale = 1.0, accel_scale = 1.0, heat_load_scale = 1.0;
};
using NodeContext = BasicNodeContext<double>;

/// The case's numbers a NodeContext is made of, SI (angles in rad).
template <class S>
struct NodeContextInputs {
  BasicModelConstants<S> model;
  S alpha_max, u_alpha_max, u_sigma_max;
  S k1, k2, k3;
};
inline NodeContextInputs<double> NodeContextInputsOf(const CavParameters& p) {
  return {p.model, p.alpha_max, p.u_alpha_max, p.u_sigma_max, p.k1, p.k2, p.k3};
}

/// The NLP's q path rows are q / kQRowPa (10 kPa) and its heat-load row
/// Q / kHeatRowJM2 (GJ/m^2), so both are O(1) at the thesis's limits; a row
/// times kQRowKpa is q in kPa, times kHeatRowMjM2 Q in MJ/m^2 (both exact).
inline constexpr double kQRowPa = 1e4;
inline constexpr double kHeatRowJM2 = 1e9;
inline constexpr double kQRowKpa = kQRowPa / 1e3;
inline constexpr double kHeatRowMjM2 = kHeatRowJM2 / 1e6;

/// The canonical context of a case (spec §7 scaling; spec §5 normalizations).
template <class S>
BasicNodeContext<S> MakeNodeContext(const NodeContextInputs<S>& in) {
  const BasicCanonicalUnits<S> units(in.model);
  BasicNodeContext<S> ctx;
  ctx.c = units.Scale(in.model);
  ctx.alpha_hat = in.model.AlphaHat();
  ctx.half_alpha_max = 0.5 * in.alpha_max;
  ctx.u_alpha_max = in.u_alpha_max * units.time;
  ctx.u_sigma_max = in.u_sigma_max * units.time;
  ctx.k1 = in.k1;
  ctx.k2 = in.k2;
  ctx.k3 = in.k3;
  ctx.q_scale = units.pressure / kQRowPa;
  ctx.accel_scale = units.accel / in.model.g0;
  ctx.heat_load_scale = units.heat_load / kHeatRowJM2;
  return ctx;
}

enum PathIndex { kPathRadius = 0, kPathSpeed, kPathQ, kPathAccel, kNumPath };

template <class T>
struct NodeValues {
  State<T> f;                    // dx/dt (canonical time)
  std::array<T, kNumPath> path;  // |r|, V, q*q_scale, a*accel_scale
  T heat_rate;                   // Qdot * heat_load_scale (per canonical time)
  T integrand;                   // spec §5 integrand
};

/// z = (x, u) of one node.
template <class T, class S>
NodeValues<T> EvaluateNode(const std::array<T, kNodeDim>& z, const BasicNodeContext<S>& ctx) {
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
