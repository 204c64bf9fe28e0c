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
    for (int j = 0; j <= mesh.Degree(s); ++j) {
      const int k = mesh.Offset(s) + j;
      const double w = grids[s].weights(j);
      for (int i = 0; i < num_states; ++i) {
        const double estimate = -defect_multiplier(s, j, i) / w;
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
