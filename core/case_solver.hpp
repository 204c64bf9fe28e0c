// One CAV case solved end to end, in stages (case_solve_stages.hpp): initial
// guess (or a seed), continuation up the node ladder, the solve on the case's
// mesh and its refinement, metrics and certificate, optional RK4 verification.
//
//   CaseSolver::Options options;
//   CaseResult result = SolveCase(options, CavParameters::Nominal(), 100);
//   std::cout << result.Report();
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/cav_parameters.hpp"
#include "core/cost_sensitivity.hpp"
#include "core/derived_outputs.hpp"
#include "core/initial_guess.hpp"
#include "core/limit_path.hpp"
#include "core/ipopt_solver.hpp"
#include "core/mesh.hpp"
#include "core/mesh_refinement.hpp"
#include "core/rk4_propagator.hpp"
#include "core/solution_certificate.hpp"
#include "core/transcription.hpp"

namespace cavopt {

/// A converged solution that seeds another solve (warm start).
struct CaseSeed {
  CavParameters params;
  Mesh mesh;           // the seed's mesh (any: it is interpolated onto the target's)
  StartPoint point;    // its primal and dual solution (canonical NLP units)
};

/// The Ipopt settings a case solve was asked for (CaseResult::given) or one
/// of its Ipopt calls ran with (StageRecord::used), in the manner of Ceres'
/// *_given / *_used: a rung's looser tolerance, a segmented mesh's MUMPS
/// ordering and a refinement pass's iteration cap show as differences.
struct StageSettings {
  std::string linear_solver;
  int mumps_pivot_order = 0;
  int max_iterations = 0;
  double tolerance = 0.0;
  static StageSettings Of(const IpoptSolver::Options& options);
  bool operator==(const StageSettings&) const = default;
};

/// One Ipopt run of a case (a rung of the continuation ladder or the last).
struct StageRecord {
  int nodes = 0;
  int segments = 1;
  SolveStatus status = SolveStatus::kInternalError;
  int iterations = 0;
  double seconds = 0.0;
  double cost = 0.0;
  /// "rung" (continuation), "limit" (a step of the limit path:
  /// limit_path.hpp), "pass" (the case's mesh or a refinement of it), or
  /// "adopted" (a stored solution taken as it is).
  std::string stage;
  StageSettings used;
  /// Non-empty when this call's factorization of ours failed and it was
  /// solved again with MUMPS (IpoptSolver::Summary::fallback_reason).
  std::string fallback_reason;
  /// Our factorization's work in this call (none with MUMPS).
  int factorizations = 0;
  double factorization_seconds = 0.0;
  int analyses = 0;
  int reused_analyses = 0;  // of those, taken from the analysis cache
  /// A "limit" stage: the heat-load limit it solved with [J/m^2] (none = no
  /// limit, the path's first step).
  std::optional<double> heat_load_max;
};

/// One solve of the mesh-refinement loop and the error estimate of its answer.
struct MeshPass {
  int pass = 0;  // 0 = the starting mesh
  Mesh mesh;
  SolveStatus status = SolveStatus::kInternalError;
  int iterations = 0;
  double seconds = 0.0;            // the solve and the estimate
  double cost = 0.0;
  double max_error = 0.0;          // largest segment error (mesh_error.hpp)
  std::vector<double> errors;      // per segment
  std::vector<double> peaks;       // per segment: where a split belongs (local tau)
  /// "" = from the pass before; else how it started instead (a damped step
  /// after a failed pass, issue 34).
  std::string start;
};

struct CaseResult {
  int nodes = 0;                 // the final mesh's node count
  Mesh mesh;                     // the final mesh
  /// The transcription summary.x is a point of (stored beside the point).
  CollocationScheme scheme = CollocationScheme::kLgl;
  int layout = 1;
  IpoptSolver::Summary summary;  // of the final solve on `mesh`
  std::vector<StageRecord> stages;
  /// The Ipopt settings asked for (CaseSolver::Options::ipopt); each stage
  /// records those it used.
  StageSettings given;
  /// The refinement loop's passes (one for a fixed mesh), and whether the
  /// final mesh meets the tolerance (always true for a fixed mesh).
  std::vector<MeshPass> passes;
  bool mesh_tolerance_met = true;
  /// The final solution's estimated error per segment (mesh_error.hpp).
  std::vector<double> mesh_errors;
  std::optional<GuessResult> guess;  // when the program made its own guess
  /// The final iterate as an interpolant of its node values, of any problem
  /// (FinishSolve); the CAV's also as its trajectory.
  std::optional<DecodedSolution> decoded;
  std::optional<LglTrajectory> trajectory;
  SolutionMetrics metrics;
  std::optional<Verification> verification;
  /// The optimality evidence and dJ/dp (issue 15), for a converged
  /// solution (none otherwise).
  std::optional<SolutionCertificate> certificate;
  std::vector<CostSensitivity> sensitivities;
  double total_seconds = 0.0;  // guess + all stages + verification
  std::string seed_source;     // "guess" or "seed(M=...)"

  double MaxMeshError() const;

  bool Converged() const { return summary.Converged(); }
  /// A decoded solution exists (converged or not): it can be stored, plotted,
  /// verified (the CAV's trajectory exists with it).
  bool IsSolutionUsable() const;
  int TotalIterations() const;
  /// The calls that fell back to MUMPS, and the first one's reason ("" if none).
  int Fallbacks() const;
  std::string FirstFallbackReason() const;
  /// Our factorization's work over every call of the solve.
  int TotalFactorizations() const;
  int TotalAnalyses() const;
  double TotalFactorizationSeconds() const;
  /// Why the watchdog ended a call of this solve ("" if it did not).
  std::string WatchdogReason() const;
  /// The solution as a seed for a neighbouring case.
  CaseSeed AsSeed(const CavParameters& params) const;
  std::string Report() const;
};

/// Which mesh a case is solved on (issue 12). Fixed: `segments` equal
/// segments sharing the case's nodes (one = the thesis's global segment).
/// Adaptive: that mesh to start with, refined until every segment's error
/// estimate meets refinement.tolerance or refinement.max_passes is spent.
struct MeshOptions {
  enum class Kind { kFixed, kAdaptive };
  /// The most starting segments a case may ask for (the case table's range).
  static constexpr int kMaxSegments = 200;
  Kind kind = Kind::kFixed;
  int segments = 1;
  /// A fixed mesh given whole (Kind::kFixed only), instead of `segments`
  /// equal ones: the guidance re-solves' remaining plan mesh (issue 35).
  std::optional<Mesh> given;
  MeshRefinement::Options refinement;
  bool IsValid(std::string* why) const;
};

/// A refinement rule: the next mesh from a mesh, its segments' error
/// estimates and where in each segment the error peaks (RefineMesh is one).
using RefinementRule = std::function<Mesh(const Mesh&, const std::vector<double>& errors,
                                          const MeshRefinement::Options&,
                                          const std::vector<double>* peaks)>;

struct CaseSolver {
  struct Options {
    MeshOptions mesh;
    IpoptSolver::Options ipopt;
    GuessOptions guess;
    /// Node counts solved in turn before the target when starting from the
    /// program's own guess; rungs >= the target are skipped. The guess leads
    /// Ipopt to the optimum reliably at M = 25, continuation carries it up.
    std::vector<int> ladder = {25, 50};
    /// The ladder when options.mesh is adaptive. The M = 50 global rung is
    /// dense (~24 ms per iteration, 48 iterations on the nominal case: 1.1 s
    /// of a 3.6 s cold solve), and the first segmented pass from M = 25
    /// reaches the same optimum (nominal: J within 3e-12).
    std::vector<int> adaptive_ladder = {25};
    /// Tolerance of the intermediate rungs (they only make a seed).
    double ladder_tolerance = 1e-6;
    /// MUMPS ordering on meshes of more than one segment: QAMD (6). Not
    /// METIS (5): Debian's MUMPS has no METIS, and asked for it, it falls
    /// back to its automatic choice, which took QAMD on small meshes and
    /// SCOTCH on large ones; SCOTCH orders with a random seed, so a solve on
    /// a mesh of ~400 nodes was not a function of its inputs (three identical
    /// warm solves at M = 401, K = 40: 73, 34 and 79 iterations, J apart at
    /// 1e-12; the adaptive heat-load cases differed from run to run). QAMD
    /// gave 66, 66, 66 and the same J to the bit, at 126-146 ms per
    /// iteration against the fallback's 143-155 ms; on small meshes its
    /// answers are the fallback's, bit for bit. The global segment keeps
    /// ipopt.mumps_pivot_order.
    int segmented_mumps_pivot_order = 6;
    /// Adaptive meshes: refine from the seed's own mesh instead of the
    /// starting mesh. Measured (issue 12's warm neighbour, q_min 11.97 ->
    /// 23.94 kPa): 0.55 s and 2 passes against 3.0 s and 13, same optimum;
    /// but over the adaptive thesis study's first solves it moved six cases
    /// to worse optima, so it is for polishing starts (issue 13), where a
    /// worse answer is simply not kept and the seed's mesh keeps its skips.
    bool start_on_seed_mesh = false;
    /// How an adaptive mesh is refined (the refine stage's strategy).
    RefinementRule refinement_rule = RefineMesh;
    /// The watchdog of a seeded or polishing start: the case's Ipopt calls
    /// together may take this many iterations; the call that passes the
    /// budget ends with kWatchdog (a refinement pass so ended keeps the
    /// last converged pass, as any failed pass does). 0 = no watchdog.
    int watchdog_iterations = 0;
    /// A start from the guess with a heat-load limit that fails at its
    /// limit: solved again by the ladder without the limit, then the limit
    /// tightened step by step (limit_path.hpp).
    LimitPath::Options limit_path;
    /// The reach check (issue 37): a solve that ends unconverged (not by
    /// the watchdog) is followed by the closest-approach problem from the
    /// same start (CavParameters::target_miss_weight = miss_weight: r(tf)
    /// free on |rf|, the miss squared added to J), whose start is feasible
    /// when it is a neighbour's solution. Converged at more than
    /// infeasible_miss_m from the target, the case is reported kInfeasible
    /// with the miss in the message: no trajectory of that local optimum's
    /// neighbourhood reaches the target. Converged closer, the case is
    /// solved again from it, which is then a start at the target. A failed
    /// solve is no evidence of infeasibility (a cold start from the guess
    /// rarely ends at Ipopt's infeasibility detection); this is.
    struct ReachCheck {
      bool enabled = false;
      /// Canonical: 1e6 keeps a reachable target's penalty optimum within
      /// ~1e-6 Re (6 m) of it for |dJ/dr(tf)| up to a few canonical units.
      double miss_weight = 1e6;
      double infeasible_miss_m = 1000.0;
      bool IsValid(std::string* why) const;
    };
    ReachCheck reach;
    /// The heat check (issue 36), the reach check's counterpart for a
    /// heat-load limit: a heat-limited solve that ends unconverged (not by
    /// the watchdog, nor shown out of reach) is followed by the
    /// lowest-heat-load problem from the same start (the limit dropped,
    /// CavParameters::heat_load_weight = weight times Q added to J), whose
    /// start is feasible when it is a neighbour's solution at a looser
    /// limit. Converged more than infeasible_excess_mj_m2 above Q_max, the
    /// case is reported kInfeasible with the excess in the message: no
    /// trajectory of that local optimum's neighbourhood keeps within the
    /// limit (one that did would cost at least weight times the excess more
    /// J; at the defaults, 10 per MJ/m^2, where the frontier cases' J is
    /// below 1). Converged within it, the case is solved again from it.
    struct HeatCheck {
      bool enabled = false;
      /// Per GJ/m^2 of Q (the heat row's unit).
      double weight = 1e4;
      double infeasible_excess_mj_m2 = 1.0;
      bool IsValid(std::string* why) const;
    };
    HeatCheck heat;
    bool verify = false;
    PropagationOptions verification;
    /// Adaptive meshes, with verify: a solution whose RK4 check misses the
    /// target by more than this [m] is refined further from its own mesh at
    /// a third of the tolerance (then a ninth), at most verify_refine_rounds
    /// times, and the refined answer replaces it when it converges and
    /// verifies closer (VerifyAndRefine). 0 = off. Why (issue 34): the
    /// adaptive Q_max = 2000 MJ/m^2 case met its tolerance (estimate 7.9e-6)
    /// and missed by 43.4 m; at 3.3e-6 it verifies to 0.4 m. No case of the
    /// adaptive thesis study verifies worse than 4.5 m.
    double verify_max_miss_m = 10.0;
    int verify_refine_rounds = 2;
    SolutionCertificate::Options certificate;  // h = 0.001 s by default (spec §8)
    bool IsValid(std::string* why) const;
  };
};

/// Solves a case on options.mesh with `nodes` nodes in all (the starting
/// mesh's, when adaptive) from `seed` (on any mesh: it is interpolated), or
/// from the program's own guess.
/// Never throws: an unusable case or seed is a status (kInvalidInput) and a
/// message in the summary.
CaseResult SolveCase(const CaseSolver::Options& options, const CavParameters& params,
                     int nodes, const CaseSeed* seed = nullptr);

/// How a closest-approach verdict begins, the reach check's (a target out of
/// reach) or the heat check's (a heat-load limit out of reach): the
/// summary's message of a kInfeasible result; the miss or excess follows.
inline constexpr const char* kClosestApproachVerdict = "closest approach ";
/// Whether a failure reason (the message, or "not converged: infeasible
/// (<message>)" as the results store it) is such a verdict.
bool ShowsOutOfReach(std::string_view reason);
/// Whether it is the reach check's verdict, a target out of reach.
bool ShowsTargetUnreachable(std::string_view reason);

/// The RK4 check of a solved case (spec §8), as SolveCase does with
/// options.verify: r->verification set, its time added to r->total_seconds.
/// For a caller that first decides whether the solution is worth checking.
void VerifyCase(const CavParameters& params, const PropagationOptions& options, CaseResult* r);
/// VerifyCase, then, on an adaptive mesh whose check misses the target by
/// more than options.verify_max_miss_m, the refinement rounds that option
/// describes: a round's solve is seeded from the answer on its own mesh, its
/// stages and passes follow the ones before in the record (the passes
/// numbered on), and the message says what the check missed and what the
/// round reached. Its time is added to r->total_seconds.
void VerifyAndRefine(const CaseSolver::Options& options, const CavParameters& params, CaseResult* r);

/// The starting mesh of options.mesh for `nodes` nodes (options.given, if
/// set, whatever `nodes`).
Mesh StartingMesh(const MeshOptions& options, int nodes);

/// A solution already found for exactly this case (a stored one): what
/// SolveCase returned for it, without solving again. Status converged with 0
/// iterations; trajectory, metrics, objective and violation are rebuilt from
/// the point (Ipopt's own objective is that of its iterate before it is moved
/// back inside the bounds, ~1e-9 apart), the solver's statistics are left
/// for the caller to copy. `reported`: the figures Ipopt reported when it
/// found the solution, kept instead of the recomputed ones.
struct ReportedFigures {
  double objective = 0.0, scaled_violation = 0.0, dual_infeasibility = 0.0;
};
CaseResult AdoptSolution(const CavParameters& params, const Mesh& mesh, const StartPoint& solution,
                         const std::string& source,
                         const std::optional<ReportedFigures>& reported = std::nullopt);

}  // namespace cavopt
