#include "core/lgl.hpp"

#include <cmath>
#include <stdexcept>

namespace cavopt {

double LegendreP(int n, double t) {
  if (n == 0) return 1.0;
  double p0 = 1.0, p1 = t;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

LglGrid MakeLglGrid(int n) {
  if (n < 1) throw std::invalid_argument("MakeLglGrid: degree must be >= 1");
  const int m = n + 1;
  Eigen::VectorXd x(m);
  for (int j = 0; j < m; ++j) x(j) = -std::cos(M_PI * j / n);  // ascending CGL

  // Newton on (1 - x^2) L'_N(x) = N (L_{N-1} - x L_N), written in the
  // classic form x <- x - (x L_N - L_{N-1}) / ((N+1) L_N). Endpoints are
  // fixed points of the update, interior points converge quadratically.
  Eigen::VectorXd pn(m), pn1(m);
  for (int iter = 0; iter < 100; ++iter) {
    for (int j = 0; j < m; ++j) {
      double p0 = 1.0, p1 = x(j);
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x(j) * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      pn(j) = (n == 1) ? x(j) : p1;
      pn1(j) = (n == 1) ? 1.0 : p0;
    }
    double change = 0.0;
    for (int j = 1; j < m - 1; ++j) {
      const double dx = (x(j) * pn(j) - pn1(j)) / ((n + 1.0) * pn(j));
      x(j) -= dx;
      change = std::max(change, std::abs(dx));
    }
    if (change < 1e-16) break;
  }

  LglGrid g;
  g.n = n;
  g.tau = x;
  g.legendre.resize(m);
  g.weights.resize(m);
  for (int j = 0; j < m; ++j) {
    g.legendre(j) = LegendreP(n, x(j));
    g.weights(j) = 2.0 / (n * (n + 1.0) * g.legendre(j) * g.legendre(j));
  }
  g.d = Eigen::MatrixXd::Zero(m, m);
  for (int k = 0; k < m; ++k)
    for (int l = 0; l < m; ++l)
      if (k != l) g.d(k, l) = g.legendre(k) / (g.legendre(l) * (x(k) - x(l)));
  g.d(0, 0) = -n * (n + 1.0) / 4.0;
  g.d(n, n) = n * (n + 1.0) / 4.0;
  return g;
}

}  // namespace cavopt
