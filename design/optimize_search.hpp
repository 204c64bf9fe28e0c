// A search for the best point of an output over a box, under constraints on
// other outputs, by an NLopt algorithm, as a function of the evaluations
// already made. Each call replays the whole NLopt run from its start point
// against the stored evaluations (NLopt is deterministic given the same
// function values, and the same bits of x come back); at the first point
// that is not evaluated the run is stopped (nlopt_force_stop) and the point
// is returned as missing. So a killed search resumed later re-solves nothing
// and takes the same path, and the search needs no state of its own.
//
//   OptimizeOutcome o = ReplayOptimize(search, lookup);
//   while (o.state == OptimizeOutcome::State::kRunning) { solve o.missing; o = ReplayOptimize(...); }
//
// Inside NLopt each variable is scaled to [0, 1] and the objective and each
// constraint by their values at the start point (the bound's magnitude for a
// constraint), so SLSQP's first quasi-Newton step and the tolerances mean
// the same for Q_max in MJ/m^2 and J of 0.005.
#pragma once

#include <string>
#include <vector>

#include "design/search_problem.hpp"

namespace cavopt::design {

struct OptimizeSearch {
  /// An NLopt algorithm by its name without NLOPT_ (LD_SLSQP, LN_COBYLA, ...).
  std::string algorithm = "LD_SLSQP";
  std::vector<SearchVariable> variables;
  std::string objective;  // an output, or a variable's name
  bool maximize = false;
  std::vector<OutputConstraint> constraints;
  /// NLopt stops when a step changes every variable by less than its
  /// tolerance (SearchVariable::Tolerance), or the objective by less than
  /// this relative amount (0: not used), or after this many evaluations.
  double f_tolerance = 0.0;
  int max_evaluations = 40;
  /// A constraint holds when its excess is under this fraction of its
  /// bound's magnitude (1 for a bound of 0).
  double constraint_tolerance = 1e-4;
  /// Forward differences for an output with no gradient of its own, a step
  /// of this fraction of each variable's range (backward at the upper
  /// bound): outputs of converged solves carry ~1e-7 relative noise, whose
  /// effect on the difference quotient is then ~1e-4 of the slope over
  /// the range, below the truncation error of a smooth output's curvature.
  double difference_step = 1e-3;
  /// Whether the algorithm uses gradients (an LD_ or GD_ one).
  bool UsesGradients() const;
  /// Every field checked: the algorithm NLopt has (and one that takes
  /// inequality constraints when there are some), variables, tolerances.
  bool IsValid(std::string* why) const;
};

struct OptimizeOutcome {
  /// kRunning: `missing` are to be evaluated; kFinished: NLopt ended on its
  /// own (nlopt_result); kStopped: an evaluation failed and the search
  /// stopped there (NLopt's forced stop; `reason` says which).
  enum class State { kRunning, kFinished, kStopped };
  State state = State::kRunning;
  std::vector<Point> missing;
  std::vector<SearchStep> path;  // every evaluation replayed, in order
  std::string nlopt_result;      // "XTOL_REACHED", "MAXEVAL_REACHED", ...
  std::string reason;
  int evaluations = 0;           // the search's evaluations (not difference points)
  /// The feasible step with the best objective (index into path); none
  /// when no evaluation was feasible.
  std::optional<size_t> best;
  const SearchStep* Best() const { return best ? &path[*best] : nullptr; }
};
const char* ToString(OptimizeOutcome::State s);

/// Whether NLopt has an algorithm of this name (without NLOPT_).
bool IsNloptAlgorithm(const std::string& name);

/// The search replayed against the evaluations `lookup` has (see above).
OptimizeOutcome ReplayOptimize(const OptimizeSearch& search, const EvaluationLookup& lookup);

}  // namespace cavopt::design
