#include "sweep/study_file.hpp"

#include <gtest/gtest.h>

#include <set>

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

TEST(StudyFile, MissingFileIsAnError) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_FALSE(LoadStudyFile("/nonexistent/study.toml", &s, &errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].ToString().find("/nonexistent/study.toml"), std::string::npos);
}

}  // namespace
}  // namespace cavopt
