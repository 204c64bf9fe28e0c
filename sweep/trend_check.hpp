// Trend checks of one-parameter sweeps (issue 13): where J moves against the
// direction a user would expect from a limit being tightened or loosened, a
// weight raised or the vehicle made better. A flag says where to look (a case
// that landed on another local optimum, most often), not that it is wrong.
//
//   for (const TrendFlag& f : CheckTrends(reader)) std::cout << f.ToString() << "\n";
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "results_schema/results_reader.hpp"

namespace cavopt {

/// The expected sign of dJ/dp for a case parameter: +1 (J rises with it: a
/// weight, a floor such as q_min), -1 (J falls: a ceiling such as Q_max or
/// the load limit, a better (L/D)max), none (no expectation: nodes, mass...).
std::optional<int> ExpectedTrend(const std::string& parameter);

struct TrendFlag {
  std::string study, parameter;
  double from_value = 0, to_value = 0;  // the parameter, in its study-file unit (inf = none)
  double from_J = 0, to_J = 0;
  int64_t from_job = 0, to_job = 0;
  std::string ToString() const;
};

/// A case's post-optimal dJ/dp (issue 15) against the secant through its
/// neighbours along its sweep, (J_next - J_prev) / (p_next - p_prev) (at an
/// end of the sweep, the one neighbour). A disagreement says the case, or a
/// neighbour, sits on another local optimum, or the step is too coarse for
/// the curvature.
struct SensitivityComparison {
  std::string study, parameter;
  double value = 0;   // the parameter, in its study-file unit
  int64_t job = 0;
  double J = 0;
  double dj_dp = 0;   // stored, per study-file unit
  double secant = 0;
  /// Same sign and within a factor of 2 (or both below 1e-6 J per unit of p).
  bool agrees = false;
  std::string ToString() const;
};

struct TrendReport {
  int sweeps = 0;  // (study, parameter) sweeps checked
  int pairs = 0;   // adjacent pairs of cases checked
  std::vector<TrendFlag> flags;
  /// Every case of those sweeps with a stored sensitivity to its parameter.
  std::vector<SensitivityComparison> sensitivities;
  int SensitivityDisagreements() const;
};

/// Per registered study: its cases that differ from the study's most common
/// value of every parameter in one parameter alone, ordered by it; each
/// adjacent pair of converged cases whose J moves against ExpectedTrend by
/// more than `tolerance` (relative), or by more than the larger
/// mesh_tolerance of the two where a case is on an adaptive mesh (which
/// resolves J no closer), is flagged, and each case's dJ/dp is set against
/// its neighbours' secant.
TrendReport CheckTrends(const ResultsReader& reader, double tolerance = 1e-6);

}  // namespace cavopt
