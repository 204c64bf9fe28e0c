// Every input has a bound: study files that once crashed, hung or ran out
// of memory are refused with a message naming the file, line and key.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "sweep/study_file.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::TempDir;

std::vector<StudyError> ErrorsOf(const std::string& text) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_FALSE(ParseStudyText(text, "t.toml", &s, &errors));
  EXPECT_FALSE(errors.empty());
  return errors;
}

std::string All(const std::vector<StudyError>& errors) {
  std::string s;
  for (const StudyError& e : errors) s += e.ToString() + "\n";
  return s;
}

TEST(StudyLimits, AVeryLongNameIsAnErrorNotACrash) {
  // 30,000 characters crashed std::regex; the line bound refuses them now,
  // and a name within the line bound is checked without recursion.
  const auto e = ErrorsOf("[study]\nname = \"" + std::string(30000, 'a') + "\"\n");
  EXPECT_EQ(e[0].line, 2);
  const auto n = ErrorsOf("[study]\nname = \"" + std::string(8000, 'a') + "\"\n");
  EXPECT_EQ(n[0].key, "study.name");
  EXPECT_EQ(n[0].line, 2);
  EXPECT_NE(n[0].message.find("8000 characters"), std::string::npos) << n[0].message;
}

TEST(StudyLimits, DeepNestingIsRefusedBeforeParsing) {
  std::string deep = "[study]\nname = \"n\"\n[base]\nk1 = ";
  for (int i = 0; i < 10000; ++i) deep += "[\n";
  for (int i = 0; i < 10000; ++i) deep += "]\n";
  const auto e = ErrorsOf(deep);
  EXPECT_EQ(e[0].line, 4 + 32);  // where the 33rd level opens
  EXPECT_NE(e[0].message.find("nested deeper than 32"), std::string::npos) << All(e);
  // Brackets inside strings and comments do not count.
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(ParseStudyText("[study]\nname = \"n\"\ndescription = \"" + std::string(100, '[') +
                                 "\" # " + std::string(100, '{') + "\n",
                             "t.toml", &s, &errors))
      << All(errors);
}

TEST(StudyLimits, TooManyCasesAreCountedBeforeTheyAreMade) {
  std::string grid = "[study]\nname = \"g\"\n[[sweep]]\nkind = \"grid\"\n";
  for (const char* k : {"k1", "k2", "k3", "q_min_kpa", "mass_kg"}) {
    grid += std::string(k) + " = [";
    for (int i = 0; i < 100; ++i) grid += std::to_string(i + 1) + (i < 99 ? ", " : "");
    grid += "]\n";
  }
  const auto e = ErrorsOf(grid);  // 100^5 = 10^10 cases
  EXPECT_NE(All(e).find("10000000000 cases; a study may have at most 50000"), std::string::npos) << All(e);
  const auto mc = ErrorsOf(
      "[study]\nname = \"m\"\n[base]\nmode = \"guidance\"\n[[sweep]]\nkind = \"monte_carlo\"\n"
      "runs = 100000000\nmass_offset = { distribution = \"normal\", sigma = 0.01 }\n");
  EXPECT_EQ(mc[0].key, "runs");
  EXPECT_NE(mc[0].message.find("100000000 cases"), std::string::npos) << All(mc);
}

TEST(StudyLimits, LongLinesAreRefusedAndLongListsOverManyLinesParseQuickly) {
  // 80,000 values on one line took 43 s: toml11 scans a value's whole line
  // for each value, so a line costs its length squared. Lines are bounded.
  std::string one_line = "[study]\nname = \"long\"\n[[sweep]]\nkind = \"one_at_a_time\"\nk1 = [";
  for (int i = 0; i < 80000; ++i) one_line += i ? ",1" : "1";
  one_line += "]\n";
  const auto e = ErrorsOf(one_line);
  EXPECT_EQ(e[0].line, 5);
  EXPECT_NE(e[0].message.find("at most 8192"), std::string::npos) << All(e);
  // The same list over many lines (1,000 values a line) is parsed, then
  // refused for its case count with the count in the message.
  std::string many = "[study]\nname = \"long\"\n[[sweep]]\nkind = \"one_at_a_time\"\nk1 = [";
  for (int i = 0; i < 80000; ++i) many += std::string(i ? "," : "") + (i % 1000 == 999 ? "1\n" : "1");
  many += "]\n";
  const auto start = std::chrono::steady_clock::now();
  const auto m = ErrorsOf(many);
  EXPECT_NE(All(m).find("80000 cases"), std::string::npos) << All(m);
  // Not a timing test: a bound far above the linear time (~0.5 s) and far
  // below the quadratic one; the benchmark program measures it.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
}

TEST(StudyLimits, IncludesMustBeRegularFilesOfBoundedSize) {
  TempDir dir;
  const std::string fifo = dir.File("pipe.toml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  const std::string big = dir.File("big.toml");
  std::ofstream(big) << std::string(StudyLimits::kMaxFileBytes + 1, ' ');
  const std::string main = dir.File("main.toml");
  std::ofstream(main) << "[study]\nname = \"m\"\ninclude = [\"/dev/zero\",\n  \"pipe.toml\",\n"
                         "  \"big.toml\",\n  \"missing.toml\"]\n";
  StudyDefinition s;
  std::vector<StudyError> errors;
  ASSERT_FALSE(LoadStudyFile(main, &s, &errors));  // returns: no FIFO read blocks it
  const std::string all = All(errors);
  ASSERT_EQ(errors.size(), 4u) << all;
  // Each is named where it is included: the including file, line and key.
  for (const StudyError& e : errors) {
    EXPECT_EQ(e.file, main) << all;
    EXPECT_EQ(e.key, "study.include") << all;
  }
  EXPECT_EQ(errors[0].line, 3);
  EXPECT_NE(errors[0].message.find("not a regular file"), std::string::npos) << all;
  EXPECT_EQ(errors[1].line, 4);
  EXPECT_NE(errors[1].message.find("not a regular file"), std::string::npos) << all;
  EXPECT_EQ(errors[2].line, 5);
  EXPECT_NE(errors[2].message.find("at most 1048576"), std::string::npos) << all;
  EXPECT_EQ(errors[3].line, 6);
  EXPECT_NE(errors[3].message.find("missing.toml"), std::string::npos) << all;
  EXPECT_NE(errors[3].message.find("no such file"), std::string::npos) << all;
}

TEST(StudyLimits, ParameterRangesArePhysical) {
  // Values that once passed validation and crashed the solver (spec §4 bounds).
  for (const char* bad : {"area_m2 = 1e308", "cd0 = 1e308", "rho0_kg_m3 = 1e308",
                          "speed_f_mps = 1e308", "mass_kg = 1e-300", "tf_max_s = 1e308",
                          "speed_f_mps = 5.0",
                          // Accepted, then no solve could succeed (issue 33, item 12).
                          "max_iterations = 0", "tolerance = 1e-300", "constraint_tolerance = 1e-300",
                          "tf_max_s = 1e-6"}) {
    const auto e = ErrorsOf(std::string("[study]\nname = \"r\"\n[base]\n") + bad + "\n");
    const std::string key = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_EQ(e[0].key, key) << bad;
    EXPECT_EQ(e[0].line, 4) << bad;
    EXPECT_NE(e[0].message.find("must lie in"), std::string::npos) << e[0].message;
  }
  const auto step = ErrorsOf("[study]\nname = \"r\"\n[base]\nverify_step_s = 10\n");
  EXPECT_EQ(step[0].key, "verify_step_s") << All(step);
}

}  // namespace
}  // namespace cavopt
