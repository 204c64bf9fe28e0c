#include "core/continuation.hpp"

#include "core/barycentric_interpolant.hpp"

namespace cavopt {

namespace {
constexpr int kRows = CavTranscription::kRowsPerNode;

// Node-wise densities of a multiplier vector: rows k of `per_node` entries,
// divided by the quadrature weight of node k.
Eigen::MatrixXd Densities(const CavTranscription& t, const Eigen::VectorXd& v, int per_node) {
  Eigen::MatrixXd d(t.NumNodes(), per_node);
  for (int k = 0; k < t.NumNodes(); ++k)
    for (int j = 0; j < per_node; ++j) d(k, j) = v(per_node * k + j) / t.grid().weights(k);
  return d;
}

void Spread(const CavTranscription& to, const BarycentricInterpolant& f, int per_node,
            Eigen::VectorXd* out) {
  for (int k = 0; k < to.NumNodes(); ++k) {
    const Eigen::VectorXd v = f(to.grid().tau(k));
    for (int j = 0; j < per_node; ++j) (*out)(per_node * k + j) = v(j) * to.grid().weights(k);
  }
}
}  // namespace

StartPoint TransferSolution(const CavTranscription& from, const StartPoint& solution,
                            const CavTranscription& to) {
  if (from.NumNodes() == to.NumNodes()) return solution;
  StartPoint s;
  s.x = to.Sample(from.Decode(solution.x));
  if (!solution.HasMultipliers()) return s;
  s.lambda.resize(to.NumConstraints());
  s.z_lo.resize(to.NumVariables());
  s.z_up.resize(to.NumVariables());
  Spread(to, BarycentricInterpolant(from.grid().tau, Densities(from, solution.lambda, kRows)),
         kRows, &s.lambda);
  Spread(to, BarycentricInterpolant(from.grid().tau, Densities(from, solution.z_lo, kNodeDim)),
         kNodeDim, &s.z_lo);
  Spread(to, BarycentricInterpolant(from.grid().tau, Densities(from, solution.z_up, kNodeDim)),
         kNodeDim, &s.z_up);
  // Bound multipliers must stay non-negative after interpolation.
  s.z_lo = s.z_lo.cwiseMax(0.0);
  s.z_up = s.z_up.cwiseMax(0.0);
  s.lambda(to.HeatRow()) = solution.lambda(from.HeatRow());
  s.lambda(to.GammaRow()) = solution.lambda(from.GammaRow());
  s.z_lo(to.TfIndex()) = solution.z_lo(from.TfIndex());
  s.z_up(to.TfIndex()) = solution.z_up(from.TfIndex());
  return s;
}

}  // namespace cavopt
