// Forward-mode automatic differentiation over N inputs, first or second
// order. A second-order Jet carries the value, the gradient and the lower
// triangle of the Hessian, so one evaluation of a scalar function of a node's
// 10 variables yields its exact gradient and Hessian (used for the NLP's
// Jacobian and the Hessian of the Lagrangian). Written here rather than
// nesting Eigen's AutoDiffScalar, which does not compile for nested
// fixed-size derivatives mixed with double constants (Eigen 3.4).
#pragma once

#include <array>
#include <cmath>

namespace cavopt {

template <int N, bool kSecond>
struct Jet {
  static constexpr int kTri = kSecond ? N * (N + 1) / 2 : 0;
  static constexpr int Tri(int i, int j) { return i >= j ? i * (i + 1) / 2 + j : j * (j + 1) / 2 + i; }

  double v = 0.0;
  std::array<double, N> g{};
  std::array<double, kTri> h{};

  Jet() = default;
  Jet(double value) : v(value) {}  // NOLINT: constants promote implicitly
  /// The independent variable number i, at value x.
  static Jet Variable(double x, int i) {
    Jet r(x);
    r.g[i] = 1.0;
    return r;
  }
  double Hess(int i, int j) const { return h[Tri(i, j)]; }
};

// Chain rule for a unary function with value f0, first and second derivative.
template <int N, bool S>
Jet<N, S> Chain(const Jet<N, S>& a, double f0, double f1, double f2) {
  Jet<N, S> r(f0);
  for (int i = 0; i < N; ++i) r.g[i] = f1 * a.g[i];
  if constexpr (S) {
    for (int i = 0, k = 0; i < N; ++i)
      for (int j = 0; j <= i; ++j, ++k) r.h[k] = f1 * a.h[k] + f2 * a.g[i] * a.g[j];
  }
  return r;
}

template <int N, bool S>
Jet<N, S> operator+(const Jet<N, S>& a, const Jet<N, S>& b) {
  Jet<N, S> r(a.v + b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] + b.g[i];
  for (int k = 0; k < Jet<N, S>::kTri; ++k) r.h[k] = a.h[k] + b.h[k];
  return r;
}
template <int N, bool S>
Jet<N, S> operator-(const Jet<N, S>& a, const Jet<N, S>& b) {
  Jet<N, S> r(a.v - b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] - b.g[i];
  for (int k = 0; k < Jet<N, S>::kTri; ++k) r.h[k] = a.h[k] - b.h[k];
  return r;
}
template <int N, bool S>
Jet<N, S> operator-(const Jet<N, S>& a) {
  return Chain(a, -a.v, -1.0, 0.0);
}
template <int N, bool S>
Jet<N, S> operator*(const Jet<N, S>& a, const Jet<N, S>& b) {
  Jet<N, S> r(a.v * b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  if constexpr (S) {
    for (int i = 0, k = 0; i < N; ++i)
      for (int j = 0; j <= i; ++j, ++k)
        r.h[k] = a.v * b.h[k] + b.v * a.h[k] + a.g[i] * b.g[j] + b.g[i] * a.g[j];
  }
  return r;
}
template <int N, bool S>
Jet<N, S> operator/(const Jet<N, S>& a, const Jet<N, S>& b) {
  const double inv = 1.0 / b.v;
  return a * Chain(b, inv, -inv * inv, 2.0 * inv * inv * inv);
}

// Mixed operations with constants (cheaper than promoting the constant).
template <int N, bool S>
Jet<N, S> operator*(double s, const Jet<N, S>& a) {
  return Chain(a, s * a.v, s, 0.0);
}
template <int N, bool S>
Jet<N, S> operator*(const Jet<N, S>& a, double s) {
  return s * a;
}
template <int N, bool S>
Jet<N, S> operator/(const Jet<N, S>& a, double s) {
  return (1.0 / s) * a;
}
template <int N, bool S>
Jet<N, S> operator/(double s, const Jet<N, S>& b) {
  const double inv = 1.0 / b.v;
  return Chain(b, s * inv, -s * inv * inv, 2.0 * s * inv * inv * inv);
}
template <int N, bool S>
Jet<N, S> operator+(const Jet<N, S>& a, double s) {
  Jet<N, S> r = a;
  r.v += s;
  return r;
}
template <int N, bool S>
Jet<N, S> operator+(double s, const Jet<N, S>& a) {
  return a + s;
}
template <int N, bool S>
Jet<N, S> operator-(const Jet<N, S>& a, double s) {
  return a + (-s);
}
template <int N, bool S>
Jet<N, S> operator-(double s, const Jet<N, S>& a) {
  return Chain(a, s - a.v, -1.0, 0.0);
}

template <int N, bool S>
Jet<N, S> sqrt(const Jet<N, S>& a) {
  const double s = std::sqrt(a.v);
  return Chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}
template <int N, bool S>
Jet<N, S> exp(const Jet<N, S>& a) {
  const double e = std::exp(a.v);
  return Chain(a, e, e, e);
}
template <int N, bool S>
Jet<N, S> sin(const Jet<N, S>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return Chain(a, s, c, -s);
}
template <int N, bool S>
Jet<N, S> cos(const Jet<N, S>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return Chain(a, c, -s, -c);
}
/// a^p for a > 0 and a constant exponent p.
template <int N, bool S>
Jet<N, S> pow(const Jet<N, S>& a, double p) {
  const double f0 = std::pow(a.v, p);
  return Chain(a, f0, p * f0 / a.v, p * (p - 1.0) * f0 / (a.v * a.v));
}

template <int N> using Jet1 = Jet<N, false>;
template <int N> using Jet2 = Jet<N, true>;

}  // namespace cavopt
