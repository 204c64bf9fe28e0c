// A feasibility frontier: for each value of one parameter (swept), where
// along an interval of another (searched) the problem stops being feasible,
// by bracketing and bisection to a width. Like the optimizing search it is
// a function of the evaluations made (a replay): each call walks every
// point's bisection from its ends through the stored evaluations and
// returns the next point of each that is not evaluated, so the points
// advance together (one solve each per round) and a resumed frontier
// re-solves nothing.
//
// The expected-feasible end of the interval is evaluated first and the
// other end after it, so the far end and every midpoint are seeded from a
// feasible neighbour (the run seeds a case from its nearest solved one).
// A midpoint that is feasible moves the feasible end; one classified
// infeasible (Evaluation::Result::kInfeasible) moves the other; one that
// failed otherwise moves the other end too, but the bracket then says its
// far end is unclassified (FrontierPoint::State::kUnclassified) instead of
// claiming infeasibility (unless FrontierSearch::retry_failed_end finds
// out more).
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "design/search_problem.hpp"

namespace cavopt::design {

struct FrontierSearch {
  /// The swept parameter and its values (empty name: one frontier point).
  std::string swept;
  std::vector<double> values;
  /// The searched parameter over [min, max]; its tolerance is the bracket
  /// width to reach (SearchVariable::Tolerance).
  SearchVariable searched;
  /// Which end is expected feasible (evaluated first): true the upper.
  bool feasible_above = true;
  int max_evaluations = 30;  // per frontier point
  /// When the bracket reaches the width with its far end failed (not
  /// classified), evaluate once more one tolerance beyond the feasible end
  /// (halfway to the far end if that is exactly where it lies):
  /// a new case, seeded from its nearest solved one (the feasible end),
  /// where the failed end may have been seeded from far away when the
  /// bracket was wide. Classified there: the bracket ends there. Solved:
  /// the failed end was the solver's, and the walk marches on from it in
  /// doubling steps until a step is not solved, then bisects again (and may
  /// retry again). A footprint's key retry_failed_end sets it (issue 37).
  bool retry_failed_end = false;
  /// Instead of evaluating the far end and bisecting the whole interval,
  /// march out from the expected-feasible end in doubling steps (one
  /// tolerance, two, four, ..., at most `march_max_step`; 0: no cap), each
  /// seeded from the last reached, and bisect between the last reached and
  /// the first step not reached. A probe seeded from thousands of
  /// kilometres away fails slowly and says nothing (issue 37: in the
  /// footprint study one wave of such midpoints, 64 probes 6000 km from
  /// their seeds, ran for over 7 minutes, most ending in restoration
  /// failure). A footprint's key march_step_km sets it and the cap.
  bool march = false;
  double march_max_step = 0.0;
  /// The variables of a point: {swept, searched}, or {searched} alone.
  std::vector<std::string> Names() const;
  Point At(std::optional<double> swept_value, double searched_value) const;
  bool IsValid(std::string* why) const;
};

struct FrontierPoint {
  /// kRunning: evaluations to come; kBracketed: a feasible and an
  /// infeasible case at most the tolerance apart; kUnclassified: the same
  /// with the far end failed but not classified infeasible; kAllFeasible /
  /// kNoneFeasible: both ends feasible (`feasible` then the far end: the
  /// frontier lies beyond the interval) / neither; kBudget: evaluations ran
  /// out before the width was reached.
  enum class State { kRunning, kBracketed, kUnclassified, kAllFeasible, kNoneFeasible, kBudget };
  State state = State::kRunning;
  std::optional<double> swept_value;
  std::optional<double> feasible, other;  // the bracket's ends (searched values)
  int64_t feasible_id = 0, other_id = 0;
  Evaluation::Result other_result = Evaluation::Result::kFailed;
  int evaluations = 0;
  double Width() const { return feasible && other ? std::fabs(*feasible - *other) : NAN; }
};
const char* ToString(FrontierPoint::State s);

struct FrontierOutcome {
  std::vector<FrontierPoint> points;  // in the order of `values`
  std::vector<Point> missing;         // at most one per point still running
  std::vector<SearchStep> path;       // every evaluation, point by point
  bool Finished() const { return missing.empty(); }
};

FrontierOutcome ReplayFrontier(const FrontierSearch& search, const EvaluationLookup& lookup);

}  // namespace cavopt::design
