// The Legendre pseudospectral transcription of the CAV problem (spec §6) into
// a sparse NLP in canonical units (spec §7), on a Mesh of K LGL segments
// (issue 12). Decision vector, node-major over the mesh's M nodes:
// z = (x_0, u_0, x_1, u_1, ..., x_{M-1}, u_{M-1}, tf), 10 M + 1 entries, then
// with the mesh's zero mode 8 per segment (eps_{s,i}: defect i of segment s
// is D x - h_s f_i - eps_{s,i} L_N(tau_k)).
// Adjacent segments share their boundary node (one variable, no continuity
// row) and each collocates the dynamics there from its own side, as PSOPT
// does for LGL breakpoints. Constraint rows, in order of segment and local
// node: the node's 8 dynamic defects of that segment, then, at a node's first
// appearance, its 4 path constraints (|r|, V, q, a); then the heat load; then
// sin(gamma(tf)). With one segment this is exactly the thesis's NLP.
#pragma once

#include <Eigen/Core>

#include "core/canonical_units.hpp"
#include "core/cav_parameters.hpp"
#include "core/lgl.hpp"
#include "core/mesh.hpp"
#include "core/nlp.hpp"
#include "core/node_functions.hpp"
#include "core/trajectory.hpp"
#include "core/transcription.hpp"

namespace cavopt {

class CavTranscription final : public Transcription {
 public:
  /// One global segment of degree N >= 2: M = N + 1 LGL nodes.
  CavTranscription(const CavParameters& params, int degree);
  /// Any mesh of at least 3 nodes whose segments have degree >= 1.
  CavTranscription(const CavParameters& params, const Mesh& mesh);

  int NumVariables() const override { return kNodeDim * num_nodes_ + 1 + num_zero_modes_; }
  int NumConstraints() const override { return gamma_row_ + 1; }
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
  /// Node by node in the chunks `parallel` gives (each node's entries are
  /// computed alone: the same values for any split).
  void HessianValues(const Eigen::VectorXd& z, double obj_factor, const Eigen::VectorXd& lambda,
                     double* values, const ParallelFor& parallel) const override;

  /// The decision vector that samples `trajectory` at this grid's nodes
  /// (time scaled to its final time), in canonical units.
  Eigen::VectorXd Sample(const Trajectory& trajectory) const;
  /// The SI trajectory a decision vector stands for.
  LglTrajectory Decode(const Eigen::VectorXd& z) const;
  /// (r, v, alpha, sigma, u_alpha, u_sigma) per node, SI: Decode's values.
  Eigen::MatrixXd ValuesAtNodes(const Eigen::VectorXd& z) const override;
  double FinalTime(const Eigen::VectorXd& z) const override { return z(TfIndex()) * units_.time; }

  CollocationScheme Scheme() const override { return CollocationScheme::kLgl; }
  /// Node-major (x_k, u_k), tf, then the zero modes: the layout above.
  static constexpr int kLayoutVersion = 1;
  int LayoutVersion() const override { return kLayoutVersion; }
  /// Segment s: its nodes that no earlier segment holds (the shared node
  /// with the next segment excepted), its zero modes, its defect rows and
  /// its nodes' path rows; separators: the shared nodes and their path rows;
  /// the border: tf, the heat-load row and the flight-path-angle row.
  NlpBlockStructure BlockStructure() const override;

  const Mesh& mesh() const override { return mesh_; }
  /// Segment s's LGL grid on [-1, 1].
  const LglGrid& Grid(int s) const { return grids_[s]; }
  /// Node k's weight W_k in integral f dt ~ (tf / 2) sum_k W_k f_k: the sum
  /// over the segments holding it of (segment fraction) x (LGL weight).
  double NodeWeight(int k) const { return node_weight_[k]; }
  const CanonicalUnits& units() const { return units_; }
  const CavParameters& params() const { return params_; }
  const NodeContext& context() const { return ctx_; }
  int NumNodes() const override { return num_nodes_; }
  int Var(int node, int j) const { return kNodeDim * node + j; }
  int TfIndex() const override { return kNodeDim * num_nodes_; }
  /// The zero-mode variable of state i in segment s (mesh().zero_mode() only).
  int ZeroModeIndex(int s, int i) const { return TfIndex() + 1 + kStateDim * s + i; }
  /// Defect i of local node j in segment s (global node mesh().Offset(s) + j).
  int DefectRow(int s, int j, int i) const { return defect_base_[s][j] + i; }
  int PathRow(int node, int p) const { return path_base_[node] + p; }
  int HeatRow() const { return gamma_row_ - 1; }
  int GammaRow() const { return gamma_row_; }

  /// The closest-approach term of Cost: target_miss_weight |r(tf) - rf|^2
  /// in canonical lengths (0 when rf is a boundary condition).
  double MissCost(const Eigen::VectorXd& z) const;
  /// The lowest-heat-load term of Cost: heat_load_weight Q, Q in the heat
  /// row's GJ/m^2 (0 when Q_max is a constraint).
  double HeatCost(const Eigen::VectorXd& z) const;
  /// Node vector k (state and control) in canonical units.
  std::array<double, kNodeDim> NodeVars(const Eigen::VectorXd& z, int k) const;


 private:
  void BuildRows();
  void BuildPatterns();

  CavParameters params_;
  CanonicalUnits units_;
  NodeContext ctx_;
  Mesh mesh_;
  std::vector<LglGrid> grids_;
  int num_nodes_;
  int num_zero_modes_ = 0;
  std::vector<double> node_weight_;
  Eigen::VectorXd node_tau_;  // global tau of each node
  std::vector<std::vector<int>> defect_base_;  // [segment][local node]
  std::vector<int> path_base_;                 // [node]
  int gamma_row_ = 0;
  SparsityPattern jac_, hess_;
  // Per-node variable scale from SI to canonical, index j of a node vector.
  std::array<double, kNodeDim> to_canonical_;
};

}  // namespace cavopt
