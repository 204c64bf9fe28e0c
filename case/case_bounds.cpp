#include "case/case_bounds.hpp"

#include <cmath>
#include <limits>

namespace cavopt {

namespace {

// A bound's value with "none" (an unset optional) as the loosest: +inf for
// a ceiling, -inf for a floor.
double BoundValue(const ParamValue& v, int trend) {
  if (const double* x = std::get_if<double>(&v)) return *x;
  if (const int64_t* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  return trend < 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
}

}  // namespace

bool IsTighterOrEqual(const CaseSpec& tighter, const CaseSpec& looser) {
  const std::vector<ParamInfo>& table = CaseParameterTable();
  const std::vector<ParamValue>& a = tighter.values();
  const std::vector<ParamValue>& b = looser.values();
  for (size_t i = 0; i < table.size(); ++i) {
    const ParamInfo& p = table[i];
    if (p.role != ParamRole::kBound || p.trend == 0) {
      if (a[i] != b[i]) return false;
      continue;
    }
    // A ceiling (trend -1: a larger one lowers J) is tighter when smaller.
    const double ta = BoundValue(a[i], p.trend), tb = BoundValue(b[i], p.trend);
    if (p.trend < 0 ? ta > tb : ta < tb) return false;
  }
  return true;
}

}  // namespace cavopt
