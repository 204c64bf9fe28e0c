#include "core/segmented_interpolant.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/lgl.hpp"

namespace cavopt {

SegmentedInterpolant::SegmentedInterpolant(const Mesh& mesh, const Eigen::MatrixXd& values)
    : mesh_(mesh) {
  if (values.rows() != mesh.NumNodes())
    throw std::invalid_argument("SegmentedInterpolant: values must have one row per mesh node");
  pieces_.reserve(mesh.NumSegments());
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const int n = mesh.Degree(s);
    pieces_.emplace_back(MakeLglGrid(n).tau, values.middleRows(mesh.Offset(s), n + 1));
  }
}

Eigen::VectorXd SegmentedInterpolant::operator()(double global_tau) const {
  const double g = std::clamp(global_tau, -1.0, 1.0);
  const int s = mesh_.SegmentAt(g);
  return pieces_[s](mesh_.LocalTau(s, g));
}

double SegmentedInterpolant::Component(double global_tau, int column) const {
  const double g = std::clamp(global_tau, -1.0, 1.0);
  const int s = mesh_.SegmentAt(g);
  return pieces_[s].Component(mesh_.LocalTau(s, g), column);
}

void SegmentedInterpolant::Evaluate(double global_tau, double* out) const {
  const double g = std::clamp(global_tau, -1.0, 1.0);
  const int s = mesh_.SegmentAt(g);
  pieces_[s].Evaluate(mesh_.LocalTau(s, g), out);
}

Eigen::VectorXd NodeTaus(const Mesh& mesh) {
  Eigen::VectorXd tau(mesh.NumNodes());
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const LglGrid g = MakeLglGrid(mesh.Degree(s));
    // A shared node takes the earlier segment's end: the break itself.
    for (int j = s == 0 ? 0 : 1; j <= g.n; ++j)
      tau(mesh.Offset(s) + j) = j == g.n ? (s + 1 == mesh.NumSegments() ? 1.0 : 2.0 * mesh.Break(s + 1) - 1.0)
                                         : mesh.GlobalTau(s, g.tau(j));
  }
  return tau;
}

}  // namespace cavopt
