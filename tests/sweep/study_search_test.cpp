// [[search]] blocks of a study file (issue 36): parsed into the searches the
// run replays, and every bad definition refused with file, line and key.
#include "sweep/study_search.hpp"

#include <gtest/gtest.h>

#include "sweep/study_file.hpp"

namespace cavopt {
namespace {

const char* kHead = R"([study]
name = "design"
[base]
nodes = 30
)";

std::vector<StudyError> ErrorsOf(const std::string& search) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_FALSE(ParseStudyText(std::string(kHead) + search, "design.toml", &s, &errors));
  return errors;
}

// The one error expected, at `line` and `key`, its message containing `text`.
void ExpectError(const std::string& search, int line, const std::string& key, const std::string& text) {
  const std::vector<StudyError> errors = ErrorsOf(search);
  ASSERT_FALSE(errors.empty());
  bool found = false;
  for (const StudyError& e : errors)
    found = found || (e.line == line && e.key == key && e.message.find(text) != std::string::npos);
  std::string all;
  for (const StudyError& e : errors) all += e.ToString() + "\n";
  EXPECT_TRUE(found) << "expected line " << line << " key " << key << " \"" << text << "\"; got\n" << all;
}

TEST(StudySearch, AnOptimizeAndAFrontierBlockParseIntoTheirSearches) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  ASSERT_TRUE(ParseStudyText(std::string(kHead) + R"(
[[search]]
name = "smallest_qmax"
algorithm = "LD_SLSQP"
minimize = "heat_load_max_mj_m2"
variables = { heat_load_max_mj_m2 = { min = 1200, max = 2300, start = 2000, tolerance = 1 } }
constraints = ["J <= 0.01", "alpha_max_deg <= 25"]
max_evaluations = 25
fixed = { k3 = 0.1 }

[[search]]
name = "frontier"
kind = "frontier"
over = { q_min_kpa = [11.97, 20.0] }
searched = { heat_load_max_mj_m2 = { min = 500, max = 2300, tolerance = 10 } }
max_evaluations = 15
)", "design.toml", &s, &errors)) << errors[0].ToString();
  ASSERT_EQ(s.searches.size(), 2u);
  const StudySearch& o = s.searches[0];
  EXPECT_EQ(o.kind, StudySearch::Kind::kOptimize);
  EXPECT_EQ(o.line, 6);
  EXPECT_EQ(o.optimize.objective, "heat_load_max_mj_m2");
  ASSERT_EQ(o.optimize.variables.size(), 1u);
  EXPECT_EQ(*o.optimize.variables[0].start, 2000.0);
  EXPECT_EQ(o.optimize.constraints.size(), 2u);
  EXPECT_EQ(o.optimize.max_evaluations, 25);
  // A point's case: the base, the fixed keys and the variables.
  const CaseSpec c = o.CaseAt({1500.0});
  EXPECT_EQ(c.Nodes(), 30);
  EXPECT_EQ(c.Real("k3"), 0.1);
  EXPECT_EQ(c.Real("heat_load_max_mj_m2"), 1500.0);
  const StudySearch& f = s.searches[1];
  EXPECT_EQ(f.kind, StudySearch::Kind::kFrontier);
  EXPECT_EQ(f.frontier.swept, "q_min_kpa");
  EXPECT_EQ(f.frontier.values, (std::vector<double>{11.97, 20.0}));
  EXPECT_EQ(f.frontier.searched.Tolerance(), 10.0);
  EXPECT_TRUE(f.frontier.feasible_above);
  EXPECT_EQ(f.Variables(), (std::vector<std::string>{"q_min_kpa", "heat_load_max_mj_m2"}));
  EXPECT_EQ(f.CaseAt({20.0, 900.0}).Real("q_min_kpa"), 20.0);
}

TEST(StudySearch, BadDefinitionsNameTheFileLineAndKey) {
  const std::string block = "\n[[search]]\nname = \"s\"\n";  // the block starts on line 6
  ExpectError(block + "minimize = \"lift\"\nvariables = { k1 = { min = 0.1, max = 10 } }\n", 6,
              "search.minimize", "\"lift\" is neither an output");
  ExpectError(block + "minimize = \"J\"\nvariables = { heat_load_max_mj_m2 = { min = -5, max = 2300 } }\n",
              9, "search.variables.heat_load_max_mj_m2.min", "outside the parameter's range");
  ExpectError(block + "algorithm = \"LD_FASTEST\"\nminimize = \"J\"\nvariables = { k1 = { min = 0.1, max = 10 } }\n",
              8, "search.algorithm", "NLopt has no algorithm \"LD_FASTEST\"");
  ExpectError(block + "minimize = \"J\"\nvariables = { k1 = { min = 0.1, max = 10 } }\nconstraints = [\"k2 <= 3\"]\n",
              6, "search.constraints", "\"k2\" is not an output");
  ExpectError(block + "minimize = \"J\"\nvariables = { nodes = { min = 20, max = 60 } }\n", 9,
              "search.variables.nodes", "only real-valued parameters");
  ExpectError(block + "minimize = \"J\"\nvariables = { k1 = { min = 0.1, max = 10, start = 20 } }\n", 9,
              "search.variables.k1.start", "");
  ExpectError(block + "minimize = \"J\"\nvariables = { k1 = { min = 0.1, max = 10 } }\nconstraints = [\"J < 1\"]\n",
              10, "search.constraints", "output <= number");
  ExpectError(block + "algorithm = \"LN_BOBYQA\"\nminimize = \"J\"\nvariables = { k1 = { min = 0.1, max = 10 } }\n"
                      "constraints = [\"J <= 1\"]\n",
              6, "search.algorithm", "takes no inequality constraints");
  ExpectError(block + "kind = \"frontier\"\nsearched = { heat_load_max_mj_m2 = { min = 500, max = 2300 } }\n"
                      "over = { q_min_kpa = [5.0, -1.0] }\n",
              10, "search.over.q_min_kpa", "outside the parameter's range");
  ExpectError(block + "kind = \"sideways\"\n", 8, "search.kind", "\"optimize\", \"frontier\" or \"footprint\"");
  ExpectError(block + "minimize = \"J\"\nvariables = { k1 = { min = 0.1, max = 10 } }\nbudget = 3\n", 10,
              "search.budget", "unknown key");
  // A bound in the parameter's range whose case is no valid case.
  ExpectError(block + "minimize = \"J\"\nvariables = { q_min_kpa = { min = 10, max = 500 } }\n", 6, "search.q_min_kpa",
              "a case of the search: must be below the entry dynamic pressure");
  ExpectError("\n[[search]]\nminimize = \"J\"\nvariables = { k1 = { min = 0.1, max = 10 } }\n", 6,
              "search.name", "needs a name");
  // A guided flight's output, of a search whose cases are no flights.
  ExpectError(block + "minimize = \"guided_miss_m\"\nvariables = { k1 = { min = 0.1, max = 10 } }\n", 6,
              "search.minimize", "\"guided_miss_m\" is an output of guided flights (fixed = { mode = \"guidance\" })");
  // A frontier classifies optimizations only.
  ExpectError(block + "kind = \"frontier\"\nsearched = { heat_load_max_mj_m2 = { min = 500, max = 2300 } }\n"
                      "fixed = { mode = \"guidance\" }\n",
              6, "search.fixed.mode", "a frontier's and an adaptive sweep's cases are optimizations");
}

// A search whose cases are guided flights (mode = "guidance") may optimize
// and constrain the flight's outputs besides the plan's.
TEST(StudySearch, ASearchMayFlyItsCasesAndUseTheFlightsOutputs) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  ASSERT_TRUE(ParseStudyText(std::string(kHead) + R"(
[[search]]
name = "least_miss"
algorithm = "LN_COBYLA"
minimize = "guided_miss_m"
variables = { guidance_cycle_s = { min = 20, max = 200 } }
constraints = ["guided_speed_miss_mps <= 50"]
fixed = { mode = "guidance" }
)", "design.toml", &s, &errors)) << (errors.empty() ? "" : errors[0].ToString());
  ASSERT_EQ(s.searches.size(), 1u);
  EXPECT_EQ(s.searches[0].CaseAt({60.0}).Text("mode"), "guidance");
  EXPECT_EQ(s.searches[0].CaseAt({60.0}).Real("guidance_cycle_s"), 60.0);
}

// A footprint (issue 37): two frontiers over its rays, the farthest from
// the reference up and the nearest from it down, whose points move the
// target onto the ray.
TEST(StudySearch, AFootprintIsTwoFrontiersOverItsRays) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  ASSERT_TRUE(ParseStudyText(std::string(kHead) + R"(
[[search]]
name = "fp"
kind = "footprint"
azimuths_deg = [-20, 0, 30]
range_km = { min = 500, max = 6000, tolerance = 50 }
max_evaluations = 12
fixed = { entry_speed_mps = 7000 }
extra_starts = ["bank_low"]
)", "design.toml", &s, &errors)) << errors[0].ToString();
  ASSERT_EQ(s.searches.size(), 2u);
  const StudySearch& far = s.searches[0];
  const StudySearch& near = s.searches[1];
  EXPECT_EQ(far.name, "fp-far");
  EXPECT_EQ(near.name, "fp-near");
  for (const StudySearch* h : {&far, &near}) {
    EXPECT_EQ(h->kind, StudySearch::Kind::kFrontier);
    EXPECT_EQ(h->footprint, "fp");
    EXPECT_EQ(h->frontier.values, (std::vector<double>{-20, 0, 30}));
    EXPECT_EQ(h->frontier.searched.Tolerance(), 50.0);
    EXPECT_EQ(h->frontier.max_evaluations, 12);
    EXPECT_EQ(h->Variables(), (std::vector<std::string>{"ray_azimuth_deg", "ray_range_km"}));
  }
  // The reference (the spec target's 2799.7 km) is each half's feasible end.
  EXPECT_NEAR(far.frontier.searched.min, 2799.689, 1e-3);
  EXPECT_EQ(far.frontier.searched.max, 6000.0);
  EXPECT_FALSE(far.frontier.feasible_above);
  EXPECT_EQ(near.frontier.searched.min, 500.0);
  EXPECT_NEAR(near.frontier.searched.max, 2799.689, 1e-3);
  EXPECT_TRUE(near.frontier.feasible_above);
  // A point's case: the target 3000 km out, 30 deg right of the heading.
  const CaseSpec c = far.CaseAt({30.0, 3000.0});
  EXPECT_EQ(c.Real("entry_speed_mps"), 7000.0);
  const CavParameters p = c.Parameters();
  EXPECT_NEAR(TargetDistance(TargetOf(p), p.model.re), 3000e3, 1e-3);
  EXPECT_LT(c.Real("target_crossrange_km"), -1000.0);
  EXPECT_TRUE(far.Owns(c));
  EXPECT_TRUE(near.Owns(c));  // the same base: either half may ask for a case
  CaseSpec other = c;
  std::string why;
  ASSERT_TRUE(other.Set("k3", 0.5, &why)) << why;
  EXPECT_FALSE(far.Owns(other));
}

TEST(StudySearch, BadFootprintsNameTheFileLineAndKey) {
  const std::string block = "\n[[search]]\nname = \"fp\"\nkind = \"footprint\"\n";  // line 6
  const std::string rays = "azimuths_deg = [0, 10]\n";
  ExpectError(block + "range_km = { min = 500, max = 6000, tolerance = 50 }\n", 6, "search.azimuths_deg",
              "needs its rays");
  ExpectError(block + "azimuths_deg = [0, 200]\nrange_km = { min = 500, max = 6000, tolerance = 50 }\n", 9,
              "search.azimuths_deg", "(-180, 180]");
  ExpectError(block + rays + "range_km = { min = 500, max = 25000, tolerance = 50 }\n", 6, "search.range_km",
              "half the Earth's circumference");
  ExpectError(block + rays + "range_km = { min = 500, max = 6000, tolerance = 0 }\n", 6,
              "search.range_km.tolerance", "must be > 0");
  ExpectError(block + rays + "range_km = { min = 500, max = 6000, tolerance = 50 }\nreference_km = 7000\n", 6,
              "search.reference_km", "inside range_km");
  ExpectError(block + rays + "range_km = { min = 500, max = 6000, tolerance = 50 }\nsearched = 3\n", 11,
              "search.searched", "unknown key of a footprint");
  const std::string ranges = rays + "range_km = { min = 500, max = 6000, tolerance = 50 }\n";
  ExpectError(block + ranges + "march_step_km = 0\n", 11, "search.march_step_km", "must be > 0");
  ExpectError(block + ranges + "start_on_seed_mesh = \"yes\"\n", 11, "search.start_on_seed_mesh",
              "true or false");
  ExpectError(block + ranges + "retry_failed_end = 1\n", 11, "search.retry_failed_end", "true or false");
  // A ray's nearest end inside the entry's 10 km: no valid case.
  ExpectError(block + rays + "range_km = { min = 5, max = 6000, tolerance = 50 }\n", 6,
              "search.target_downrange_km, target_crossrange_km", "a case of the search");
}

// An adaptive sweep (issue 38) is a [[sweep]] block that the run samples
// as a search: parsed with its defaults, none of its points expanded.
TEST(StudySearch, AnAdaptiveSweepParsesIntoASearchOfItsOwnKind) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  ASSERT_TRUE(ParseStudyText(std::string(kHead) + R"(
[[sweep]]
kind = "adaptive"
name = "weights"
parameter = { k3 = { min = 0.001, max = 10 } }
scale = "log"
tolerance = 0.02
resolution = 0.1
bounds = ["heat_load_max_mj_m2", "alpha_max_deg"]
max_evaluations = 25
extra_starts = ["guess"]
fixed = { q_min_kpa = 20.0 }

[[sweep]]
kind = "adaptive"
name = "qmax"
parameter = { heat_load_max_mj_m2 = { min = 1000, max = 2400 } }
)", "curves.toml", &s, &errors)) << errors[0].ToString();
  ASSERT_EQ(s.searches.size(), 2u);
  EXPECT_EQ(s.DistinctCases().size(), 1u);  // the base: no block expands into cases
  const StudySearch& w = s.searches[0];
  EXPECT_EQ(w.kind, StudySearch::Kind::kAdaptive);
  EXPECT_EQ(w.line, 6);
  EXPECT_EQ(w.Variables(), std::vector<std::string>{"k3"});
  EXPECT_TRUE(w.adaptive.log_scale);
  EXPECT_EQ(w.adaptive.tolerance, 0.02);
  EXPECT_EQ(w.adaptive.Resolution(), 0.1);
  EXPECT_EQ(w.adaptive.max_evaluations, 25);
  EXPECT_EQ(w.adaptive.bounds, (std::vector<std::string>{"heat_load_max_mj_m2", "alpha_max_deg"}));
  EXPECT_EQ(w.extra_starts, std::vector<std::string>{"guess"});
  EXPECT_EQ(w.CaseAt({0.5}).Real("k3"), 0.5);
  EXPECT_EQ(w.CaseAt({0.5}).Real("q_min_kpa"), 20.0);
  EXPECT_TRUE(w.Owns(w.CaseAt({0.5})));
  const StudySearch& q = s.searches[1];
  EXPECT_FALSE(q.adaptive.log_scale);
  EXPECT_EQ(q.adaptive.start_points, 5);
  EXPECT_DOUBLE_EQ(q.adaptive.Resolution(), 1.4);  // 1e-3 of the range
  EXPECT_EQ(q.adaptive.bounds, InequalityBounds());
  EXPECT_NE(q.Describe().find("adaptive sweep of J over heat_load_max_mj_m2 in [1000, 2400]"), std::string::npos);
}

TEST(StudySearch, BadAdaptiveSweepsNameTheFileLineAndKey) {
  const std::string block = "\n[[sweep]]\nkind = \"adaptive\"\nname = \"c\"\n";  // line 6
  const std::string q = "parameter = { heat_load_max_mj_m2 = { min = 1000, max = 2400 } }\n";  // line 9
  ExpectError(block + "parameter = { heat_load_max_mj_m2 = { min = 2400, max = 1000 } }\n", 9,
              "sweep.parameter.heat_load_max_mj_m2.max", "must be above min");
  ExpectError(block + "parameter = { heat_load_max_mj_m2 = { min = 1000, max = 1000 } }\n", 9,
              "sweep.parameter.heat_load_max_mj_m2.max", "must be above min");
  ExpectError(block + q + "tolerance = 0\n", 6, "sweep.tolerance", "must be > 0");
  ExpectError(block + q + "tolerance = -0.01\n", 6, "sweep.tolerance", "must be > 0");
  ExpectError(block + q + "max_evaluations = 1\n", 6, "sweep.max_evaluations", "at least 2");
  ExpectError(block + q + "start_points = 8\nmax_evaluations = 6\n", 6, "sweep.max_evaluations",
              "[start_points, 1000]");
  ExpectError(block + "parameter = { mesh = { min = 1, max = 2 } }\n", 9, "sweep.parameter.mesh",
              "only real-valued parameters");
  ExpectError(block + "parameter = { nodes = { min = 20, max = 60 } }\n", 9, "sweep.parameter.nodes",
              "only real-valued parameters");
  ExpectError(block + "parameter = { lift = { min = 1, max = 2 } }\n", 9, "sweep.parameter.lift",
              "no case parameter");
  ExpectError(block + q + "tolerance = \"tight\"\n", 10, "sweep.tolerance", "must be a number");
  ExpectError(block + q + "scale = \"cubic\"\n", 10, "sweep.scale", "\"linear\" or \"log\"");
  ExpectError(block + "parameter = { k3 = { min = 0, max = 10 } }\nscale = \"log\"\n", 6, "sweep.scale",
              "min > 0");
  ExpectError(block + q + "resolution = 2000\n", 6, "sweep.resolution", "below the range");
  ExpectError(block + q + "bounds = [\"mass_kg\"]\n", 10, "sweep.bounds", "no bound of the case");
  ExpectError(block + q + "values = [1, 2]\n", 10, "sweep.values", "unknown key of an adaptive sweep");
  ExpectError(block + "parameter = { heat_load_max_mj_m2 = { min = 1000, max = 2400, start = 1200 } }\n", 9,
              "sweep.parameter.heat_load_max_mj_m2", "min and max only");
  ExpectError(block, 6, "sweep.parameter", "needs parameter");
  ExpectError("\n[[sweep]]\nkind = \"adaptive\"\n" + q, 6, "sweep.name", "needs a name");
  // A bound in the parameter's range whose case is no valid case.
  ExpectError(block + "parameter = { q_min_kpa = { min = 10, max = 500 } }\n", 6, "sweep.q_min_kpa",
              "a case of the search");
}

}  // namespace
}  // namespace cavopt
