// What a design search asks and what its evaluations answer, in the
// search's own terms: named variables with bounds, named outputs, an
// objective and constraints on outputs. This layer knows nothing of the
// vehicle, the case table or the store: an evaluation is looked up by its
// point, and whoever runs the search (sweep/design_case_source.hpp) solves
// the points a replay says are missing (design/optimize_search.hpp,
// design/frontier_search.hpp).
//
//   OptimizeSearch s;                       // minimize Q_max s.t. J <= 0.01
//   s.variables = {{"heat_load_max_mj_m2", 1200, 2300, 1800}};
//   s.objective = "heat_load_max_mj_m2";
//   s.constraints = {{"J", Comparison::kAtMost, 0.01}};
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cavopt::design {

/// One searched variable: its name, bounds, start (none: the middle) and the
/// width to which the search resolves it (none: 1e-4 of the range).
struct SearchVariable {
  std::string name;
  double min = 0, max = 1;
  std::optional<double> start;
  std::optional<double> tolerance;
  double Range() const { return max - min; }
  double Start() const { return start ? *start : 0.5 * (min + max); }
  double Tolerance() const { return tolerance ? *tolerance : 1e-4 * Range(); }
  /// Bounds ordered, start inside, tolerance positive; why names the field.
  bool IsValid(std::string* why) const;
};

enum class Comparison { kAtMost, kAtLeast };

/// `output <= bound` or `output >= bound`.
struct OutputConstraint {
  std::string output;
  Comparison op = Comparison::kAtMost;
  double bound = 0;
  /// Parses "J <= 0.01" (spaces optional); false with why otherwise.
  static bool Parse(const std::string& text, OutputConstraint* c, std::string* why);
  std::string ToString() const;
  /// How far the value is over the constraint (> 0: violated).
  double Excess(double value) const { return op == Comparison::kAtMost ? value - bound : bound - value; }
};

/// What solving one point gave.
struct Evaluation {
  /// kSolved: converged; kInfeasible: every start ended infeasible (the
  /// solver's infeasibility detection, or a closest approach beyond a
  /// heat-load limit), or one by a closest approach that misses the target
  /// (sweep/design_case_source.cpp: UnsolvedResult); kFailed: no solution, not classified
  /// infeasible (an iteration or time limit, a numerical failure).
  enum class Result { kSolved, kInfeasible, kFailed };
  Result result = Result::kFailed;
  std::map<std::string, double> outputs;  // by output name
  /// d(output)/d(variable) in the variables' order, where the solve gives
  /// it (dJ/dp from the certificate); others are taken by finite differences.
  std::map<std::string, std::vector<double>> gradients;
  /// The bounds that hold at the solution (case parameters, sorted): the
  /// active set an adaptive sweep compares between neighbours.
  std::vector<std::string> active;
  std::string reason;  // of a failure, in words
  int64_t id = 0;      // the case that gave it (a job id)
};
const char* ToString(Evaluation::Result r);

/// A point in the variables' order.
using Point = std::vector<double>;
/// The stored evaluation of a point, or null: not evaluated yet.
using EvaluationLookup = std::function<const Evaluation*(const Point&)>;

/// One point the search evaluated, in the order it asked for them.
struct SearchStep {
  int evaluation = 0;      // 1-based, the search's own count; 0 for a difference point
  Point x;
  bool difference = false;  // a finite-difference point of the step before
  Evaluation::Result result = Evaluation::Result::kFailed;
  std::optional<double> objective;  // the output, unscaled
  std::vector<double> constraints;  // each constraint's output, unscaled
  std::vector<double> gradient;     // d objective / d variables (empty: none used)
  bool feasible = false;            // solved and within every constraint's tolerance
  std::vector<std::string> active;  // an adaptive sweep's: the watched bounds that hold
  int64_t id = 0;
};

}  // namespace cavopt::design
