// The Patterson-Hager-Rao estimate of a segmented LGL solution's error
// (Optimal Control Appl. Methods 36:398-421, 2015; ../shared/notes/
// mesh-refinement.md). On each segment of degree N the solution's polynomial
// is evaluated at the N + 2 LGL points of degree N + 1, the dynamics there are
// integrated from the segment's start with the exact integration matrix of
// that grid, and the relative difference is the segment's error:
//
//   X^(s_l) = X(s_0) + h_s sum_j I_lj f(X(s_j), U(s_j)),
//   e = max_{l, i} |X^_i(s_l) - X_i(s_l)| / (1 + max_j |X_i(s_j)|)
//
// in canonical units (spec §7). The estimate drives refinement; the RK4
// check of spec §8 stays the independent test of the answer.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/cav_transcription.hpp"

namespace cavopt {

/// I_lj = integral from -1 to tau_l of the j-th Lagrange basis polynomial of
/// the LGL grid of degree n: exact for polynomials of degree <= n.
Eigen::MatrixXd LglIntegrationMatrix(int n);

/// The estimated relative error of each segment of `z`'s solution. With
/// `peaks`, also where in each segment (local tau) the dynamics' residual
/// |dX/dt - f| of its polynomial, scaled alike, is largest on those points: a
/// control switch or a kink, where a split belongs.
std::vector<double> EstimateMeshError(const CavTranscription& transcription,
                                      const Eigen::VectorXd& z,
                                      std::vector<double>* peaks = nullptr);

}  // namespace cavopt
