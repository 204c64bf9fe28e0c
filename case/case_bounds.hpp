// The order of cases by their constraints' bounds: a case whose every bound
// (ParamRole::kBound with an expected trend) is as tight as another's or
// tighter, and which equals it in every other parameter, has a feasible set
// inside the other's. Its solution then meets every constraint of the other
// case, so the other's optimum is at most its J (the optimum can only fall
// as a bound is loosened). A design search seeds from it for that reason
// (sweep/design_case_source.hpp).
#pragma once

#include "case/case_spec.hpp"

namespace cavopt {

/// True if `tighter` equals `looser` in every parameter but bounds, and
/// each bound of `tighter` is at least as tight: a ceiling (trend -1, e.g.
/// heat_load_max_mj_m2, unset = none) no larger, a floor (trend +1,
/// q_min_kpa) no smaller. A case is tighter-or-equal to itself.
bool IsTighterOrEqual(const CaseSpec& tighter, const CaseSpec& looser);

}  // namespace cavopt
