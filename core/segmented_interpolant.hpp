// Piecewise barycentric interpolation over a Mesh (spec §8, issue 12): on each
// segment the polynomial through that segment's LGL nodes. With one segment
// it is the global interpolant of the thesis, evaluated bit for bit alike.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/barycentric_interpolant.hpp"
#include "core/mesh.hpp"

namespace cavopt {

class SegmentedInterpolant {
 public:
  SegmentedInterpolant() = default;
  /// values: one row per mesh node (mesh.NumNodes() rows), any number of columns.
  SegmentedInterpolant(const Mesh& mesh, const Eigen::MatrixXd& values);

  /// The value at global tau in [-1, 1] (clamped): the segment holding it.
  Eigen::VectorXd operator()(double global_tau) const;
  double Component(double global_tau, int column) const;
  /// The value into out[0..columns): BarycentricInterpolant::Evaluate.
  void Evaluate(double global_tau, double* out) const;

  const Mesh& mesh() const { return mesh_; }

 private:
  Mesh mesh_;
  std::vector<BarycentricInterpolant> pieces_;
};

/// The global tau of every node of the mesh, ascending (shared nodes once).
Eigen::VectorXd NodeTaus(const Mesh& mesh);

}  // namespace cavopt
