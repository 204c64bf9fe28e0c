// `cavopt merge`, `cavopt submit --dry-run`, `cavopt run --shard` and
// `cavopt plan --shards` as a user runs them, without a cluster (the real
// cluster's tests: tests/cluster/submit_test.py).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>

#include <sstream>

#include "results_schema/sqlite_db.hpp"
#include "tests/cli/cli_test_support.hpp"

namespace {

using cavopt::testing::CliRun;
using cavopt::testing::RunCavopt;
namespace fs = std::filesystem;

const std::string kStudy = std::string(CAVOPT_SWEEP_FIXTURES) + "/small_n30.toml";

struct Dir {
  fs::path path = fs::temp_directory_path() / ("cavopt-cluster-cli-" + std::to_string(getpid()));
  Dir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
  std::string File(const std::string& n) const { return (path / n).string(); }
};

TEST(ClusterCommands, PlanShowsEachCasesShardAndWave) {
  const CliRun r = RunCavopt("plan " + kStudy + " --shards 3");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("shard  wave"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wave 1: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(3 shards: the first solves take"), std::string::npos) << r.out;
  EXPECT_EQ(RunCavopt("plan " + kStudy + " --shards 0").rc, 2);
}

TEST(ClusterCommands, BadShardArgumentsAreRefusedAndWriteNothing) {
  const Dir d;
  for (const std::string bad : {"0/4", "5/4", "2", "1/0", "a/b", "1/4x"}) {
    const CliRun r = RunCavopt("run " + kStudy + " --db " + d.File("r.db") + " --shard " + bad);
    EXPECT_EQ(r.rc, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--shard"), std::string::npos) << r.out;
  }
  const CliRun p = RunCavopt("run " + kStudy + " --db " + d.File("r.db") + " --publish " + d.File("x.db"));
  EXPECT_EQ(p.rc, 2) << p.out;
  EXPECT_NE(p.out.find("shard_publish"), std::string::npos) << p.out;
  EXPECT_FALSE(fs::exists(d.File("r.db")));
  const CliRun s = RunCavopt("submit " + kStudy + " --db " + d.File("r.db") + " --tasks 2 --partition 'a b' --dry-run");
  EXPECT_EQ(s.rc, 2) << s.out;
  EXPECT_NE(s.out.find("partition"), std::string::npos) << s.out;
}

TEST(ClusterCommands, SubmitDryRunPrintsTheFirstWaveAndWritesNothing) {
  const Dir d;
  const CliRun r = RunCavopt("submit " + kStudy + " --db " + d.File("r.db") + " --tasks 3 --time 1:00:00 --dry-run");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("Would submit wave 1: array tasks "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("#SBATCH --time=1:00:00"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--shard \"$I/3\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--dependency=afterok"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d.File("r.db")));
  EXPECT_FALSE(fs::exists(d.File("r.db.slurm")));
}

std::string FileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// issue 33, item 8: a dry run reads the results a killed run left in the
// WAL (it said "8 start(s) left" where `plan` said 5), writes nothing, and
// on a finished study says it is complete (it said "Would submit wave 0").
TEST(ClusterCommands, SubmitDryRunReadsAKilledRunsWalAndKnowsAFinishedStudy) {
  const Dir d;
  const std::string db = d.File("r.db");
  const CliRun run = RunCavopt("run " + kStudy + " --db " + db + " --quiet");
  ASSERT_EQ(run.rc, 0) << run.out;
  CliRun dry = RunCavopt("submit " + kStudy + " --db " + db + " --tasks 2 --dry-run");
  EXPECT_EQ(dry.rc, 0) << dry.out;
  EXPECT_NE(dry.out.find("The study is complete"), std::string::npos) << dry.out;
  EXPECT_EQ(dry.out.find("Would submit"), std::string::npos) << dry.out;

  // The opposite of a killed run, to tell the two files apart: the file
  // holds the finished study, the WAL (never checkpointed: the writer dies
  // without closing) every job back to pending with its results gone.
  const pid_t child = fork();
  if (child == 0) {
    cavopt::Database w(db);
    w.Exec("PRAGMA wal_autocheckpoint = 0");
    w.Exec("BEGIN; DELETE FROM attempt_point; DELETE FROM attempt; DELETE FROM solution;"
           " UPDATE job SET status = 'pending', attempts = 0; COMMIT");
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_GT(fs::file_size(db + "-wal"), 0u);
  const std::string file = FileBytes(db), wal = FileBytes(db + "-wal");
  dry = RunCavopt("submit " + kStudy + " --db " + db + " --tasks 2 --dry-run");
  EXPECT_EQ(dry.rc, 0) << dry.out;
  EXPECT_NE(dry.out.find("Would submit wave 1"), std::string::npos) << dry.out;
  EXPECT_EQ(FileBytes(db), file);  // a dry run writes nothing
  EXPECT_EQ(FileBytes(db + "-wal"), wal);
}

TEST(ClusterCommands, MergeNamesARefusedShardAndExitsTwo) {
  const Dir d;
  std::ofstream(d.File("junk.db")) << "not a database";
  const CliRun r = RunCavopt("merge " + d.File("out.db") + " " + d.File("junk.db"));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("junk.db"), std::string::npos) << r.out;
  const CliRun m = RunCavopt("merge " + d.File("out.db") + " " + d.File("missing.db"));
  EXPECT_EQ(m.rc, 2) << m.out;
  EXPECT_NE(m.out.find("no such file"), std::string::npos) << m.out;
  EXPECT_FALSE(fs::exists(d.File("out.db")));  // refused before anything is written
}

}  // namespace
