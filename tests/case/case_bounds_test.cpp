// The order of cases by their bounds (case/case_bounds.hpp): tighter or
// equal in every constraint's bound, equal in all else.
#include "case/case_bounds.hpp"

#include <gtest/gtest.h>

namespace cavopt {
namespace {

CaseSpec With(std::initializer_list<std::pair<const char*, ParamValue>> values) {
  CaseSpec s;
  std::string why;
  for (const auto& [name, v] : values) EXPECT_TRUE(s.Set(name, v, &why)) << name << ": " << why;
  return s;
}

TEST(CaseBounds, ACeilingIsTighterWhenSmallerAndNoneIsTheLoosest) {
  const CaseSpec q1300 = With({{"heat_load_max_mj_m2", 1300.0}});
  const CaseSpec q1400 = With({{"heat_load_max_mj_m2", 1400.0}});
  const CaseSpec none;
  EXPECT_TRUE(IsTighterOrEqual(q1300, q1400));
  EXPECT_FALSE(IsTighterOrEqual(q1400, q1300));
  EXPECT_TRUE(IsTighterOrEqual(q1400, none));
  EXPECT_FALSE(IsTighterOrEqual(none, q1400));
  EXPECT_TRUE(IsTighterOrEqual(q1300, q1300));
  EXPECT_TRUE(IsTighterOrEqual(none, none));
}

TEST(CaseBounds, AFloorIsTighterWhenLarger) {
  const CaseSpec low = With({{"q_min_kpa", 11.97}});
  const CaseSpec high = With({{"q_min_kpa", 23.94}});
  EXPECT_TRUE(IsTighterOrEqual(high, low));
  EXPECT_FALSE(IsTighterOrEqual(low, high));
}

TEST(CaseBounds, EveryBoundMustBeTighterOrEqual) {
  // Tighter in Q_max, looser in q_min: neither contains the other.
  const CaseSpec a = With({{"heat_load_max_mj_m2", 1300.0}, {"q_min_kpa", 11.97}});
  const CaseSpec b = With({{"heat_load_max_mj_m2", 1400.0}, {"q_min_kpa", 23.94}});
  EXPECT_FALSE(IsTighterOrEqual(a, b));
  EXPECT_FALSE(IsTighterOrEqual(b, a));
  const CaseSpec c = With({{"heat_load_max_mj_m2", 1300.0}, {"q_min_kpa", 23.94}, {"alpha_max_deg", 30.0}});
  const CaseSpec d = With({{"heat_load_max_mj_m2", 1400.0}, {"q_min_kpa", 23.94}, {"alpha_max_deg", 35.0}});
  EXPECT_TRUE(IsTighterOrEqual(c, d));
}

TEST(CaseBounds, AnyOtherParameterMustBeEqual) {
  // A vehicle's parameter (ld_max has a trend, but is no bound), a weight
  // and the mesh: different problems, whatever their bounds.
  const CaseSpec q1300 = With({{"heat_load_max_mj_m2", 1300.0}});
  EXPECT_FALSE(IsTighterOrEqual(With({{"heat_load_max_mj_m2", 1300.0}, {"ld_max", 2.0}}), q1300));
  EXPECT_FALSE(IsTighterOrEqual(With({{"heat_load_max_mj_m2", 1300.0}, {"k3", 1.0}}), q1300));
  EXPECT_FALSE(IsTighterOrEqual(With({{"heat_load_max_mj_m2", 1200.0}, {"nodes", int64_t{81}}}), q1300));
}

}  // namespace
}  // namespace cavopt
