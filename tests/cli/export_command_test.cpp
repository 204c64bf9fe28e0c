// `cavopt solve --db` and `cavopt export` as a user runs them.
#include <gtest/gtest.h>

#include "tests/cli/cli_test_support.hpp"
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace {

using cavopt::testing::CliRun;
CliRun RunCli(const std::string& args) { return cavopt::testing::RunCavopt(args); }

class ExportCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::filesystem::temp_directory_path() / ("cavopt_export_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    db_ = (dir_ / "r.db").string();
    ASSERT_EQ(RunCli("solve --nodes 25 --quiet --db " + db_).rc, 0);
    ASSERT_EQ(RunCli("solve --nodes 25 --k3 1 --quiet --db " + db_).rc, 0);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static inline std::filesystem::path dir_;
  static inline std::string db_;
};

int Lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST_F(ExportCommand, SummaryToStdoutHasAHeaderAndOneRowPerCase) {
  const CliRun r = RunCli("export --db " + db_ + " --what summary -o -");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(r.out.rfind("job_id,label,", 0), 0u) << r.out;
  EXPECT_EQ(Lines(r.out), 3);
}

TEST_F(ExportCommand, WhereAndJobSelectCases) {
  CliRun r = RunCli("export --db " + db_ + " --what nodes --where 'k3 = 1'");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(Lines(r.out), 26);
  r = RunCli("export --db " + db_ + " --what nodes --job 1 --job 2");
  EXPECT_EQ(Lines(r.out), 51);
  r = RunCli("export --db " + db_ + " --what summary --study nosuchstudy");
  EXPECT_EQ(Lines(r.out), 1);  // the header only
}

TEST_F(ExportCommand, WritesAFileAndSamplesAtTheStep) {
  const std::string file = (dir_ / "s.csv").string();
  const CliRun r = RunCli("export --db " + db_ + " --what samples --dt 50 --job 1 -o " + file);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("rows to"), std::string::npos);
  EXPECT_TRUE(std::filesystem::file_size(file) > 100);
}

TEST_F(ExportCommand, BadInputExitsTwoWithAMessage) {
  CliRun r = RunCli("export --db " + (dir_ / "missing.db").string());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("no such database"), std::string::npos) << r.out;
  r = RunCli("export --db " + db_ + " --where 'nosuchcolumn = 1'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("nosuchcolumn"), std::string::npos) << r.out;
  r = RunCli("export --db " + db_ + " --what everything");
  EXPECT_EQ(r.rc, 2);
}

}  // namespace
