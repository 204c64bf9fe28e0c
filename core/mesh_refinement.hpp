// Refining a mesh from its error estimate: the degree-or-split rule of
// Patterson, Hager & Rao (2015) as ../shared/notes/mesh-refinement.md states
// it, for LGL segments (a segment of degree N has N + 1 nodes).
#pragma once

#include <string>
#include <vector>

#include "core/mesh.hpp"

namespace cavopt {

struct MeshRefinement {
  struct Options {
    /// Largest estimated relative error a segment may keep (mesh_error.hpp).
    /// 1e-5 verifies the nominal case by RK4 to 0.3 m (issue 12's note).
    double tolerance = 1e-5;
    /// Solves on refined meshes after the first one; the loop stops earlier
    /// when every segment meets the tolerance.
    int max_passes = 12;
    /// Degree bounds: a segment is raised up to max_degree, and split into
    /// segments of min_degree when it would need more.
    int min_degree = 4;
    int max_degree = 10;
    /// Ipopt iterations allowed to each pass after the first (at most the
    /// solver's own limit). A pass warm-started from the last mesh takes
    /// at most ~200 in the adaptive thesis study; one that needs more has
    /// most likely left the last answer's basin,
    /// and the last converged pass is kept instead.
    int pass_max_iterations = 500;
    /// A refined mesh may not grow past this many nodes (the loop stops).
    int max_nodes = 2000;
    bool IsValid(std::string* why) const;
  };
};

/// The next mesh: segments within tolerance are kept; a segment of N + 1
/// nodes with error e > tol needs P = ceil(ln(e / tol) / ln(N + 1)) more nodes:
/// its degree is raised by P if that stays within max_degree, else it is
/// split into max(ceil((N + 1 + P) / (min_degree + 1)), 2) equal segments of
/// min_degree. Returns the same mesh when every segment meets the tolerance.
/// With `peaks` (local tau per segment, mesh_error.hpp), a split puts one
/// break at the peak when it lies inside the middle 90 % of the segment, and
/// divides the two sides evenly: a kink in the solution (a control reaching
/// its bound) then sits on a break instead of inside a polynomial.
Mesh RefineMesh(const Mesh& mesh, const std::vector<double>& errors,
                const MeshRefinement::Options& options,
                const std::vector<double>* peaks = nullptr);

}  // namespace cavopt
