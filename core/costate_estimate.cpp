#include "core/costate_estimate.hpp"

#include <algorithm>
#include <cmath>

namespace cavopt {

std::vector<double> NodeWeights(const Mesh& mesh, const std::vector<LglGrid>& grids) {
  std::vector<double> w(mesh.NumNodes(), 0.0);
  for (int s = 0; s < mesh.NumSegments(); ++s)
    for (int j = 0; j <= mesh.Degree(s); ++j)
      w[mesh.Offset(s) + j] += mesh.Fraction(s) * grids[s].weights(j);
  return w;
}

CostateEstimate EstimateCostates(const Mesh& mesh, const std::vector<LglGrid>& grids,
                                 int num_states,
                                 const std::function<double(int, int, int)>& defect_multiplier) {
  const int m = mesh.NumNodes();
  CostateEstimate e;
  e.lambda = Eigen::MatrixXd::Zero(m, num_states);
  e.side_jump = Eigen::VectorXd::Zero(m);
  Eigen::VectorXi sides = Eigen::VectorXi::Zero(m);
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const LglGrid& g = grids[s];
    const int n = mesh.Degree(s);
    Eigen::MatrixXd raw(n + 1, num_states);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i < num_states; ++i) raw(j, i) = -defect_multiplier(s, j, i) / g.weights(j);
    // The null mode: sum_k w_k L_N(tau_k) (D x)_k = 0 for every x (the LGL
    // quadrature is exact for L_N p', and L_N is orthogonal to p'), so
    // lambda_k = L_N(tau_k) solves the homogeneous discrete adjoint and the
    // estimate carries an undetermined multiple of it (Garg et al. 2010). The
    // zero mode's own stationarity, sum_k Lambda_k L_N(tau_k) = 0, is exactly
    // "no L_N component"; without it the component is removed here. Measured
    // on the thesis's N = 99 nominal: Hamiltonian spread 0.97 before, 0.03 after.
    const Eigen::ArrayXd wl = g.weights.array() * g.legendre.array();
    const double norm = (wl * g.legendre.array()).sum();
    for (int i = 0; i < num_states; ++i)
      raw.col(i) -= ((wl * raw.col(i).array()).sum() / norm) * g.legendre;
    for (int j = 0; j <= n; ++j) {
      const int k = mesh.Offset(s) + j;
      for (int i = 0; i < num_states; ++i) {
        const double estimate = raw(j, i);
        if (sides(k) > 0)  // the second side of a shared node
          e.side_jump(k) = std::max(e.side_jump(k), std::abs(estimate - e.lambda(k, i)));
        e.lambda(k, i) = sides(k) > 0 ? 0.5 * (e.lambda(k, i) + estimate) : estimate;
      }
      ++sides(k);
    }
  }
  return e;
}

}  // namespace cavopt
