// Costates of the continuous problem from the multipliers of an LGL
// transcription (the covector mapping of Ross & Fahroo; Garg et al. 2010;
// ../shared/notes/costates.md), for any problem transcribed the way
// CavTranscription is: on each segment s of a Mesh the defects
//   zeta_{s,k} = sum_l D_kl x_l - h_s f(x_k, u_k)  [- eps_s L_N(tau_k)],
// h_s = (tf / 2) (segment fraction), the cost (tf / 2) sum_k W_k g_k, and the
// solver's Lagrangian J + Lambda' zeta + ... (Ipopt's sign). Then
//   lambda(t_k) = -Lambda_{s,k} / w^s_k,
// with w^s the segment's own LGL weights, in the NLP's cost unit per state
// unit, and a path constraint's multiplier M_k maps to the density
//   mu(t_k) = M_k / ((tf / 2) W_k).
// On each segment the estimate is freed of its component along L_N(tau_k),
// the discrete adjoint's null mode (see the .cpp). A shared node has an
// estimate from each side; they differ by the discrete
// adjoint's residual there, and the node takes their mean.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/lgl.hpp"
#include "core/mesh.hpp"

namespace cavopt {

/// W_k: integral over [-1, 1] of f ~ sum_k W_k f_k on the mesh (the sum over
/// the segments holding node k of fraction x LGL weight).
std::vector<double> NodeWeights(const Mesh& mesh, const std::vector<LglGrid>& grids);

struct CostateEstimate {
  Eigen::MatrixXd lambda;  // [node][state]
  /// Per node, the largest |difference| between the two sides' estimates at
  /// a shared node; 0 elsewhere.
  Eigen::VectorXd side_jump;
};

/// defect_multiplier(s, j, i): Lambda of defect i at local node j of segment s.
CostateEstimate EstimateCostates(const Mesh& mesh, const std::vector<LglGrid>& grids,
                                 int num_states,
                                 const std::function<double(int, int, int)>& defect_multiplier);

}  // namespace cavopt
