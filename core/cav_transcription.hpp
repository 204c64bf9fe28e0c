// The Legendre pseudospectral transcription of the CAV problem (spec §6) into
// a sparse NLP in canonical units (spec §7). Decision vector, node-major:
// z = (x_0, u_0, x_1, u_1, ..., x_N, u_N, tf), 10 M + 1 entries.
// Constraint rows, node-major: for each node k the 8 dynamic defects then the
// 4 path constraints (|r|, V, q, a); then the heat load; then sin(gamma(tf)).
#pragma once

#include <Eigen/Core>

#include "core/canonical_units.hpp"
#include "core/cav_parameters.hpp"
#include "core/lgl.hpp"
#include "core/nlp.hpp"
#include "core/node_functions.hpp"
#include "core/trajectory.hpp"

namespace cavopt {

class CavTranscription final : public Nlp {
 public:
  /// degree N >= 2: M = N + 1 LGL nodes.
  CavTranscription(const CavParameters& params, int degree);

  int NumVariables() const override { return kNodeDim * num_nodes_ + 1; }
  int NumConstraints() const override { return kRowsPerNode * num_nodes_ + 2; }
  void Bounds(Eigen::VectorXd* x_lo, Eigen::VectorXd* x_up, Eigen::VectorXd* g_lo,
              Eigen::VectorXd* g_up) const override;
  double Cost(const Eigen::VectorXd& z) const override;
  void CostGradient(const Eigen::VectorXd& z, Eigen::VectorXd* grad) const override;
  void Constraints(const Eigen::VectorXd& z, Eigen::VectorXd* g) const override;
  const SparsityPattern& JacobianPattern() const override { return jac_; }
  void JacobianValues(const Eigen::VectorXd& z, double* values) const override;
  const SparsityPattern& HessianPattern() const override { return hess_; }
  void HessianValues(const Eigen::VectorXd& z, double obj_factor,
                     const Eigen::VectorXd& lambda, double* values) const override;

  /// The decision vector that samples `trajectory` at this grid's nodes
  /// (time scaled to its final time), in canonical units.
  Eigen::VectorXd Sample(const Trajectory& trajectory) const;
  /// The SI trajectory a decision vector stands for.
  LglTrajectory Decode(const Eigen::VectorXd& z) const;

  const LglGrid& grid() const { return grid_; }
  const CanonicalUnits& units() const { return units_; }
  const NodeContext& context() const { return ctx_; }
  int NumNodes() const { return num_nodes_; }
  int Var(int node, int j) const { return kNodeDim * node + j; }
  int TfIndex() const { return kNodeDim * num_nodes_; }
  int DefectRow(int node, int i) const { return kRowsPerNode * node + i; }
  int PathRow(int node, int p) const { return kRowsPerNode * node + kStateDim + p; }
  int HeatRow() const { return kRowsPerNode * num_nodes_; }
  int GammaRow() const { return kRowsPerNode * num_nodes_ + 1; }

  /// Node vector k (state and control) in canonical units.
  std::array<double, kNodeDim> NodeVars(const Eigen::VectorXd& z, int k) const;

  static constexpr int kRowsPerNode = kStateDim + kNumPath;

 private:
  void BuildPatterns();

  CavParameters params_;
  CanonicalUnits units_;
  NodeContext ctx_;
  LglGrid grid_;
  int num_nodes_;
  SparsityPattern jac_, hess_;
  // Per-node variable scale from SI to canonical, index j of a node vector.
  std::array<double, kNodeDim> to_canonical_;
};

}  // namespace cavopt
