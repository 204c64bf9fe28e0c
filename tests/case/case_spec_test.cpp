#include "case/case_spec.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace cavopt {
namespace {

TEST(CaseSpec, DefaultsAreTheSpecsNominalCase) {
  const CaseSpec s;
  const CavParameters p = s.Parameters(), n = CavParameters::Nominal();
  EXPECT_EQ(s.Nodes(), 100);
  EXPECT_EQ(p.k1, n.k1);
  EXPECT_EQ(p.k3, n.k3);
  EXPECT_DOUBLE_EQ(p.q_min, n.q_min);
  EXPECT_FALSE(p.heat_load_max.has_value());
  EXPECT_DOUBLE_EQ(p.model.LdMax(), n.model.LdMax());
  EXPECT_DOUBLE_EQ(p.alpha_max, n.alpha_max);
  EXPECT_DOUBLE_EQ(p.gamma_f, n.gamma_f);
  EXPECT_EQ(p.branch, BankBranch::kNegative);
  std::string why;
  EXPECT_TRUE(s.IsValid(&why)) << why;
}

// limit_path (schema v18): on by default, and a case at the default keeps
// the identity it had before the key existed. Off, a failure at the limit is
// judged by the heat check instead (issue 36).
TEST(CaseSpec, TheLimitPathKeyTurnsTheLimitPathOffAndIsAbsentAtItsDefault) {
  CaseSpec s;
  EXPECT_TRUE(s.SolverOptions().limit_path.enabled);
  EXPECT_FALSE(s.SolverOptions().heat.enabled);
  EXPECT_EQ(s.CanonicalText().find("limit_path"), std::string::npos);
  const std::string before = s.Hash();
  std::string why;
  ASSERT_TRUE(s.Set("limit_path", false, &why)) << why;
  EXPECT_FALSE(s.SolverOptions().limit_path.enabled);
  EXPECT_TRUE(s.SolverOptions().heat.enabled);
  EXPECT_NE(s.Hash(), before);
  EXPECT_NE(s.CanonicalText().find("limit_path=false"), std::string::npos) << s.CanonicalText();
}

// The entry and the target (schema v19, issue 37): at their defaults a case
// keeps the spec's vectors to the bit and the identity it had before the
// keys existed; set, they move the ends and the identity.
TEST(CaseSpec, TheEndKeysKeepTheSpecsVectorsAtTheirDefaults) {
  CaseSpec s;
  const std::string before = s.Hash();
  const CavParameters n = CavParameters::Nominal();
  std::string why;
  // Written out at their defaults: the same case, the same vectors.
  for (const auto& [key, value] : std::vector<std::pair<const char*, double>>{
           {"entry_altitude_km", 37.0}, {"entry_speed_mps", 7137.9}, {"entry_gamma_deg", 0.0},
           {"entry_heading_deg", 90.0}})
    ASSERT_TRUE(s.Set(key, value, &why)) << why;
  EXPECT_EQ(s.Hash(), before);
  EXPECT_EQ(s.Parameters().r0, n.r0);
  EXPECT_EQ(s.Parameters().v0, n.v0);
  EXPECT_EQ(s.Parameters().rf, n.rf);
  EXPECT_EQ(s.CanonicalText().find("target_"), std::string::npos);
  EXPECT_EQ(s.CanonicalText().find("entry_"), std::string::npos);
  // Moved: the target 2500 km along the track, the entry 5 km higher.
  ASSERT_TRUE(s.Set("target_downrange_km", 2500.0, &why)) << why;
  ASSERT_TRUE(s.Set("entry_altitude_km", 42.0, &why)) << why;
  EXPECT_TRUE(s.IsValid(&why)) << why;
  EXPECT_NE(s.Hash(), before);
  const CavParameters p = s.Parameters();
  EXPECT_NEAR(TargetOf(p).downrange, 2500e3, 1e-6);
  EXPECT_NEAR(TargetOf(p).crossrange, 0.0, 1e-6);
  EXPECT_NEAR(EntryOf(p).altitude, 42e3, 1e-6);
  EXPECT_NEAR(EntryOf(p).speed, 7137.9, 1e-9);
  EXPECT_DOUBLE_EQ(s.Target().downrange, 2500e3);
  EXPECT_NE(s.CanonicalText().find("target_downrange_km=2500\n"), std::string::npos) << s.CanonicalText();
}

// Bad targets and absurd entries are refused, naming the key and why.
TEST(CaseSpec, BadTargetsAndAbsurdEntriesAreRefused) {
  auto refused = [](std::vector<std::pair<const char*, double>> keys) {
    CaseSpec s;
    std::string why;
    for (const auto& [k, v] : keys)
      if (!s.Set(k, v, &why)) return why;
    EXPECT_FALSE(s.IsValid(&why));
    return why;
  };
  std::string why = refused({{"target_downrange_km", 25000.0}});
  EXPECT_EQ(why.rfind("target_downrange_km:", 0), 0u) << why;
  EXPECT_NE(why.find("half the Earth's circumference (20037.5"), std::string::npos) << why;
  why = refused({{"target_crossrange_km", -12000.0}});
  EXPECT_EQ(why.rfind("target_crossrange_km:", 0), 0u) << why;
  EXPECT_NE(why.find("quarter"), std::string::npos) << why;
  why = refused({{"target_downrange_km", 3.0}, {"target_crossrange_km", 4.0}});  // 5 km from the entry
  EXPECT_NE(why.find("the target lies 5"), std::string::npos) << why;
  EXPECT_NE(why.find("at least 10 km"), std::string::npos) << why;
  why = refused({{"entry_altitude_km", -5.0}});
  EXPECT_EQ(why.rfind("entry_altitude_km: must lie in [10, 300]", 0), 0u) << why;
  why = refused({{"entry_speed_mps", 20000.0}});
  EXPECT_EQ(why.rfind("entry_speed_mps: must lie in", 0), 0u) << why;
  why = refused({{"entry_gamma_deg", 95.0}});
  EXPECT_EQ(why.rfind("entry_gamma_deg: must lie in", 0), 0u) << why;
  // An entry too high or too slow for q_min: the dynamic pressure says so.
  why = refused({{"entry_altitude_km", 120.0}});
  EXPECT_EQ(why.rfind("q_min_kpa: must be below the entry dynamic pressure", 0), 0u) << why;
}

TEST(CaseSpec, SetConvertsUnitsAndAppliesTheLdRule) {
  CaseSpec s;
  std::string why;
  ASSERT_TRUE(s.Set("q_min_kpa", 23.94, &why)) << why;
  ASSERT_TRUE(s.Set("heat_load_max_mj_m2", int64_t{1600}, &why)) << why;  // integers are reals
  ASSERT_TRUE(s.Set("ld_max", 2.2, &why)) << why;
  const CavParameters p = s.Parameters();
  EXPECT_DOUBLE_EQ(p.q_min, 23940.0);
  EXPECT_DOUBLE_EQ(*p.heat_load_max, 1.6e9);
  EXPECT_NEAR(p.model.LdMax(), 2.2, 1e-12);
  EXPECT_NEAR(p.model.ClStar(), std::sqrt(0.043), 1e-12);  // spec §10 keeps C_L*
  EXPECT_TRUE(s.IsValid(&why)) << why;
}

// Every model parameter has one key, whose unit turns the key's value into
// the SI value Parameters() sets and the sensitivity's per-key factor.
TEST(CaseSpec, EachModelParameterHasOneKeyWithItsUnit) {
  for (int i = 0; i < int(CaseParameter::kCount); ++i) {
    const auto c = static_cast<CaseParameter>(i);
    int rows = 0;
    for (const ParamInfo& info : CaseParameterTable()) rows += info.model == c;
    EXPECT_EQ(rows, 1) << ToString(c);
    const ParamInfo& info = CaseParameterOf(c);
    EXPECT_EQ(StudyKeyOf(c).name, info.name);
    EXPECT_EQ(StudyKeyOf(c).si_per_unit, info.unit.si_per_unit) << info.name;
    EXPECT_TRUE(info.unit.suffix.empty() || info.name.ends_with(info.unit.suffix)) << info.name;
  }
  EXPECT_EQ(CaseParameterOf(CaseParameter::kQMin).unit.si_per_unit, 1e3);
  EXPECT_EQ(CaseParameterOf(CaseParameter::kHeatLoadMax).unit.si_per_unit, 1e6);
  CaseSpec s;
  std::string why;
  ASSERT_TRUE(s.Set("alpha_max_deg", 30.0, &why)) << why;
  ASSERT_TRUE(s.Set("mass_kg", 1000.0, &why)) << why;
  const CavParameters p = s.Parameters();
  EXPECT_EQ(p.alpha_max, 30.0 * M_PI / 180.0);
  EXPECT_EQ(p.model.mass, 1000.0);
}

TEST(CaseSpec, LabelsAndErrorNamesComeFromTheTable) {
  EXPECT_EQ(ParamLabel(*FindCaseParameter("q_min_kpa")), "q min [kPa]");
  EXPECT_EQ(ParamLabel(*FindCaseParameter("u_alpha_max_deg_s")), "u alpha max [deg/s]");
  EXPECT_EQ(ParamLabel(*FindCaseParameter("cl_alpha")), "cl alpha [1/rad]");
  EXPECT_EQ(ParamLabel(*FindCaseParameter("nodes")), "nodes");
  EXPECT_EQ(KeyOfModelField("heat_load_max"), "heat_load_max_mj_m2");
  EXPECT_EQ(KeyOfModelField("speed_f"), "speed_f_mps");
  EXPECT_EQ(KeyOfModelField("alpha_f"), "alpha_max_deg");
  EXPECT_EQ(KeyOfModelField("sigma_bound"), "sigma_bound");  // no key sets it
  // The segments range is the core's.
  EXPECT_EQ(FindCaseParameter("segments")->max, MeshOptions::kMaxSegments);
  CaseSpec s;
  std::string why;
  EXPECT_TRUE(s.Set("segments", int64_t{MeshOptions::kMaxSegments}, &why)) << why;
  EXPECT_FALSE(s.Set("segments", int64_t{MeshOptions::kMaxSegments + 1}, &why));
}

TEST(CaseSpec, RejectsBadValuesNamingTheParameter) {
  CaseSpec s;
  std::string why;
  EXPECT_FALSE(s.Set("nodes", int64_t{2}, &why));
  EXPECT_EQ(why.rfind("nodes:", 0), 0u) << why;
  EXPECT_FALSE(s.Set("k1", -1.0, &why));
  EXPECT_EQ(why.rfind("k1:", 0), 0u) << why;
  EXPECT_FALSE(s.Set("k2", std::string("one"), &why));
  EXPECT_NE(why.find("must be a number"), std::string::npos) << why;
  EXPECT_FALSE(s.Set("q_min", 1.0, &why));
  EXPECT_NE(why.find("unknown"), std::string::npos) << why;
  EXPECT_FALSE(s.Set("branch", std::string("left"), &why));
  // A linear solver Ipopt cannot run here is refused when set, not by Ipopt
  // at solve time (issue 33, item 12).
  EXPECT_FALSE(s.Set("linear_solver", std::string("ma27"), &why));
  EXPECT_EQ(why.rfind("linear_solver:", 0), 0u) << why;
  EXPECT_TRUE(s.Set("linear_solver", std::string("cavopt"), &why)) << why;
  EXPECT_TRUE(s.Set("linear_solver", std::string("mumps"), &why)) << why;
  ASSERT_TRUE(s.Set("q_min_kpa", 500.0, &why));  // in range alone ...
  EXPECT_FALSE(s.IsValid(&why));                 // ... but above the entry q
  EXPECT_EQ(why.rfind("q_min_kpa:", 0), 0u) << why;
  CaseSpec t;
  ASSERT_TRUE(t.Set("ld_max", 2.0, &why));
  ASSERT_TRUE(t.Set("cd0", 0.05, &why));
  EXPECT_FALSE(t.IsValid(&why));
  EXPECT_EQ(why.rfind("ld_max:", 0), 0u) << why;
}

TEST(CaseSpec, HashIsStableAndSeparatesCases) {
  CaseSpec a, b;
  std::string why;
  EXPECT_EQ(a.Hash(), b.Hash());
  EXPECT_EQ(a.Hash().size(), 64u);
  ASSERT_TRUE(b.Set("k1", 1.0000000000000002, &why));  // one ulp away
  EXPECT_NE(a.Hash(), b.Hash());
  ASSERT_TRUE(b.Set("k1", int64_t{1}, &why));  // 1 and 1.0 are the same case
  EXPECT_EQ(a.Hash(), b.Hash());
  // Pinned: the identity must not drift between versions, or re-runs would
  // solve stored cases again. Changing it needs a schema migration.
  EXPECT_EQ(a.CanonicalText().rfind("nodes=100\nk1=1\nk2=1\nk3=0.10000000000000001\n", 0), 0u);
  EXPECT_EQ(a.Hash(), "acccc676376ea31a7a83c9b4510d3cab6b056be4891772b3e43a1dbfd9468bf9");
}

TEST(CaseSpec, GuidanceParametersJoinTheIdentityOnlyWhenSet) {
  CaseSpec a;
  EXPECT_EQ(a.CanonicalText().find("mass_offset"), std::string::npos);
  EXPECT_EQ(a.CanonicalText().find("mode"), std::string::npos);
  std::string why;
  ASSERT_TRUE(a.Set("mode", std::string("guidance"), &why));
  ASSERT_TRUE(a.Set("mass_offset", 0.01, &why));
  EXPECT_NE(a.CanonicalText().find("mode=guidance\n"), std::string::npos);
  EXPECT_NE(a.CanonicalText().find("mass_offset=0.01"), std::string::npos);
  EXPECT_EQ(a.Text("mode"), "guidance");
  const GuidanceSimulation::Options g = a.GuidanceOptions();
  EXPECT_DOUBLE_EQ(g.dispersion.mass_scale, 1.01);
  EXPECT_EQ(g.dispersion.lift_scale, 1.0);
  EXPECT_EQ(g.nodes, 100);
  EXPECT_EQ(g.resolve_retries, 0);  // the thesis's rule by default
  EXPECT_TRUE(a.IsValid(&why)) << why;
  ASSERT_TRUE(a.Set("resolve_retries", int64_t{3}, &why));
  EXPECT_EQ(a.GuidanceOptions().resolve_retries, 3);
  EXPECT_EQ(g.max_solve_seconds, 0.0);  // one cycle by default
  EXPECT_EQ(a.CanonicalText().find("guidance_solve_budget_s"), std::string::npos);
  ASSERT_TRUE(a.Set("guidance_solve_budget_s", 1.0, &why));
  EXPECT_EQ(a.GuidanceOptions().max_solve_seconds, 1.0);
  EXPECT_NE(a.CanonicalText().find("guidance_solve_budget_s=1\n"), std::string::npos);
  EXPECT_FALSE(a.Set("guidance_solve_budget_s", -1.0, &why));
  EXPECT_EQ(why.rfind("guidance_solve_budget_s", 0), 0u) << why;
  // A dispersion means nothing to a plain optimization.
  CaseSpec b;
  ASSERT_TRUE(b.Set("density_offset", 0.05, &why));
  EXPECT_FALSE(b.IsValid(&why));
  EXPECT_EQ(why.rfind("density_offset", 0), 0u);
  CaseSpec c;
  ASSERT_TRUE(c.Set("guidance_solve_budget_s", 1.0, &why));
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_EQ(why.rfind("guidance_solve_budget_s", 0), 0u);
}

// The re-solves' iteration budget (issue 35) is on by default, a new
// behaviour: a flight at the default is a new case, and a flight stored
// before the key (no cap) keeps its hash and reads back as uncapped.
TEST(CaseSpec, TheReSolveIterationBudgetIsANewCaseAndOldFlightsReadAsUncapped) {
  std::string why;
  CaseSpec flight;
  ASSERT_TRUE(flight.Set("mode", std::string("guidance"), &why));
  const int budget = GuidanceSimulation::Options{}.resolve_max_iterations;
  ASSERT_GT(budget, 0);
  EXPECT_EQ(flight.GuidanceOptions().resolve_max_iterations, budget);
  EXPECT_NE(flight.CanonicalText().find("resolve_max_iterations=" + std::to_string(budget) + "\n"),
            std::string::npos);
  CaseSpec before = flight;  // as every flight was flown before schema v12
  ASSERT_TRUE(before.Set("resolve_max_iterations", int64_t{0}, &why));
  EXPECT_EQ(before.GuidanceOptions().resolve_max_iterations, 0);
  EXPECT_EQ(before.CanonicalText().find("resolve_max_iterations"), std::string::npos);
  EXPECT_NE(before.Hash(), flight.Hash());
  EXPECT_EQ(before.PlanHash(), flight.PlanHash());  // the same initial plan
  // A stored flight without the key is one flown before it: uncapped.
  nlohmann::json old = before.ToJson();
  old.erase("resolve_max_iterations");
  CaseSpec read;
  ASSERT_TRUE(CaseSpec::FromJson(old, &read, &why)) << why;
  EXPECT_EQ(std::get<int64_t>(read.Get("resolve_max_iterations")), 0);
  EXPECT_EQ(read.Hash(), before.Hash());
  // An optimization never had it: at the default, out of its identity.
  const CaseSpec optimization;
  EXPECT_EQ(optimization.CanonicalText().find("resolve_max_iterations"), std::string::npos);
  nlohmann::json opt = optimization.ToJson();
  opt.erase("resolve_max_iterations");
  ASSERT_TRUE(CaseSpec::FromJson(opt, &read, &why)) << why;
  EXPECT_EQ(read.Hash(), optimization.Hash());
  EXPECT_TRUE(read.IsValid(&why)) << why;
  CaseSpec capped = optimization;
  ASSERT_TRUE(capped.Set("resolve_max_iterations", int64_t{10}, &why));
  EXPECT_FALSE(capped.IsValid(&why));
  EXPECT_EQ(why.rfind("resolve_max_iterations", 0), 0u) << why;
  EXPECT_FALSE(flight.Set("resolve_max_iterations", int64_t{-1}, &why));
  EXPECT_EQ(why.rfind("resolve_max_iterations", 0), 0u) << why;
}

// The terminal phase's keys (schema v13): a window makes another flight of
// the same initial plan; a flight stored without the key had none.
TEST(CaseSpec, TheTerminalGammaWindowIsAFlightKeyAndOldFlightsReadAsExact) {
  std::string why;
  CaseSpec exact;
  ASSERT_TRUE(exact.Set("mode", std::string("guidance"), &why));
  ASSERT_TRUE(exact.Set("terminal_gamma_window_deg", 0.0, &why));
  EXPECT_EQ(exact.CanonicalText().find("terminal_gamma_window_deg"), std::string::npos);
  EXPECT_EQ(exact.CanonicalText().find("terminal_phase_s"), std::string::npos);  // at its default
  CaseSpec windowed = exact;  // the default window, another phase
  ASSERT_TRUE(windowed.Set("terminal_gamma_window_deg", 0.1, &why));
  EXPECT_EQ(std::get<double>(FindCaseParameter("terminal_gamma_window_deg")->default_value), 0.1);
  ASSERT_TRUE(windowed.Set("terminal_phase_s", 40.0, &why));
  EXPECT_NEAR(windowed.GuidanceOptions().terminal_gamma_window_rad, 0.1 * M_PI / 180, 1e-15);
  EXPECT_EQ(windowed.GuidanceOptions().terminal_phase_s, 40.0);
  EXPECT_NE(windowed.Hash(), exact.Hash());
  EXPECT_EQ(windowed.PlanHash(), exact.PlanHash());
  nlohmann::json old = exact.ToJson();
  old.erase("terminal_gamma_window_deg");
  old.erase("terminal_phase_s");
  CaseSpec read;
  ASSERT_TRUE(CaseSpec::FromJson(old, &read, &why)) << why;
  EXPECT_EQ(read.Real("terminal_gamma_window_deg"), 0.0);
  EXPECT_EQ(read.Hash(), exact.Hash());
  CaseSpec optimization;  // at the default (out of its identity) unless set
  EXPECT_EQ(optimization.CanonicalText().find("terminal_gamma_window_deg"), std::string::npos);
  ASSERT_TRUE(optimization.Set("terminal_gamma_window_deg", 0.3, &why));
  EXPECT_FALSE(optimization.IsValid(&why));
  EXPECT_EQ(why.rfind("terminal_gamma_window_deg", 0), 0u) << why;
  EXPECT_FALSE(exact.Set("terminal_gamma_window_deg", 11.0, &why));
  EXPECT_EQ(why.rfind("terminal_gamma_window_deg", 0), 0u) << why;
}

// Schema v14: the re-solves' barrier strategy and q_min relief shape the
// flight, not its plan; a flight stored before them reads as what it was
// flown with (Ipopt's adaptive strategy from 1e-5, no fallback, no relief),
// keeping its hash.
TEST(CaseSpec, TheResolveBarrierAndReliefAreFlightKeysAndOldFlightsReadAsBefore) {
  std::string why;
  CaseSpec adaptive;
  ASSERT_TRUE(adaptive.Set("mode", std::string("guidance"), &why));
  ASSERT_TRUE(adaptive.Set("resolve_mu_strategy", std::string("adaptive"), &why));
  ASSERT_TRUE(adaptive.Set("resolve_mu_init", 1e-5, &why));
  ASSERT_TRUE(adaptive.Set("resolve_monotone_iterations", int64_t{0}, &why));
  ASSERT_TRUE(adaptive.Set("resolve_fallback_iterations", int64_t{0}, &why));
  ASSERT_TRUE(adaptive.Set("resolve_q_min_relief", 0.0, &why));
  EXPECT_EQ(adaptive.CanonicalText().find("resolve_mu_"), std::string::npos);
  EXPECT_EQ(adaptive.CanonicalText().find("resolve_monotone"), std::string::npos);
  EXPECT_EQ(adaptive.CanonicalText().find("resolve_q_min"), std::string::npos);
  EXPECT_EQ(adaptive.GuidanceOptions().q_min_relief, 0.0);
  EXPECT_EQ(adaptive.GuidanceOptions().resolve_mu_strategy, "adaptive");
  CaseSpec monotone;  // the defaults
  ASSERT_TRUE(monotone.Set("mode", std::string("guidance"), &why));
  EXPECT_EQ(monotone.GuidanceOptions().resolve_mu_strategy, "monotone");
  EXPECT_EQ(monotone.GuidanceOptions().resolve_mu_init, 1e-7);
  EXPECT_EQ(monotone.GuidanceOptions().resolve_monotone_iterations, 75);
  EXPECT_EQ(monotone.GuidanceOptions().resolve_fallback_iterations, 25);
  EXPECT_EQ(monotone.GuidanceOptions().q_min_relief, 0.02);
  EXPECT_NE(monotone.CanonicalText().find("resolve_mu_strategy"), std::string::npos);
  EXPECT_NE(monotone.Hash(), adaptive.Hash());
  EXPECT_EQ(monotone.PlanHash(), adaptive.PlanHash());
  nlohmann::json old = adaptive.ToJson();
  old.erase("resolve_mu_strategy");
  old.erase("resolve_mu_init");
  old.erase("resolve_monotone_iterations");
  old.erase("resolve_fallback_iterations");
  old.erase("resolve_q_min_relief");
  CaseSpec read;
  ASSERT_TRUE(CaseSpec::FromJson(old, &read, &why)) << why;
  EXPECT_EQ(read.Text("resolve_mu_strategy"), "adaptive");
  EXPECT_EQ(read.Real("resolve_mu_init"), 1e-5);
  EXPECT_EQ(std::get<int64_t>(read.Get("resolve_monotone_iterations")), 0);
  EXPECT_EQ(std::get<int64_t>(read.Get("resolve_fallback_iterations")), 0);
  EXPECT_EQ(read.Real("resolve_q_min_relief"), 0.0);
  EXPECT_EQ(read.Hash(), adaptive.Hash());
  EXPECT_FALSE(monotone.Set("resolve_mu_strategy", std::string("probing"), &why));
  EXPECT_EQ(why.rfind("resolve_mu_strategy", 0), 0u) << why;
  EXPECT_FALSE(monotone.Set("resolve_mu_init", 0.0, &why));
  EXPECT_EQ(why.rfind("resolve_mu_init", 0), 0u) << why;
  EXPECT_FALSE(monotone.Set("resolve_q_min_relief", 0.6, &why));
  EXPECT_EQ(why.rfind("resolve_q_min_relief", 0), 0u) << why;
  CaseSpec optimization;
  ASSERT_TRUE(optimization.Set("resolve_mu_strategy", std::string("adaptive"), &why));
  EXPECT_FALSE(optimization.IsValid(&why));
  EXPECT_EQ(why.rfind("resolve_mu_strategy", 0), 0u) << why;
}

// Cases that differ only in their mesh or their solver pose one problem
// (issue 34: a solution on one mesh is a start on another); a weight, a
// limit or the vehicle make another.
TEST(CaseSpec, ProblemHashIgnoresTheMeshAndTheSolver) {
  std::string why;
  const CaseSpec a;
  CaseSpec b = a;
  ASSERT_TRUE(b.Set("mesh", std::string("adaptive"), &why));
  ASSERT_TRUE(b.Set("nodes", int64_t{81}, &why));
  ASSERT_TRUE(b.Set("segments", int64_t{10}, &why));
  ASSERT_TRUE(b.Set("mesh_tolerance", 1e-5, &why));
  ASSERT_TRUE(b.Set("linear_solver", std::string("cavopt"), &why));
  ASSERT_TRUE(b.Set("tolerance", 1e-9, &why));
  ASSERT_TRUE(b.Set("verify", true, &why));
  EXPECT_NE(a.Hash(), b.Hash());
  EXPECT_EQ(a.ProblemHash(), b.ProblemHash());
  for (const auto& [k, v] : std::vector<std::pair<std::string, double>>{
           {"k3", 0.5}, {"q_min_kpa", 20.0}, {"heat_load_max_mj_m2", 1500.0}, {"ld_max", 2.2}}) {
    CaseSpec c = b;
    ASSERT_TRUE(c.Set(k, v, &why)) << k << ": " << why;
    EXPECT_NE(c.ProblemHash(), b.ProblemHash()) << k;
  }
  CaseSpec g = a;
  ASSERT_TRUE(g.Set("mode", std::string("guidance"), &why));
  EXPECT_NE(g.ProblemHash(), a.ProblemHash());
}

// Flights that differ only in what the environment or the loop does share
// their initial plan; a different mission or grid does not.
TEST(CaseSpec, PlanHashIgnoresWhatShapesOnlyTheFlight) {
  std::string why;
  CaseSpec a;
  ASSERT_TRUE(a.Set("mode", std::string("guidance"), &why));
  CaseSpec b = a;
  for (const auto& [k, v] : std::vector<std::pair<std::string, double>>{
           {"mass_offset", 0.01}, {"ld_offset", -0.01}, {"density_offset", 0.05},
           {"speed_window_mps", 500.0}, {"guidance_cycle_s", 20.0}, {"guidance_step_s", 2.0},
           {"guidance_solve_budget_s", 1.0}})
    ASSERT_TRUE(b.Set(k, v, &why)) << k << ": " << why;
  ASSERT_TRUE(b.Set("resolve_retries", int64_t{3}, &why));
  EXPECT_NE(a.Hash(), b.Hash());
  EXPECT_EQ(a.PlanHash(), b.PlanHash());
  CaseSpec c = b;
  ASSERT_TRUE(c.Set("q_min_kpa", 20.0, &why));
  EXPECT_NE(c.PlanHash(), b.PlanHash());
  CaseSpec d = b;
  ASSERT_TRUE(d.Set("nodes", int64_t{50}, &why));
  EXPECT_NE(d.PlanHash(), b.PlanHash());
  CaseSpec e = b;
  ASSERT_TRUE(e.Set("tolerance", 1e-6, &why));
  EXPECT_NE(e.PlanHash(), b.PlanHash());
}

TEST(CaseSpec, JsonRoundTripKeepsTheIdentity) {
  CaseSpec a;
  std::string why;
  ASSERT_TRUE(a.Set("heat_load_max_mj_m2", 1300.0, &why));
  ASSERT_TRUE(a.Set("verify", true, &why));
  ASSERT_TRUE(a.Set("branch", std::string("positive"), &why));
  CaseSpec b;
  ASSERT_TRUE(CaseSpec::FromJson(nlohmann::json::parse(a.ToJson().dump()), &b, &why)) << why;
  EXPECT_EQ(a.Hash(), b.Hash());
  EXPECT_EQ(a.Label(), "nodes=100 heat_load_max_mj_m2=1300 branch=positive");
}

TEST(CaseSpec, ParsesFlagText) {
  ParamValue v;
  std::string why;
  EXPECT_TRUE(ParseParamValue(*FindCaseParameter("heat_load_max_mj_m2"), "none", &v, &why));
  EXPECT_TRUE(std::holds_alternative<std::monostate>(v));
  EXPECT_TRUE(ParseParamValue(*FindCaseParameter("nodes"), "50", &v, &why));
  EXPECT_EQ(std::get<int64_t>(v), 50);
  EXPECT_FALSE(ParseParamValue(*FindCaseParameter("nodes"), "50.5", &v, &why));
  EXPECT_FALSE(ParseParamValue(*FindCaseParameter("k1"), "1x", &v, &why));
}

}  // namespace
}  // namespace cavopt
