// `cavopt validate`, `plan`, `run` and `status` as a user runs them.
#include <gtest/gtest.h>

#include "tests/cli/cli_test_support.hpp"
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using cavopt::testing::CliRun;
CliRun RunCli(const std::string& args) { return cavopt::testing::RunCavopt(args); }

const std::string kStudies = CAVOPT_STUDIES;

TEST(PlanCommand, WeightStudyListsTenDistinctCases) {
  const CliRun r = RunCli("plan " + kStudies + "/weights.toml");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("12 entries, 10 distinct cases"), std::string::npos) << r.out;
  // One line per job, each with its seed: exactly one cold start.
  int lines = 0, cold = 0;
  for (size_t at = 0; (at = r.out.find("nodes=100", at)) != std::string::npos; ++at) ++lines;
  for (size_t at = 0; (at = r.out.find("cold (guess)", at)) != std::string::npos; ++at) ++cold;
  EXPECT_EQ(lines, 10);
  EXPECT_EQ(cold, 1);
}

TEST(PlanCommand, ThreeByFourGridListsTwelve) {
  const auto dir = std::filesystem::temp_directory_path() / ("cavopt_plan_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "grid.toml";
  std::ofstream(file) << "[study]\nname = \"grid\"\n[[sweep]]\nkind = \"grid\"\n"
                         "q_min_kpa = [11.97, 23.94, 35.91]\n"
                         "heat_load_max_mj_m2 = [1400, 1600, 2000, 2300]\n";
  const CliRun r = RunCli("plan " + file.string());
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("12 entries, 12 distinct cases"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

// The plan names the imported starts' sources (issue 34): the adaptive
// thesis study's seed database, missing in a fresh clone's studies folder
// until scripts/run.sh writes it; a fixed-mesh study without the key none,
// and no guess start for an all-adaptive one.
TEST(PlanCommand, NamesTheImportedStartsSources) {
  CliRun r = RunCli("plan " + kStudies + "/thesis_adaptive.toml");
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string db = (std::filesystem::path(kStudies) / "../results/thesis.db").lexically_normal().string();
  EXPECT_NE(r.out.find("imported starts: adaptive cases from other meshes in the run's database; every case from " +
                       db),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("the program's guess (fixed meshes)"), std::string::npos) << r.out;
  r = RunCli("plan " + kStudies + "/qmin.toml");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("imported starts: none\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("and the program's guess (fixed meshes)"), std::string::npos) << r.out;
}

TEST(ValidateCommand, EveryStudyFileOfTheProjectIsValid) {
  for (const auto& f : std::filesystem::directory_iterator(kStudies)) {
    if (f.path().extension() != ".toml") continue;
    const CliRun r = RunCli("validate " + f.path().string());
    EXPECT_EQ(r.rc, 0) << f.path() << "\n" << r.out;
  }
  const CliRun t = RunCli("validate " + kStudies + "/thesis.toml");
  EXPECT_NE(t.out.find("31 distinct cases"), std::string::npos) << t.out;
}

TEST(ValidateCommand, BrokenFileNamesEachErrorAndWritesNothing) {
  const std::string broken = std::string(CAVOPT_SWEEP_FIXTURES) + "/broken.toml";
  CliRun r = RunCli("validate " + broken);
  EXPECT_EQ(r.rc, 2);
  for (const char* e : {"broken.toml:6: nodse: unknown parameter", "broken.toml:7: k1: must be a number",
                        "broken.toml:8: nodes: must lie in [4, 400] (is 2)",
                        "broken.toml:12: q_min_kpa: must be below the entry dynamic pressure",
                        "4 error(s)"})
    EXPECT_NE(r.out.find(e), std::string::npos) << e << "\n" << r.out;
}

// A bad [[search]] (issue 36) is refused by `run` before anything is
// written, each error with file, line and key.
TEST(RunCommand, ABadSearchDefinitionIsRefusedAndWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / ("cavopt_badsearch_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "bad.toml";
  std::ofstream(file) << "[study]\nname = \"bad\"\n[base]\nnodes = 20\n"
                         "[[search]]\nname = \"s\"\nalgorithm = \"LD_NOSUCH\"\nminimize = \"lift\"\n"
                         "variables = { heat_load_max_mj_m2 = { min = -1, max = 2000 } }\n"
                         "constraints = [\"k1 <= 3\"]\n";
  const std::string db = (dir / "r.db").string();
  const CliRun r = RunCli("run " + file.string() + " --db " + db);
  EXPECT_EQ(r.rc, 2) << r.out;
  for (const char* e : {"bad.toml:9: search.variables.heat_load_max_mj_m2.min: outside the parameter's range",
                        "bad.toml:7: search.algorithm: NLopt has no algorithm \"LD_NOSUCH\"",
                        "bad.toml:5: search.minimize: \"lift\" is neither an output",
                        "bad.toml:5: search.constraints: \"k1\" is not an output", "4 error(s)"})
    EXPECT_NE(r.out.find(e), std::string::npos) << e << "\n" << r.out;
  EXPECT_FALSE(std::filesystem::exists(db));
  std::filesystem::remove_all(dir);
}

// A search's state in `cavopt status`, its path in `cavopt export`.
TEST(StatusCommand, ShowsADesignSearchAndExportWritesItsPath) {
  const auto dir = std::filesystem::temp_directory_path() / ("cavopt_search_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "s.toml";
  std::ofstream(file) << "[study]\nname = \"tiny\"\npolish_passes = 0\n[base]\nnodes = 20\n"
                         "[[search]]\nname = \"lowest_j\"\nalgorithm = \"LN_COBYLA\"\nminimize = \"J\"\n"
                         "variables = { k3 = { min = 0.05, max = 0.2, start = 0.1 } }\nmax_evaluations = 3\n";
  const std::string db = (dir / "r.db").string();
  const CliRun run = RunCli("run " + file.string() + " --db " + db);
  ASSERT_EQ(run.rc, 0) << run.out;
  EXPECT_NE(run.out.find("lowest_j"), std::string::npos) << run.out;  // the answer, printed
  const CliRun s = RunCli("status --db " + db);
  ASSERT_EQ(s.rc, 0) << s.out;
  for (const char* t : {"design searches:", "lowest_j", "finished", "3 evaluation(s)", "MAXEVAL_REACHED",
                        "minimize J over k3 in [0.05, 0.2] (LN_COBYLA)", "best: k3 = "})
    EXPECT_NE(s.out.find(t), std::string::npos) << t << "\n" << s.out;
  const CliRun e = RunCli("export --db " + db + " --what search");
  ASSERT_EQ(e.rc, 0) << e.out;
  EXPECT_NE(e.out.find("study,search,kind,step"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("tiny,lowest_j,optimize,3,3"), std::string::npos) << e.out;
  std::filesystem::remove_all(dir);
}

TEST(StatusCommand, SummarizesARunDatabase) {
  const auto dir = std::filesystem::temp_directory_path() / ("cavopt_status_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "r.db").string();
  const CliRun run = RunCli("run " + std::string(CAVOPT_SWEEP_FIXTURES) + "/small_n30.toml --db " + db);
  ASSERT_EQ(run.rc, 0) << run.out;
  EXPECT_NE(run.out.find("solved now       6"), std::string::npos) << run.out;
  const CliRun s = RunCli("status --db " + db);
  ASSERT_EQ(s.rc, 0) << s.out;
  EXPECT_NE(s.out.find("done 6"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("small"), std::string::npos) << s.out;
  EXPECT_EQ(RunCli("status --db " + (dir / "missing.db").string()).rc, 2);
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(GuideCommand, FliesAndReportsTheFlight) {
  // A coarse flight (few re-solves) to keep the test quick.
  const CliRun r = RunCli("guide --nodes 25 --cycle 100 --step 2 --mass-offset 0.01");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const char* s : {"Initial plan            converged", "Impact                  yes",
                        "Terminal errors", "T_CL, T_OL, dTf", "Real-time margin", "cycle   1"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(GuideCommand, BadOptionsExitTwo) {
  const CliRun r = RunCli("guide --cycle 10 --step 20");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("step_s"), std::string::npos) << r.out;
  EXPECT_EQ(RunCli("guide --mass-offset -2").rc, 2);
}

}  // namespace
