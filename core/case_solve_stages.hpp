// The stages of one case solve (issue 31), each a function of its own
// inputs, in the order SolveCase runs them:
//
//   seed    the starting point: a seed's solution, or the program's guess
//   ladder  single-segment rungs that only make a seed (from the guess)
//   refine  the solve on the case's mesh, and refinement passes (the rule a
//           strategy: CaseSolver::Options::refinement_rule)
//   finish  decode, metrics, certificate, error estimate of the kept solve
//   verify  the RK4 check (VerifyCase)
//
// Every Ipopt call's settings are decided by RungSettings / PassSettings from
// the options the caller gave, and recorded beside them (StageSettings).
#pragma once

#include <chrono>
#include <optional>
#include <vector>

#include "core/case_solver.hpp"
#include "core/cav_transcription.hpp"

namespace cavopt {

/// Where the final rung starts: a solution of `from` (a seed's or the last
/// rung's) or, without one, the guess in result->guess; the rungs to solve
/// first, and the case's first mesh.
struct CaseStart {
  std::optional<CavTranscription> from;
  StartPoint point;
  std::vector<int> rungs;
  Mesh target;
};

/// The primal-dual point a solve ended at (a seed for the next).
StartPoint PointOf(const IpoptSolver::Summary& summary);
/// Wall-clock seconds since t0.
double SecondsSince(std::chrono::steady_clock::time_point t0);

/// The Ipopt settings of a continuation rung: the caller's, with the rung
/// tolerance (ladder_tolerance, when looser) and the log appended.
IpoptSolver::Options RungSettings(const CaseSolver::Options& options);
/// The Ipopt settings of refinement pass `pass` on `mesh`: the caller's,
/// with segmented meshes' MUMPS ordering (segmented_mumps_pivot_order), a
/// later pass's iteration cap (refinement.pass_max_iterations) and the log
/// appended.
IpoptSolver::Options PassSettings(const CaseSolver::Options& options, const Mesh& mesh, int pass);

/// Seed stage: result->seed_source (and result->guess when there is no seed).
CaseStart SeedStage(const CaseSolver::Options& options, const CavParameters& params, int nodes,
                    const CaseSeed* seed, CaseResult* result);
/// Ladder stage: solves start->rungs in turn, each seeding the next. False
/// (result->summary the failed rung's, with the rung named) if one fails.
bool LadderStage(const CaseSolver::Options& options, const CavParameters& params,
                 CaseStart* start, CaseResult* result);
/// Refine stage: solves on start.target from start's point, then on refined
/// meshes until the tolerance is met, the passes or nodes are spent, or a
/// pass fails (the last converged pass is kept); then the finish stage.
void RefineStage(const CaseSolver::Options& options, const CavParameters& params,
                 const CaseStart& start, CaseResult* result);
/// Finish stage: from result->summary's iterate on `transcription`, the
/// trajectory, metrics, certificate and sensitivities (converged only) and
/// the mesh error estimate (`errors` if given, else estimated here).
void FinishStage(const SolutionCertificate::Options& certificate,
                 const CavTranscription& transcription, std::optional<std::vector<double>> errors,
                 CaseResult* result);

}  // namespace cavopt
