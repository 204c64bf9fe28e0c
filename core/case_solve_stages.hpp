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
//
// The refine loop and the certificate take any TranscribedProblem (RefineLoop,
// CertifyConverged): the CAV's stages below wrap them with its guess, its
// metrics and its sensitivities.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "core/case_solver.hpp"
#include "core/cav_problem.hpp"
#include "core/transcribed_problem.hpp"

namespace cavopt {

/// Where the final rung starts: a solution of `from` (a seed's or the last
/// rung's) or, without one, the guess in result->guess; the rungs to solve
/// first, and the case's first mesh.
struct CaseStart {
  std::unique_ptr<Transcription> from;
  StartPoint point;
  std::vector<int> rungs;
  Mesh target;
};

/// What the refine loop leaves: the kept pass (the last converged one, or
/// the first pass when none converged), its summary and error estimate, and
/// why refinement stopped short ("" when it did not, or the mesh is fixed).
struct RefinedSolve {
  std::unique_ptr<Transcription> kept;
  int kept_pass = 0;  // which pass it is
  IpoptSolver::Summary summary;
  std::vector<double> errors;
  std::string note;
};

/// Appends a later start's passes to *to, numbered on after the last one
/// (mesh_pass is keyed by its number).
void AppendPasses(std::vector<MeshPass> later, std::vector<MeshPass>* to);

/// The refine loop of any problem: solves `first` from `point`, then, if
/// options.mesh is adaptive, the meshes options.refinement_rule makes until
/// the tolerance is met, the passes or nodes are spent, or a pass fails.
/// Every Ipopt call is appended to *stages and every pass to *passes.
RefinedSolve RefineLoop(const CaseSolver::Options& options, const TranscribedProblem& problem,
                        std::unique_ptr<Transcription> first, StartPoint point,
                        std::vector<StageRecord>* stages, std::vector<MeshPass>* passes);

/// The certificate of a solve of `on`: only a KKT point with its
/// multipliers has one (none for an unconverged iterate, where the
/// multipliers certify nothing).
std::optional<SolutionCertificate> CertifyConverged(const SolutionCertificate::Options& options,
                                                    const TranscribedProblem& problem,
                                                    const Transcription& on,
                                                    const IpoptSolver::Summary& summary);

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

/// The record of one Ipopt call of a stage ("rung", "limit", "pass").
StageRecord RecordOf(const Mesh& mesh, const IpoptSolver::Summary& s, const char* stage,
                     const IpoptSolver::Options& used);
/// The watchdog's budget left for the next call: what the calls so far have
/// not used of options.watchdog_iterations (at least 1), or 0 = none.
int WatchdogLeft(const CaseSolver::Options& options, const std::vector<StageRecord>& stages);
/// The start on `to`: the solution in `start` moved there, or the guess
/// sampled at its nodes.
StartPoint StartOn(const CavProblem& problem, const CaseStart& start, const Transcription& to,
                   const CaseResult& r);

/// Seed stage: result->seed_source (and result->guess when there is no seed).
CaseStart SeedStage(const CaseSolver::Options& options, const CavParameters& params, int nodes,
                    const CaseSeed* seed, CaseResult* result);
/// Ladder stage: solves start->rungs in turn, each seeding the next. False
/// (result->summary the failed rung's, with the rung named) if one fails.
bool LadderStage(const CaseSolver::Options& options, const CavProblem& problem,
                 CaseStart* start, CaseResult* result);
/// Whether a failed solve of a case is followed by the limit path
/// (limit_path.hpp): from the guess, the path enabled, a heat-load limit set.
bool TakesLimitPath(const CaseSolver::Options& options, const CavParameters& params,
                    const CaseSeed* seed);
/// Limit-path stage, after a ladder climbed without the limit: on
/// start->target, the case without its heat-load limit, then the limit
/// tightened to params' (LimitPath::Options); start then holds the last
/// step's solution. False (result->summary the failed step's, the last limit
/// reached in its message) if a step fails after its halvings.
bool LimitPathStage(const CaseSolver::Options& options, const CavParameters& params,
                    CaseStart* start, CaseResult* result);
/// Whether a seeded start of a heat-limited case goes by the seed limit path
/// (LimitPath::Options::from_seeds); the stage takes no step when the
/// seed's heat load is within the case's limit.
bool TakesSeedLimitPath(const CaseSolver::Options& options, const CavParameters& params,
                        const CaseSeed* seed);
/// Seed limit-path stage: when the seed's solution in *start exceeds params'
/// heat-load limit, the limit is tightened from the seed's heat load to
/// params' on start->target, each step warm from the last (no unlimited
/// solve first: the seed is already optimal at its own load); start then
/// holds the last step's solution. True at once when the seed is feasible.
/// False (result->summary the failed step's) if a step fails after its
/// halvings.
bool SeedLimitPathStage(const CaseSolver::Options& options, const CavParameters& params,
                        CaseStart* start, CaseResult* result);
/// Refine stage: RefineLoop on start.target from start's point (the last
/// converged pass is kept), then the finish stage.
void RefineStage(const CaseSolver::Options& options, const CavProblem& problem,
                 const CaseStart& start, CaseResult* result);
/// The finish of any problem: from result->summary's iterate on `on`, the
/// mesh, the scheme and layout, the certificate (converged only) and the
/// mesh error estimate (`errors` if given, else estimated here).
void FinishSolve(const SolutionCertificate::Options& certificate, const TranscribedProblem& problem,
                 const Transcription& on, std::optional<std::vector<double>> errors,
                 CaseResult* result);
/// Finish stage of the CAV: FinishSolve, then the trajectory, the metrics
/// and (with a certificate) the sensitivities.
void FinishStage(const SolutionCertificate::Options& certificate, const CavProblem& problem,
                 const Transcription& transcription, std::optional<std::vector<double>> errors,
                 CaseResult* result);

}  // namespace cavopt
