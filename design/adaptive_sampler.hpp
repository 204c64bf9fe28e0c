// An adaptive one-parameter sweep (issue 38): a trade curve J(p) over
// [min, max], sampled where it bends. It starts from a few evenly spaced
// points and inserts the midpoint of every interval between neighbours
// that is not resolved:
//
//  * the secant through the two ends disagrees with their tangents (dJ/dp
//    from the certificate): E = h max(|s - J'a|, |s - J'b|) / 4 above the
//    tolerance. For a smooth curve E is, to second order, h^2 |J''| / 8,
//    the error of the chord at the midpoint (the straight line a plotted
//    CSV draws; the cubic Hermite through the ends is better by O(h^2)). Two
//    ends on different optima (a jump in J, or tangents that no chord
//    matches) keep E large, so the interval is split until it is narrower
//    than the resolution;
//  * the sets of active bounds at the ends differ (a kink): split until
//    the bracket is at most the resolution wide, then kept as a breakpoint;
//  * one end solved and the other not (failed or infeasible): split the
//    same way, kept as a breakpoint of the feasible range.
//
// The points are inserted in rounds (all unresolved intervals at once, the
// worst first when the budget is short), and the sweep is a function of the
// stored evaluations (a replay): each call walks the rounds from the start
// points through the lookup and returns the points of the first round that
// is not fully evaluated. So a resumed sweep re-solves nothing and inserts
// the same points, with any number of workers. On a log scale the sampler
// works in u = log10 p: midpoints are geometric, widths and the resolution
// in decades, tangents dJ/du = p ln(10) dJ/dp.
//
//   AdaptiveSweep a;
//   a.parameter = {"heat_load_max_mj_m2", 1000, 2400};
//   a.resolution = 5;                         // MJ/m^2: breakpoints to 5
//   AdaptiveOutcome o = ReplayAdaptive(a, lookup);   // o.missing: solve next
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "design/search_problem.hpp"

namespace cavopt::design {

struct AdaptiveSweep {
  /// The swept parameter and its interval (the start and tolerance of
  /// SearchVariable are not used).
  SearchVariable parameter;
  bool log_scale = false;
  int start_points = 5;        // evenly spaced, ends included (>= 2)
  /// An interval is resolved when E <= tolerance * max(|Ja|, |Jb|) +
  /// absolute_tolerance (relative, so that curves spanning decades of J are
  /// drawn to the same digits).
  double tolerance = 0.01;
  double absolute_tolerance = 0.0;
  /// The narrowest interval split, in the parameter's units (log: decades);
  /// none: 1e-3 of the range.
  std::optional<double> resolution;
  int max_evaluations = 40;    // points in all, the start ones included
  /// The bounds whose activity marks a breakpoint (Evaluation::active names);
  /// empty: every bound an evaluation reports.
  std::vector<std::string> bounds;
  double Resolution() const;
  /// The watched bounds that hold in `e` (sorted).
  std::vector<std::string> Active(const Evaluation& e) const;
  /// The sweep's coordinate of a parameter value, and back.
  double U(double p) const;
  double P(double u) const;
  std::vector<double> StartPoints() const;
  /// Every field in range; why names the field.
  bool IsValid(std::string* why) const;
};

/// Where neighbours' active bounds differ, where the curve ends (one
/// neighbour solved, the other not), or where it jumps (two neighbours as
/// close as the resolution whose secant still disagrees with their
/// tangents: different optima, or a change of a bound not watched),
/// bracketed by the two.
struct Breakpoint {
  enum class Kind { kActiveSet, kFeasibility, kJump };
  Kind kind = Kind::kActiveSet;
  double lo = 0, hi = 0;  // parameter values of the bracket's ends
  int64_t lo_id = 0, hi_id = 0;
  /// kActiveSet: the bounds that hold at hi and not at lo, and the reverse.
  /// kFeasibility: which end is solved and what the other ended with.
  std::vector<std::string> added, removed;
  bool solved_below = true;              // kFeasibility: lo is the solved end
  Evaluation::Result other = Evaluation::Result::kFailed;
  bool resolved = false;                 // narrower than the resolution
  double Width() const { return hi - lo; }
};
const char* ToString(Breakpoint::Kind k);

struct AdaptiveOutcome {
  enum class State { kRunning, kResolved, kBudget };
  State state = State::kRunning;
  std::vector<SearchStep> path;           // the evaluated points, by value (evaluation: order asked)
  std::vector<Breakpoint> breakpoints;    // by value
  std::vector<Point> missing;             // the round to solve next
  int rounds = 0;                         // rounds of insertion walked (0: the start points)
  /// The largest E / bound between neighbours that are both solved with
  /// the same watched bounds holding (a jump's included; 0: none to judge).
  double worst_ratio = 0;
  bool Finished() const { return missing.empty(); }
};
const char* ToString(AdaptiveOutcome::State s);

AdaptiveOutcome ReplayAdaptive(const AdaptiveSweep& sweep, const EvaluationLookup& lookup);

/// The cubic Hermite interpolant, in the sweep's coordinate, through the
/// solved points of `path` (x, J, dJ/dp) at p; none outside them, across an
/// unsolved point, or where a tangent is missing.
std::optional<double> HermiteAt(const AdaptiveSweep& sweep, const std::vector<SearchStep>& path, double p);

}  // namespace cavopt::design
