// The CAV point-mass model of spec §2, written once as templates over the
// scalar type so that the same code runs in double (propagation, outputs) and
// in Jet types (the NLP's exact Jacobian and Hessian). The functions are
// unit-agnostic: they use only the constants they are given, SI or canonical.
#pragma once

#include <array>
#include <cmath>

#include "core/cav_parameters.hpp"

namespace cavopt {

// State x = (r, v, alpha, sigma) in R^8, control u = (u_alpha, u_sigma).
inline constexpr int kStateDim = 8;
inline constexpr int kControlDim = 2;
inline constexpr int kNodeDim = kStateDim + kControlDim;
enum StateIndex { kX = 0, kY, kZ, kVx, kVy, kVz, kAlpha, kSigma };
enum ControlIndex { kUAlpha = 0, kUSigma = 1 };

template <class T> using State = std::array<T, kStateDim>;
template <class T> using Control = std::array<T, kControlDim>;

/// A 3-vector over any scalar, with only what the model needs.
template <class T>
struct V3 {
  T x, y, z;
  friend V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  template <class S> friend V3 operator*(const S& s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
  friend T Dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
  friend V3 Cross(const V3& a, const V3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
};

template <class T> V3<T> Position(const State<T>& x) { return {x[kX], x[kY], x[kZ]}; }
template <class T> V3<T> Velocity(const State<T>& x) { return {x[kVx], x[kVy], x[kVz]}; }

/// Exponential atmosphere, spec §2: rho = rho0 exp(-(|r| - Re)/H).
template <class T, class S>
T Density(const T& radius, const BasicModelConstants<S>& c) {
  using std::exp;
  return c.rho0 * exp((c.re - radius) / c.scale_height);
}

/// Everything the dynamics and the path constraints share at one point.
template <class T>
struct FlightPoint {
  T radius, speed, rho, q;  // |r|, V, density, dynamic pressure
  T lift, drag;             // force magnitudes
  V3<T> lift_vec, drag_vec;
};

/// Aerodynamics of spec §2: drag opposes v; lift is normal to v, turned by
/// sigma from the (r, v)-plane "up" direction w3 toward w2 = r x v / |r x v|.
/// density_scale multiplies rho (1 except in dispersed simulations).
template <class T, class S>
FlightPoint<T> EvaluateFlightPoint(const State<T>& x, const BasicModelConstants<S>& c,
                                   double density_scale = 1.0) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  FlightPoint<T> p;
  const V3<T> r = Position(x), v = Velocity(x);
  const T v2 = Dot(v, v);
  p.radius = sqrt(Dot(r, r));
  p.speed = sqrt(v2);
  p.rho = density_scale * Density(p.radius, c);
  p.q = 0.5 * p.rho * v2;
  const T cl = c.cl_alpha * x[kAlpha];
  const T cd = c.cd0 + c.k_polar * cl * cl;
  p.lift = c.area * p.q * cl;
  p.drag = c.area * p.q * cd;
  const T inv_speed = 1.0 / p.speed;
  const V3<T> w1 = inv_speed * v;
  const V3<T> h = Cross(r, v);
  const V3<T> w2 = (1.0 / sqrt(Dot(h, h))) * h;
  const V3<T> w3 = Cross(w1, w2);
  p.drag_vec = (-p.drag) * w1;
  p.lift_vec = p.lift * (sin(x[kSigma]) * w2 + cos(x[kSigma]) * w3);
  return p;
}

/// Perturbations of the true environment (guidance simulation, spec §10).
struct Dispersion {
  double mass_scale = 1.0, lift_scale = 1.0, density_scale = 1.0;
};

/// State derivative, spec §2 Eq. 2.21 (rotating frame, Earth-relative v).
template <class T, class S>
State<T> StateDerivative(const State<T>& x, const Control<T>& u,
                         const BasicModelConstants<S>& c, const Dispersion& d = {}) {
  const FlightPoint<T> p = EvaluateFlightPoint(x, c, d.density_scale);
  const T inv_r3 = c.mu / (p.radius * p.radius * p.radius);
  const S inv_m = 1.0 / (c.mass * d.mass_scale);
  const V3<T> a = inv_m * (d.lift_scale * p.lift_vec + p.drag_vec);
  const S w = c.omega;
  State<T> f;
  f[kX] = x[kVx];
  f[kY] = x[kVy];
  f[kZ] = x[kVz];
  f[kVx] = a.x - inv_r3 * x[kX] + 2.0 * w * x[kVy] + w * w * x[kX];
  f[kVy] = a.y - inv_r3 * x[kY] - 2.0 * w * x[kVx] + w * w * x[kY];
  f[kVz] = a.z - inv_r3 * x[kZ];
  f[kAlpha] = u[kUAlpha];
  f[kSigma] = u[kUSigma];
  return f;
}

/// Sensed acceleration magnitude sqrt(L^2 + D^2)/m, spec §2.
template <class T, class S>
T SensedAcceleration(const FlightPoint<T>& p, const BasicModelConstants<S>& c) {
  using std::sqrt;
  return sqrt(p.lift * p.lift + p.drag * p.drag) / c.mass;
}

/// Detra-Kemp-Riddell stagnation heating rate, spec §2:
/// Qdot = K_q sqrt(rho/rho0) (V/v_c)^3.15.
template <class T, class S>
T HeatRate(const FlightPoint<T>& p, const BasicModelConstants<S>& c) {
  using std::pow;
  using std::sqrt;
  return c.kq * sqrt(p.rho / c.rho0) * pow(p.speed / c.CircularSpeed(), 3.15);
}

/// sin(gamma) = r.v / (|r| V), spec §2.
template <class T>
T SinFlightPathAngle(const State<T>& x) {
  using std::sqrt;
  const V3<T> r = Position(x), v = Velocity(x);
  return Dot(r, v) / sqrt(Dot(r, r) * Dot(v, v));
}

}  // namespace cavopt
