// One CAV case solved end to end: initial guess (or a seed), continuation up
// the node ladder, the final solve, metrics and optional RK4 verification.
//
//   CaseSolver::Options options;
//   CaseResult result = SolveCase(options, CavParameters::Nominal(), 100);
//   std::cout << result.Report();
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/cav_parameters.hpp"
#include "core/derived_outputs.hpp"
#include "core/initial_guess.hpp"
#include "core/ipopt_solver.hpp"
#include "core/rk4_propagator.hpp"

namespace cavopt {

/// A converged solution that seeds another solve (warm start).
struct CaseSeed {
  CavParameters params;
  int nodes = 0;       // M of the seed's grid
  StartPoint point;    // its primal and dual solution (canonical NLP units)
};

/// One Ipopt run of a case (a rung of the continuation ladder or the last).
struct StageRecord {
  int nodes = 0;
  SolveStatus status = SolveStatus::kInternalError;
  int iterations = 0;
  double seconds = 0.0;
  double cost = 0.0;
};

struct CaseResult {
  int nodes = 0;
  IpoptSolver::Summary summary;  // of the final solve at `nodes`
  std::vector<StageRecord> stages;
  std::optional<GuessResult> guess;  // when the program made its own guess
  std::optional<LglTrajectory> trajectory;
  SolutionMetrics metrics;
  std::optional<Verification> verification;
  double total_seconds = 0.0;  // guess + all stages + verification
  std::string seed_source;     // "guess" or "seed(M=...)"

  bool Converged() const { return summary.Converged(); }
  /// A trajectory exists (converged or not): it can be stored, plotted, verified.
  bool IsSolutionUsable() const;
  int TotalIterations() const;
  /// The solution as a seed for a neighbouring case.
  CaseSeed AsSeed(const CavParameters& params) const;
  std::string Report() const;
};

struct CaseSolver {
  struct Options {
    IpoptSolver::Options ipopt;
    GuessOptions guess;
    /// Node counts solved in turn before the target when starting from the
    /// program's own guess; rungs >= the target are skipped. The guess leads
    /// Ipopt to the optimum reliably at M = 25, continuation carries it up.
    std::vector<int> ladder = {25, 50};
    /// Tolerance of the intermediate rungs (they only make a seed).
    double ladder_tolerance = 1e-6;
    bool verify = false;
    PropagationOptions verification;  // h = 0.001 s by default (spec §8)
    bool IsValid(std::string* why) const;
  };
};

/// Solves a case at M = `nodes` from `seed`, or from the program's own guess.
/// Never throws: an unusable case or seed is a status (kInvalidInput) and a
/// message in the summary.
CaseResult SolveCase(const CaseSolver::Options& options, const CavParameters& params,
                     int nodes, const CaseSeed* seed = nullptr);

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
CaseResult AdoptSolution(const CavParameters& params, int nodes, const StartPoint& solution,
                         const std::string& source,
                         const std::optional<ReportedFigures>& reported = std::nullopt);

}  // namespace cavopt
