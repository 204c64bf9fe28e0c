// Continuation: any converged solution seeds a solve at another node count or
// other parameters (issue 2, item 5). The primal trajectory is interpolated
// onto the new nodes; the multipliers are transferred as densities (lambda_k /
// w_k, the discrete costates of the LGL covector mapping) so that Ipopt can
// warm-start its duals too.
#pragma once

#include "core/cav_transcription.hpp"
#include "core/ipopt_solver.hpp"

namespace cavopt {

/// The start point for `to` from a solution (primal and dual) of `from`.
/// Same mesh: copied as is. Otherwise interpolated, segment by segment, as
/// described above; the meshes need not share any break.
StartPoint TransferSolution(const CavTranscription& from, const StartPoint& solution,
                            const CavTranscription& to);

}  // namespace cavopt
