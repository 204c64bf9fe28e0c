// dJ/dp as stored, per study-file unit (issue 33: the unit factors were
// checked against real solves only for q_min): for the heat-load limit
// (MJ/m^2) and a degree-valued key (gamma_f_deg), the stored value agrees
// with the secant of two real solves a small step either side, each set
// through the study-file key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "case/case_spec.hpp"
#include "case/result_records.hpp"

namespace cavopt {
namespace {

CaseSpec Spec(const std::string& key, double value) {
  CaseSpec s;
  std::string why;
  EXPECT_TRUE(s.Set("nodes", int64_t{30}, &why)) << why;
  EXPECT_TRUE(s.Set("heat_load_max_mj_m2", 2000.0, &why)) << why;  // binds: the free optimum loads 2304.5
  if (!key.empty()) {
    EXPECT_TRUE(s.Set(key, value, &why)) << why;
  }
  return s;
}

TEST(SensitivityUnits, StoredPerStudyUnitAgreesWithSecantsOfRealSolves) {
  const CaseSpec centre = Spec("", 0.0);
  const CaseResult c = SolveCase(centre.SolverOptions(), centre.Parameters(), centre.Nodes());
  ASSERT_TRUE(c.Converged()) << c.summary.message;
  const std::vector<SensitivityRecord> stored = SensitivityRecordsOf(c);
  const CaseSeed seed = c.AsSeed(centre.Parameters());
  for (const std::string key : {"heat_load_max_mj_m2", "gamma_f_deg"}) {
    const double value = centre.Real(key), step = 1e-3 * std::abs(value);
    double j[2];
    for (int side = 0; side < 2; ++side) {
      const CaseSpec s = Spec(key, value + (side ? step : -step));
      const CaseResult r = SolveCase(s.SolverOptions(), s.Parameters(), s.Nodes(), &seed);
      ASSERT_TRUE(r.Converged()) << key << " " << r.summary.message;
      EXPECT_NEAR(r.metrics.tf_s, c.metrics.tf_s, 0.01 * c.metrics.tf_s) << key;  // the same optimum
      j[side] = r.summary.objective;
    }
    const double secant = (j[1] - j[0]) / (2 * step);
    const auto rec = std::find_if(stored.begin(), stored.end(),
                                  [&](const SensitivityRecord& x) { return x.parameter == key; });
    ASSERT_NE(rec, stored.end()) << key;
    // Measured: -9.3268e-6 per MJ/m^2 against -9.3294e-6 (2.8e-4), and
    // -6.81577e-4 per deg against -6.81575e-4 (3e-6). A factor off (rad for
    // deg: 57x; J/m^2 for MJ/m^2: 1e6x) is far outside 1 %.
    EXPECT_GT(std::abs(secant), 1e-4 * c.summary.objective / std::abs(value)) << key;
    EXPECT_NEAR(rec->dj_dp, secant, 0.01 * std::abs(secant)) << key;
  }
}

}  // namespace
}  // namespace cavopt
