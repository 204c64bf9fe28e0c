// Legendre-Gauss-Lobatto nodes, quadrature weights and differentiation
// matrix, spec §6 (Eqs. 3.49-3.50).
#pragma once

#include <Eigen/Core>

namespace cavopt {

/// The N+1 LGL points on [-1, 1] with their weights and D matrix.
struct LglGrid {
  int n = 0;                 // polynomial degree N; M = N + 1 nodes
  Eigen::VectorXd tau;       // ascending, tau(0) = -1, tau(N) = 1
  Eigen::VectorXd weights;   // w_k = 2 / (N (N+1) L_N(tau_k)^2)
  Eigen::MatrixXd d;         // D_kl, spec Eq. 3.49
  Eigen::VectorXd legendre;  // L_N(tau_k)

  int NumNodes() const { return n + 1; }
};

/// Builds the grid of degree n >= 1 by Newton iteration on (1 - t^2) L'_N from
/// Chebyshev-Gauss-Lobatto starting points; accurate to ~1e-15 for n <= 200.
LglGrid MakeLglGrid(int n);

/// L_N(t) by the three-term recurrence.
double LegendreP(int n, double t);

}  // namespace cavopt
