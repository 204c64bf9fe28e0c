// Solves an Nlp with Ipopt. The only file that includes Ipopt's headers.
//
//   IpoptSolver::Options options;            // defaults are sensible
//   IpoptSolver::Summary summary;
//   IpoptSolver::Solve(options, nlp, start, &summary);
//   std::cout << summary.Report();
#pragma once

#include <Eigen/Core>
#include <memory>
#include <stop_token>
#include <string>
#include <utility>
#include <vector>

#include "core/nlp.hpp"
#include "kkt/analysis_cache.hpp"
#include "kkt/ldlt_factorization.hpp"

namespace cavopt {

/// What a solve ended with: data, never an exception.
enum class SolveStatus {
  kConverged,          // Ipopt Solve_Succeeded
  kAcceptable,         // Solved_To_Acceptable_Level (not counted as converged)
  kInfeasible,         // Infeasible_Problem_Detected / converged to infeasible point
  kMaxIterations,
  kMaxTime,
  kWatchdog,           // ended by Options::watchdog_iterations: a start that ran long
  kAbandoned,          // stopped on the caller's request (Options::stop): a deadline passed
  kRestorationFailed,
  kNumericalFailure,   // search direction too small, error in step computation, ...
  kInvalidInput,       // options or start point unusable; nothing was solved
  kInternalError,
};
const char* ToString(SolveStatus s);

/// A starting point, optionally with the multipliers of an earlier solve.
struct StartPoint {
  Eigen::VectorXd x;
  Eigen::VectorXd lambda, z_lo, z_up;  // empty = cold start of the duals
  bool HasMultipliers() const { return lambda.size() > 0; }
};

class IpoptSolver {
 public:
  struct Options {
    double tolerance = 1e-8;             // Ipopt tol
    double constraint_tolerance = 1e-6;  // Ipopt constr_viol_tol (scaled)
    int max_iterations = 3000;
    double max_cpu_seconds = 1e6;
    /// Wall-clock budget of the Ipopt call (the guidance loop's real-time
    /// budget); <= 0 = none. After each iteration Ipopt is stopped if three
    /// times its longest iteration so far would pass the budget; a solve stopped so
    /// reports kMaxTime. A single iteration can still overrun it; a caller
    /// that must keep a deadline waits with DeadlineRunner and `stop`.
    double max_wall_seconds = 0.0;
    /// A stop requested here ends the solve after the iteration in progress
    /// (kAbandoned); how a caller that stops waiting at a deadline
    /// (DeadlineRunner) reclaims its thread. Empty = never.
    std::stop_token stop;
    int print_level = 0;                 // 0..12, Ipopt's console output
    /// "mumps" (Ipopt's MUMPS, the default and the reference) or "cavopt"
    /// (our kkt/ LDL^T, registered with Ipopt's loader as MA57 and run with
    /// `linear_system_scaling none`). Debian's Ipopt has no other solver.
    std::string linear_solver = "mumps";
    /// Settings of our factorization (linear_solver "cavopt"). The pivot
    /// threshold is a floor under Ipopt's own (its ma57_pivtol, 1e-8, which
    /// it raises up to ma57_pivtolmax 1e-4 when its iterative refinement
    /// falls short). Measured on the cold nominal, 81 nodes in 10 segments
    /// (ladder 25, 50), before `scaling` existed: at 1e-8 and 1e-6 the M = 25
    /// rung ended at another local optimum than MUMPS's (J 8.85e-3 / 8.71e-3
    /// against 1.2354e-2) and so did the final mesh; at 1e-4 every rung's
    /// optimum was MUMPS's. With scaling, at 1e-4: the same final J as MUMPS
    /// (kkt_case_solve_test), 41 final iterations against 35. Unscaled, 0.01
    /// delayed 5341 pivots of the final matrix at 155 nodes (88 Mflop).
    kkt::LdltOptions kkt = {
        .pivot_threshold = 1e-4, .zero_pivot_tolerance = 1e-20, .scaling = true, .symbolic = {}};
    /// Threads of this call: our factorization's disjoint subtrees
    /// (kkt/subtree_partition.hpp) and the Hessian's node evaluations run
    /// on them. Every result is the same bits for any number, so this is a
    /// speed setting only: 1 where other processes keep the cores busy (a
    /// study's workers), the free cores for one solve (SolveThreadsFor).
    int threads = 1;
    /// Where our factorization keeps its symbolic analyses between calls
    /// (kkt/analysis_cache.hpp): shared by the calls that hold the same
    /// pointer (SolveCase gives each case solve one, the guidance loop each
    /// flight); null = this call's own. Changes timing only, never a result.
    std::shared_ptr<kkt::AnalysisCache> kkt_analysis_cache;
    /// A call of ours that does not converge after a factorization failure
    /// (an entry point's error; Ipopt survives a single one by shifting the
    /// Hessian, and a call that converges anyway keeps its answer), or ends
    /// because no Hessian shift gave the inertia Ipopt needs
    /// (Error_In_Step_Computation), or throws, is solved again from the same
    /// start with MUMPS, recorded in Summary::fallback_reason. A call ended
    /// by a budget (max_iterations, the watchdog, max_wall_seconds, a stop)
    /// is not. False: such a call ends as it ended.
    bool fallback_to_mumps = true;
    /// Fault injection (tests): the n-th factorization of ours in this call
    /// and every later one fail as a non-finite matrix would (0 = never).
    int kkt_planted_failure = 0;
    /// The watchdog of seeded and polishing starts: after this many
    /// iterations the call ends with kWatchdog instead of running to
    /// max_iterations (0 = none; a bound above max_iterations never fires).
    int watchdog_iterations = 0;
    std::string mu_strategy = "adaptive";  // or "monotone"
    bool exact_hessian = true;           // false: limited-memory (L-BFGS)
    /// Use the StartPoint's multipliers and Ipopt's warm-start settings.
    bool warm_start = true;
    double warm_start_bound_push = 1e-6;
    /// Barrier parameter to restart from when warm-starting with duals: a
    /// good seed is already near the central path's end.
    double warm_start_mu_init = 1e-5;
    /// Largest Hessian shift of Ipopt's inertia correction (Ipopt's
    /// max_hessian_perturbation). Each correction trial is a factorization and
    /// the shift grows 8-fold per trial, so the climb to Ipopt's 1e20 can
    /// cost ~25 factorizations in one iteration.
    double max_hessian_perturbation = 1e20;
    // MUMPS settings. The dense D blocks make the KKT system nearly dense;
    // PORD ordering (4) and a 10 % workspace margin measured fastest here
    // (N = 100: 91 ms per iteration against 130-170 ms for AMD/AMF/SCOTCH and
    // Ipopt's 1000 % default margin, which spends its time zeroing memory).
    int mumps_pivot_order = 4;
    int mumps_mem_percent = 10;
    /// If set, Ipopt's full iteration log goes to this file.
    std::string output_file;
    /// Append this call's log to output_file instead of replacing it (a
    /// continuation ladder and a mesh's refinement passes keep every call's).
    bool append_output = false;
    int file_print_level = 5;
    /// Any further Ipopt option by name, e.g. {"mumps_pivot_order", "5"};
    /// the value is passed as an integer, a number or a string, as it parses.
    std::vector<std::pair<std::string, std::string>> extra;

    bool IsValid(std::string* why) const;
  };

  struct Summary {
    SolveStatus status = SolveStatus::kInternalError;
    std::string ipopt_status;  // Ipopt's own name for its return code; empty if Ipopt did not run
    /// What happened, in words: Ipopt's name with our qualification
    /// ("User_Requested_Stop (max_wall_seconds)"), or why nothing was solved.
    std::string message;
    int iterations = 0;
    double objective = 0.0;
    double scaled_violation = 0.0;  // Ipopt's constraint violation (scaled NLP)
    double max_violation = 0.0;     // max bound/constraint violation, NLP units
    double dual_infeasibility = 0.0;
    double solve_seconds = 0.0;     // wall clock of the Ipopt call
    int function_evals = 0;
    Eigen::VectorXd x, lambda, z_lo, z_up;  // the final iterate and multipliers
    /// The linear solver used, and (linear_solver "cavopt" only; MUMPS is
    /// not counted) what it did in this solve.
    std::string linear_solver;
    int analyses = 0, factorizations = 0, singular_factorizations = 0, linear_solves = 0;
    /// Of the analyses, those taken from Options::kkt_analysis_cache; and
    /// the entry-point calls of ours that failed (not counted above).
    int reused_analyses = 0, failed_factorizations = 0;
    double factorization_seconds = 0.0;
    /// Non-empty when ours failed and the call was solved again with MUMPS
    /// (Options::fallback_to_mumps): why, and how far ours had come. The
    /// counts above are ours; linear_solver says "mumps"; iterations and
    /// times are the MUMPS solve's, solve_seconds both.
    std::string fallback_reason;
    /// Non-empty when the watchdog ended the call: its bound, in words.
    std::string watchdog_reason;

    bool Converged() const { return status == SolveStatus::kConverged; }
    /// An iterate exists and is finite (converged or not): it can be
    /// decoded, inspected or used as a seed.
    bool IsSolutionUsable() const;
    /// A few aligned lines, in the manner of Ceres' FullReport.
    std::string Report() const;
  };

  static void Solve(const Options& options, const Nlp& nlp, const StartPoint& start,
                    Summary* summary);
};

/// The largest violation of the NLP's bounds and constraints at x.
double MaxViolation(const Nlp& nlp, const Eigen::VectorXd& x);

/// Threads for each of `processes` solver processes sharing this machine:
/// the CPUs this process may use (its affinity: a Slurm allocation's, not
/// the host's) divided among them, at least 1 and at most 4 (measured up to
/// 2, on this project's 2-core machine).
int SolveThreadsFor(int processes);

}  // namespace cavopt
