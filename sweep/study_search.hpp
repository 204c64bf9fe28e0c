// A study's [[search]] blocks (issue 36), parsed: a design search over case
// parameters (design/optimize_search.hpp) or a feasibility frontier
// (design/frontier_search.hpp), with the case each of its points is.
//
//   [[search]]
//   name = "smallest_qmax"                  # letters, digits, _ and -
//   kind = "optimize"                       # or "frontier"
//   algorithm = "LD_SLSQP"                  # any NLopt algorithm, by name
//   minimize = "heat_load_max_mj_m2"        # or maximize = "...": an output or a variable
//   variables = { heat_load_max_mj_m2 = { min = 1200, max = 2300, start = 2000, tolerance = 1 } }
//   constraints = ["J <= 0.01"]             # on outputs (SearchOutputs)
//   max_evaluations = 30                    # also f_tolerance, constraint_tolerance, difference_step
//   fixed = { q_min_kpa = 20.0 }            # the search's cases: [base] with these
//   extra_starts = ["bank_low"]             # round-1 starts of its cases besides the study's
//
//   [[search]]
//   name = "qmin_qmax"
//   kind = "frontier"
//   over = { q_min_kpa = [11.97, 20, 30] }  # optional: one point at the base without it
//   searched = { heat_load_max_mj_m2 = { min = 500, max = 2300, tolerance = 10 } }
//   feasible = "above"                      # the end expected feasible ("above" or "below")
//   max_evaluations = 20                    # per frontier point
//
//   [[search]]
//   name = "nominal"                        # issue 37: the reachable targets from the entry
//   kind = "footprint"
//   azimuths_deg = [-30, -15, 0, 15, 30]    # rays from the entry, clockwise from its heading
//   range_km = { min = 500, max = 8000, tolerance = 25 }
//   reference_km = 2800                     # expected reachable on every ray (default the spec target's)
//   max_evaluations = 20                    # per ray and side
//   start_on_seed_mesh = true               # a probe refines from its seed's mesh (default false)
//   retry_failed_end = true                 # a failed far end probed again from beside the reached one
//   march_step_km = 1600                    # march out from the reference, steps up to this (default: bisect)
//
//   [[sweep]]                               # issue 38: a trade curve sampled where it bends
//   kind = "adaptive"
//   name = "qmax_curve"
//   parameter = { heat_load_max_mj_m2 = { min = 1000, max = 2400 } }
//   scale = "linear"                        # or "log" (midpoints geometric)
//   start_points = 5                        # evenly spaced, ends included
//   tolerance = 0.01                        # on J, relative (also absolute_tolerance)
//   resolution = 5                          # breakpoints bracketed to this (log: decades)
//   max_evaluations = 40                    # cases in all
//   bounds = ["heat_load_max_mj_m2", "alpha_max_deg"]  # whose activity marks breakpoints (default: all)
//   extra_starts = ["guess"]                # and fixed = { ... }, as a search's
//
// A footprint is two frontiers over the rays (kFrontier, named
// "<name>-far" and "<name>-near"): the farthest reachable range, feasible
// below, from the reference up; the nearest, feasible above, from it down.
// Their points are (ray_azimuth_deg, ray_range_km), and their cases move
// the target there (core/boundary_geometry.hpp, TargetOnRay).
#pragma once

#include <string>
#include <vector>

#include "case/case_spec.hpp"
#include "design/adaptive_sampler.hpp"
#include "design/frontier_search.hpp"
#include "design/optimize_search.hpp"

namespace cavopt {

struct StudySearch {
  enum class Kind { kOptimize, kFrontier, kAdaptive };
  std::string name;
  Kind kind = Kind::kOptimize;
  design::OptimizeSearch optimize;  // kind kOptimize
  design::FrontierSearch frontier;  // kind kFrontier
  design::AdaptiveSweep adaptive;   // kind kAdaptive (a [[sweep]] kind = "adaptive")
  CaseSpec base;                    // [base] with the block's `fixed` keys
  /// Round-1 starts each of its cases makes besides the planned one and
  /// the study's (guess variants, core/initial_guess.hpp): the CAV's
  /// optimum family hangs on the start (issue 34), and a search steered
  /// by a higher family answers another question.
  std::vector<std::string> extra_starts;
  int line = 0;                     // of the block
  /// Non-empty: the footprint this frontier is half of (its block's name).
  std::string footprint;
  /// A footprint's probes refine from their seed's mesh (its key
  /// start_on_seed_mesh; DesignCaseSource::StartsOnSeedMesh).
  bool start_on_seed_mesh = false;
  /// The case parameters of a point, in its order.
  std::vector<std::string> Variables() const;
  /// The case a point is: the base with each variable set.
  CaseSpec CaseAt(const design::Point& x) const;
  /// Whether `spec` is one of the search's points (the base with only its
  /// variables, or for a footprint only the target, moved).
  bool Owns(const CaseSpec& spec) const;
  /// One line: "minimize heat_load_max_mj_m2 over heat_load_max_mj_m2 in
  /// [1200, 2300] subject to J <= 0.01 (LD_SLSQP)".
  std::string Describe() const;
};
const char* ToString(StudySearch::Kind k);

/// A footprint's frontier variables: the ray's bearing and the range on it.
inline constexpr const char* kRayAzimuthKey = "ray_azimuth_deg";
inline constexpr const char* kRayRangeKey = "ray_range_km";

/// The case's inequality bounds, by their sensitivities' names
/// (solution_sensitivity.parameter): those whose activity an adaptive sweep
/// watches by default (the others are equalities, always holding).
const std::vector<std::string>& InequalityBounds();

/// The stored outputs a search may optimize or constrain (the `solution`
/// table's columns of the same names; J is cost_J), besides its variables.
const std::vector<std::string>& SearchOutputs();
/// The outputs of a guided flight (a search whose cases are guidance
/// flights, mode = "guidance", from its `guidance_run` row): its miss
/// (e_pos_m: |r(impact) - r_f|), its speed miss, and the miss along and
/// across track.
const std::vector<std::string>& GuidedFlightOutputs();

}  // namespace cavopt
