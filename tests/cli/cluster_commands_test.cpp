// `cavopt merge`, `cavopt submit --dry-run`, `cavopt run --shard` and
// `cavopt plan --shards` as a user runs them, without a cluster (the real
// cluster's tests: tests/cluster/submit_test.py).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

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
