#include "sweep/study_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <set>
#include <sstream>

namespace cavopt {
namespace {

StudyDefinition Parse(const std::string& text) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  const bool ok = ParseStudyText(text, "t.toml", &s, &errors);
  std::string all;
  for (const auto& e : errors) all += e.ToString() + "\n";
  EXPECT_TRUE(ok) << all;
  return s;
}

std::vector<StudyError> Errors(const std::string& text) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_FALSE(ParseStudyText(text, "t.toml", &s, &errors));
  return errors;
}

// Issue 32 item 6: an adaptive case that sizes its mesh nowhere (neither
// base nor sweep gives nodes or segments) starts from 81 nodes in 10
// segments; one that gives either keeps what it gives and the other's
// default; a fixed-mesh case keeps the thesis's defaults.
TEST(StudyFile, AnAdaptiveCaseThatSizesNoMeshStartsFromTheFastStart) {
  auto sizes = [](const StudyCase& c) {
    return std::pair{c.spec.Nodes(), static_cast<int>(std::get<int64_t>(c.spec.Get("segments")))};
  };
  StudyDefinition s = Parse("[study]\nname = \"a\"\n[base]\nmesh = \"adaptive\"\n");
  ASSERT_EQ(s.entries.size(), 1u);
  EXPECT_EQ(sizes(s.entries[0]), std::pair(81, 10));
  s = Parse("[study]\nname = \"a\"\n[base]\nmesh = \"adaptive\"\n[[sweep]]\nkind = \"list\"\n"
            "cases = [ { k3 = 1.0 }, { nodes = 60 }, { segments = 5 }, { mesh = \"fixed\" } ]\n");
  ASSERT_EQ(s.entries.size(), 4u);
  EXPECT_EQ(sizes(s.entries[0]), std::pair(81, 10));
  EXPECT_EQ(sizes(s.entries[1]), std::pair(60, 1));
  EXPECT_EQ(sizes(s.entries[2]), std::pair(100, 5));
  EXPECT_EQ(sizes(s.entries[3]), std::pair(100, 1));
  s = Parse("[study]\nname = \"a\"\n[base]\nnodes = 61\n[[sweep]]\nkind = \"list\"\n"
            "cases = [ { mesh = \"adaptive\" } ]\n");
  EXPECT_EQ(sizes(s.entries[0]), std::pair(61, 1));  // the base sized it
}

// Issue 32: a case on a segmented or adaptive mesh that names no linear
// solver uses ours; one on a single global segment keeps MUMPS; a solver
// given in the base or the block is kept, and so are the global cases'
// hashes (their identity text says mumps as before).
TEST(StudyFile, ASegmentedOrAdaptiveCaseThatNamesNoSolverUsesOurs) {
  auto solver = [](const StudyCase& c) { return c.spec.Text("linear_solver"); };
  StudyDefinition s = Parse(
      "[study]\nname = \"a\"\n[[sweep]]\nkind = \"list\"\n"
      "cases = [ { k3 = 1.0 }, { segments = 5 }, { mesh = \"adaptive\" },"
      " { mesh = \"adaptive\", segments = 1 }, { segments = 5, linear_solver = \"mumps\" } ]\n");
  ASSERT_EQ(s.entries.size(), 5u);
  EXPECT_EQ(solver(s.entries[0]), "mumps");
  CaseSpec global;
  std::string why;
  ASSERT_TRUE(global.Set("k3", 1.0, &why)) << why;
  EXPECT_EQ(s.entries[0].spec.Hash(), global.Hash());
  EXPECT_EQ(solver(s.entries[1]), "cavopt");
  EXPECT_EQ(solver(s.entries[2]), "cavopt");
  EXPECT_EQ(solver(s.entries[3]), "cavopt");  // refinement splits the segment
  EXPECT_EQ(solver(s.entries[4]), "mumps");
  s = Parse("[study]\nname = \"a\"\n[base]\nlinear_solver = \"mumps\"\n[[sweep]]\nkind = \"list\"\n"
            "cases = [ { mesh = \"adaptive\" } ]\n");
  EXPECT_EQ(solver(s.entries[0]), "mumps");  // the base named it
  s = Parse("[study]\nname = \"a\"\n[base]\nmesh = \"adaptive\"\n");
  EXPECT_EQ(solver(s.entries[0]), "cavopt");
}

TEST(StudyFile, WeightStudyHasTwelveEntriesAndTenCases) {
  const StudyDefinition s = Parse(R"(
[study]
name = "weights"
[base]
k3 = 1.0
[[sweep]]
kind = "one_at_a_time"
k1 = [0.1, 1, 10, 100]
k2 = [0.1, 1, 10, 100]
k3 = [0.1, 1, 10, 100]
)");
  EXPECT_EQ(s.entries.size(), 12u);
  const auto cases = s.DistinctCases();
  ASSERT_EQ(cases.size(), 10u);  // (1, 1, 1) appears in each of the three lists
  int at_base = 0;
  for (const auto& e : s.entries)
    if (e.spec.Hash() == s.base.Hash()) ++at_base;
  EXPECT_EQ(at_base, 3);
  EXPECT_EQ(cases[0].spec.Real("k1"), 0.1);
  EXPECT_EQ(cases[0].spec.Real("k2"), 1.0);
  EXPECT_EQ(cases[0].spec.Real("k3"), 1.0);
  EXPECT_EQ(cases[0].spec.Nodes(), 100);  // omitted: the spec's nominal
}

TEST(StudyFile, GridIsTheCartesianProduct) {
  const StudyDefinition s = Parse(R"(
[study]
name = "grid"
[[sweep]]
kind = "grid"
q_min_kpa = [11.97, 23.94, 35.91]
heat_load_max_mj_m2 = [1100, 1600, 2000, "none"]
)");
  ASSERT_EQ(s.DistinctCases().size(), 12u);
  std::set<std::string> seen;
  for (const auto& c : s.entries) seen.insert(c.spec.Label());
  EXPECT_EQ(seen.size(), 12u);
  EXPECT_FALSE(s.entries[3].spec.IsSet("heat_load_max_mj_m2"));
  EXPECT_EQ(s.entries[4].spec.Real("q_min_kpa"), 23.94);
}

TEST(StudyFile, ListAndNodeCountsCombine) {
  const StudyDefinition s = Parse(R"(
[study]
name = "list"
seeding = "cold"
[base]
nodes = 50
[[sweep]]
kind = "list"
cases = [ { k1 = 10 }, { q_min_kpa = 20.0, ld_max = 2.2 } ]
nodes = [25, 50]
[[sweep]]
kind = "one_at_a_time"
k2 = [0.5, 2]
nodes = [30, 40]
)");
  EXPECT_EQ(s.seeding, SeedingMode::kCold);
  ASSERT_EQ(s.entries.size(), 8u);
  EXPECT_EQ(s.entries[0].spec.Nodes(), 25);
  EXPECT_EQ(s.entries[1].spec.Nodes(), 50);
  EXPECT_EQ(s.entries[1].spec.Real("k1"), 10.0);
  EXPECT_NEAR(s.entries[2].spec.Parameters().model.LdMax(), 2.2, 1e-12);
  EXPECT_EQ(s.entries[7].spec.Nodes(), 40);
  EXPECT_EQ(s.entries[7].spec.Real("k2"), 2.0);
}

TEST(StudyFile, NoSweepMeansTheBaseCase) {
  const StudyDefinition s = Parse("[study]\nname = \"one\"\n[base]\nnodes = 40\n");
  ASSERT_EQ(s.entries.size(), 1u);
  EXPECT_EQ(s.entries[0].spec.Nodes(), 40);
}

TEST(StudyFile, EveryErrorIsReportedWithLineAndKey) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  ASSERT_FALSE(LoadStudyFile(std::string(CAVOPT_SWEEP_FIXTURES) + "/broken.toml", &s, &errors));
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].line, 6);
  EXPECT_EQ(errors[0].key, "nodse");
  EXPECT_NE(errors[0].message.find("unknown"), std::string::npos);
  EXPECT_EQ(errors[1].line, 7);
  EXPECT_EQ(errors[1].key, "k1");
  EXPECT_NE(errors[1].message.find("must be a number"), std::string::npos);
  EXPECT_EQ(errors[2].line, 8);
  EXPECT_EQ(errors[2].key, "nodes");
  EXPECT_EQ(errors[3].line, 12);
  EXPECT_EQ(errors[3].key, "q_min_kpa");
  EXPECT_NE(errors[3].message.find("entry dynamic pressure"), std::string::npos);
  EXPECT_NE(errors[0].ToString().find("broken.toml:6: nodse: "), std::string::npos)
      << errors[0].ToString();
}

TEST(StudyFile, StructuralMistakesAreErrors) {
  auto e = Errors("[study]\nname = \"x\"\n[bsae]\nk1 = 1\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "bsae");
  e = Errors("[study]\nname = \"x\"\n[[sweep]]\nkind = \"cube\"\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "kind");
  EXPECT_EQ(e[0].line, 4);
  e = Errors("[study]\ndescription = \"no name\"\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "study.name");
  e = Errors("[study]\nname = \"x\"\n[[sweep]]\nkind = \"grid\"\nk1 = []\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].message.find("empty"), std::string::npos);
  e = Errors("[study]\nname = \"x\"\n[[sweep]]\nkind = \"list\"\ncases = [ { k9 = 1 } ]\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "k9");
  e = Errors("[study]\nname = \"x\"\nk1 = = 1\n");  // TOML syntax
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].line, 3);
  e = Errors("[study]\nname = \"has space\"\nseeding = \"random\"\n");
  EXPECT_EQ(e.size(), 2u);
}

TEST(StudyFile, SearchPolicyKeysAreReadAndChecked) {
  StudyDefinition s = Parse("[study]\nname = \"p\"\n");
  EXPECT_TRUE(s.search.extra_starts.empty());  // the defaults
  EXPECT_EQ(s.search.polish_passes, 8);
  EXPECT_EQ(s.search.seed_perturbation, 0.0);
  EXPECT_EQ(s.search.plan_width, 2);
  EXPECT_TRUE(s.search.guess_start);  // issue 34
  EXPECT_EQ(s.search.polish_optima, 1);
  EXPECT_FALSE(s.search.seed_limit_path);
  std::string why;
  EXPECT_TRUE(s.search.IsValid(&why)) << why;
  EXPECT_FALSE(Parse("[study]\nname = \"p\"\nguess_start = false\n").search.guess_start);
  s = Parse("[study]\nname = \"p\"\nextra_starts = [\"bank_low\", \"reversal_late\", \"bank_low\"]\n"
            "polish_passes = 0\nseed_perturbation = 1e-10\nplan_width = 50\n");
  EXPECT_EQ(s.search.plan_width, 50);
  EXPECT_EQ(s.search.extra_starts, (std::vector<std::string>{"bank_low", "reversal_late"}));
  EXPECT_EQ(s.search.polish_passes, 0);
  EXPECT_EQ(s.search.seed_perturbation, 1e-10);
  // Each mistake names its line and key.
  auto e = Errors("[study]\nname = \"p\"\nextra_starts = [\"guess\", \"mirror\"]\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].line, 3);
  EXPECT_EQ(e[0].key, "study.extra_starts");
  EXPECT_NE(e[0].message.find("bank_high"), std::string::npos) << e[0].message;  // lists the names
  e = Errors("[study]\nname = \"p\"\npolish_passes = -1\nseed_perturbation = 0.5\n");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].key, "study.polish_passes");
  EXPECT_EQ(e[0].line, 3);
  EXPECT_EQ(e[1].key, "study.seed_perturbation");
  EXPECT_EQ(e[1].line, 4);
  e = Errors("[study]\nname = \"p\"\nguess_start = \"yes\"\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "study.guess_start");
  EXPECT_EQ(e[0].line, 3);
  EXPECT_NE(e[0].message.find("true or false"), std::string::npos) << e[0].message;
  s = Parse("[study]\nname = \"p\"\npolish_optima = 3\nseed_limit_path = true\n");
  EXPECT_EQ(s.search.polish_optima, 3);
  EXPECT_TRUE(s.search.seed_limit_path);
  e = Errors("[study]\nname = \"p\"\npolish_optima = 0\nseed_limit_path = 1\n");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].key, "study.polish_optima");
  EXPECT_EQ(e[0].line, 3);
  EXPECT_NE(e[0].message.find("[1, 10]"), std::string::npos) << e[0].message;
  EXPECT_EQ(e[1].key, "study.seed_limit_path");
  EXPECT_EQ(e[1].line, 4);
  // seeds_from: databases relative to the study's folder, each once.
  EXPECT_TRUE(s.search.seeds_from.empty());
  s = Parse("[study]\nname = \"p\"\nseeds_from = [\"../results/thesis.db\", \"/data/x.db\","
            " \"../results/thesis.db\"]\n");
  const std::string here = std::filesystem::absolute("t.toml").parent_path().string();
  EXPECT_EQ(s.search.seeds_from,
            (std::vector<std::string>{
                (std::filesystem::path(here) / "../results/thesis.db").lexically_normal().string(),
                "/data/x.db"}));
  e = Errors("[study]\nname = \"p\"\nseeds_from = \"thesis.db\"\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "study.seeds_from");
  EXPECT_EQ(e[0].line, 3);
  e = Errors("[study]\nname = \"p\"\nseeds_from = [\"a.db\",\n  3]\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "study.seeds_from");
  EXPECT_EQ(e[0].line, 4);
  SearchPolicy wide;
  wide.polish_optima = 11;
  EXPECT_FALSE(wide.IsValid(&why));
  EXPECT_EQ(why.rfind("polish_optima", 0), 0u) << why;
  e = Errors("[study]\nname = \"p\"\nplan_width = 0\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "study.plan_width");
  EXPECT_EQ(e[0].line, 3);
  // The extra starts of a file go with its cases; a case of two files has both.
  StudyDefinition two = Parse("[study]\nname = \"p\"\nextra_starts = [\"bank_low\"]\n[[sweep]]\n"
                              "kind = \"list\"\ncases = [ {}, { k1 = 10.0 } ]\n");
  ASSERT_EQ(two.entries.size(), 2u);
  EXPECT_EQ(two.entries[1].extra_starts, std::vector<std::string>{"bank_low"});
  two.entries.push_back(two.entries[0]);
  two.entries.back().extra_starts = {"low_late", "bank_low"};
  EXPECT_EQ(two.DistinctCases()[0].extra_starts, (std::vector<std::string>{"bank_low", "low_late"}));
  SearchPolicy bad;
  bad.extra_starts = {"nope"};
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("extra_starts"), std::string::npos);
}

TEST(StudyFile, MissingFileIsAnError) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_FALSE(LoadStudyFile("/nonexistent/study.toml", &s, &errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].ToString().find("/nonexistent/study.toml"), std::string::npos);
}

}  // namespace
}  // namespace cavopt

namespace cavopt {
namespace {

StudyDefinition MonteCarlo(int runs, int seed) {
  std::ostringstream t;
  t << "[study]\nname = \"mc\"\n[base]\nmode = \"guidance\"\nnodes = 30\n"
    << "[[sweep]]\nkind = \"monte_carlo\"\nruns = " << runs << "\nseed = " << seed << "\n"
    << "mass_offset = { distribution = \"normal\", sigma = 0.01 }\n"
    << "density_offset = { distribution = \"uniform\", min = -0.05, max = 0.05 }\n";
  return Parse(t.str());
}

TEST(StudyFile, MonteCarloIsReproducibleAndSeeded) {
  const StudyDefinition a = MonteCarlo(20, 7), b = MonteCarlo(20, 7), c = MonteCarlo(20, 8);
  ASSERT_EQ(a.entries.size(), 20u);
  for (size_t i = 0; i < 20; ++i) EXPECT_EQ(a.entries[i].spec.Hash(), b.entries[i].spec.Hash());
  EXPECT_NE(a.entries[0].spec.Hash(), c.entries[0].spec.Hash());
  EXPECT_EQ(a.DistinctCases().size(), 20u);
  EXPECT_EQ(a.entries[0].spec.Text("mode"), "guidance");
  EXPECT_EQ(a.entries[0].spec.Real("ld_offset"), 0.0);  // not drawn: at base
}

TEST(StudyFile, MonteCarloDrawsFollowTheirDistributions) {
  const StudyDefinition s = MonteCarlo(2000, 1);
  double m = 0, m2 = 0, lo = 1, hi = -1, um = 0;
  for (const auto& e : s.entries) {
    const double x = e.spec.Real("mass_offset"), u = e.spec.Real("density_offset");
    m += x;
    m2 += x * x;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    um += u;
  }
  const double n = double(s.entries.size());
  m /= n;
  const double sd = std::sqrt(m2 / n - m * m);
  EXPECT_LT(std::abs(m), 4 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.01, 0.001);
  EXPECT_GE(lo, -0.05);
  EXPECT_LT(hi, 0.05);
  EXPECT_GT(hi - lo, 0.09);  // spans the interval
  EXPECT_LT(std::abs(um / n), 4 * 0.1 / std::sqrt(12.0 * n));
}

TEST(StudyFile, MonteCarloMistakesAreErrors) {
  auto e = Errors("[study]\nname = \"x\"\n[[sweep]]\nkind = \"monte_carlo\"\nruns = 5\n"
                  "mass_offset = { distribution = \"lognormal\", sigma = 1 }\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "mass_offset.distribution");
  e = Errors("[study]\nname = \"x\"\n[[sweep]]\nkind = \"monte_carlo\"\nruns = 5\nk1 = 2.0\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].message.find("distribution"), std::string::npos);
  e = Errors("[study]\nname = \"x\"\n[[sweep]]\nkind = \"monte_carlo\"\n"
             "mass_offset = { distribution = \"normal\", sigma = 0.01 }\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "runs");
}

}  // namespace
}  // namespace cavopt
