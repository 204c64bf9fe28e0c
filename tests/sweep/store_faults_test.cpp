// Faults of the store under a run: a full disk, a write lock held by
// another program, and one database reached by two names. Each stops or
// refuses cleanly, loses nothing, and leaves a state the same command resumes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/sqlite_db.hpp"
#include "results_schema/writer_lock.hpp"
#include "tests/cli/cli_test_support.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::TempDir;

const std::string kStudy = std::string(CAVOPT_SWEEP_FIXTURES) + "/small_n30.toml";

// Runs the cavopt binary with `args`; returns its exit code, its output in *out.
int Cavopt(const std::string& args, std::string* out = nullptr) {
  const testing::CliRun r = testing::RunCavopt(args);
  if (out) *out = r.out;
  return r.rc;
}

// The resumed study is whole: every case solved, no start made twice (the
// same round, start and seed solution of a job), no attempt counted against
// a job for the store's fault, none crashed or left open.
void ExpectWholeAfterResume(const std::string& db) {
  const ResultsReader r(db);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE status = 'done'"), 6);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM solution WHERE converged"), 6);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM (SELECT job_id FROM attempt WHERE outcome NOT IN"
                          " ('running', 'interrupted') GROUP BY job_id, round, start, seed_job_id,"
                          " seed_attempt HAVING count(*) > 1)"), 0);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE optimum_check IS NULL"), 0);  // finished
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM attempt WHERE outcome IN ('crashed', 'running')"), 0);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE failure_reason IS NOT NULL"), 0);
  Statement ic = r.db().Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(ic.Step());
  EXPECT_EQ(ic.Text(0), "ok");
}

// Unmounts on the way out, whatever the test's assertions did.
struct Unmount {
  std::string path;
  ~Unmount() { umount2(path.c_str(), MNT_DETACH); }
};

TEST(StoreFaults, AFullDiskStopsTheRunAndTheResumeLosesNothing) {
  TempDir dir;
  const std::string mnt = dir.File("small-fs");
  std::filesystem::create_directories(mnt);
  // 750 KiB hold the schema and a few solutions, not the six with their logs.
  // The size must leave an attempt cut short by the full disk (asserted
  // below), and it moves with the schema: at schema v19 (six more job
  // columns and sensitivity rows a solution) 750k and 800k do, 700k fills
  // the disk between attempts and 650k before the first; at v10 700k did
  // and 800k did not; with v8, 700k let 1 case finish, 800k 2.
  if (mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=750k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << std::strerror(errno);
  const Unmount unmount{mnt};
  const std::string db = mnt + "/r.db";
  std::string out;
  const int rc = Cavopt("run " + kStudy + " --db " + db, &out);
  EXPECT_EQ(rc, 3) << out;  // stopped: the database could not be written
  EXPECT_NE(out.find("could not be written"), std::string::npos) << out;
  {
    const ResultsReader r(db);
    // Nothing was failed for the disk's sake, and no retry was spent on it.
    EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job WHERE status = 'failed'"), 0);
    EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM attempt WHERE outcome = 'crashed'"), 0);
    EXPECT_GT(Count(r.db(), "SELECT count(*) FROM attempt WHERE outcome = 'interrupted'"), 0);
    EXPECT_LT(Count(r.db(), "SELECT count(*) FROM job WHERE status = 'done'"), 6);
  }
  // Still full, and --quiet: the stop still says why and how to resume, in
  // words, not SQL, and exits 3 (issue 33, item 10: silent, or exit 2 with
  // the statement's text).
  const int again = Cavopt("run " + kStudy + " --db " + db + " --quiet", &out);
  EXPECT_EQ(again, 3) << out;
  EXPECT_TRUE(out.find("could not be written") != std::string::npos ||
              out.find("cannot be written now (database or disk is full)") != std::string::npos)
      << out;
  EXPECT_EQ(out.find(" in: "), std::string::npos) << out;  // no SQL statement
  EXPECT_NE(out.find("the same command"), std::string::npos) << out;
  // Space freed, the same command finishes the study.
  ASSERT_EQ(mount("tmpfs", mnt.c_str(), "tmpfs", MS_REMOUNT, "size=20m"), 0) << std::strerror(errno);
  EXPECT_EQ(Cavopt("run " + kStudy + " --db " + db + " --quiet", &out), 0) << out;
  ExpectWholeAfterResume(db);
  // After a finished run the .db file alone holds every result (checkpoint).
  EXPECT_FALSE(std::filesystem::exists(db + "-wal") && std::filesystem::file_size(db + "-wal") > 0);
  const std::string copy = dir.File("copy.db");
  std::filesystem::copy_file(db, copy);
  EXPECT_EQ(Count(ResultsReader(copy).db(), "SELECT count(*) FROM solution WHERE converged"), 6);
}

// A database this user cannot write (here: on a read-only mount; root
// writes any file): exit 3 and what to do, not exit 2 and "attempt to write
// a readonly database in: UPDATE job..." (issue 33, item 10).
TEST(StoreFaults, AnUnwritableDatabaseStopsWithWhatToDo) {
  TempDir dir;
  const std::string src = dir.File("src"), ro = dir.File("ro");
  std::filesystem::create_directories(src);
  std::filesystem::create_directories(ro);
  ASSERT_EQ(Cavopt("run " + kStudy + " --db " + src + "/r.db --quiet"), 0);
  if (mount(src.c_str(), ro.c_str(), nullptr, MS_BIND, nullptr) != 0)
    GTEST_SKIP() << "cannot bind-mount here (needs root): " << std::strerror(errno);
  const Unmount unmount{ro};
  ASSERT_EQ(mount(nullptr, ro.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr), 0)
      << std::strerror(errno);
  std::string out;
  EXPECT_EQ(Cavopt("run " + kStudy + " --db " + ro + "/r.db --retry-failed --quiet", &out), 3) << out;
  EXPECT_NE(out.find("writable"), std::string::npos) << out;
  EXPECT_EQ(out.find(" in: "), std::string::npos) << out;
}

TEST(StoreFaults, AWriteLockHeldByAnotherProgramStopsTheRunCleanly) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  const std::string log = dir.File("run.log");
  const pid_t pid = fork();
  if (pid == 0) {
    freopen(log.c_str(), "w", stderr);
    execl(CAVOPT_BINARY, CAVOPT_BINARY, "run", kStudy.c_str(), "--db", db.c_str(), "--quiet",
          "--busy-timeout", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once the first job is stored, another program takes the write lock and
  // keeps it until the run has ended (at most a minute).
  Database other(db, Database::Mode::kReadWrite);
  bool started = false;
  for (int i = 0; i < 1200 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    try {
      started = Count(other, "SELECT count(*) FROM job WHERE status = 'done'") >= 1;
    } catch (const SqliteError&) {  // the schema is still being made
    }
  }
  ASSERT_TRUE(started) << "the run stored nothing in 30 s";
  other.Exec("BEGIN IMMEDIATE");
  int status = 0;
  for (int i = 0; i < 600 && waitpid(pid, &status, WNOHANG) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  other.Exec("ROLLBACK");
  if (waitpid(pid, &status, WNOHANG) == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    FAIL() << "the run did not stop while the lock was held";
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "expected the run to stop for the busy database";
  std::string out;
  EXPECT_EQ(Cavopt("run " + kStudy + " --db " + db + " --quiet", &out), 0) << out;
  ExpectWholeAfterResume(db);
}

TEST(StoreFaults, OneDatabaseByTwoNamesHasOneWriter) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  const std::string soft = dir.File("soft.db"), hard = dir.File("hard.db");
  ASSERT_EQ(Cavopt("run " + kStudy + " --db " + db + " --quiet"), 0);
  std::filesystem::create_symlink(db, soft);
  {
    const WriterLock first(db);
    // Another name of the same file meets the same lock, in this process too.
    EXPECT_THROW(WriterLock{soft}, std::runtime_error);
    std::string out;
    EXPECT_EQ(Cavopt("run " + kStudy + " --db " + soft + " --quiet", &out), 2);
    EXPECT_NE(out.find("being written by another cavopt"), std::string::npos) << out;
    EXPECT_EQ(Cavopt("solve --nodes 30 --db " + soft + " --quiet", &out), 2);
    EXPECT_NE(out.find("being written by another cavopt"), std::string::npos) << out;
  }
  // Released with its holder: a run through the link writes the one file.
  std::string out;
  ASSERT_EQ(Cavopt("run " + kStudy + " --db " + soft + " --quiet", &out), 0) << out;
  ExpectWholeAfterResume(db);
  // A second name by a hard link would give the database two WAL files:
  // every writer refuses it, through either name.
  std::filesystem::create_hard_link(db, hard);
  for (const std::string& name : {db, hard}) {
    EXPECT_EQ(Cavopt("run " + kStudy + " --db " + name + " --quiet", &out), 2);
    EXPECT_NE(out.find("2 names (hard links)"), std::string::npos) << out;
  }
  EXPECT_EQ(Cavopt("solve --nodes 30 --db " + hard + " --quiet", &out), 2);
  EXPECT_NE(out.find("hard links"), std::string::npos) << out;
}

// A connection of this process stays whole while a run in this process
// takes and releases its writer lock (a lock descriptor on the database
// itself would drop the connection's locks when closed).
TEST(StoreFaults, AReaderOfThisProcessSurvivesARunsWriterLock) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  ASSERT_EQ(Cavopt("run " + kStudy + " --db " + db + " --quiet"), 0);
  const ResultsReader r(db);
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job"), 6);
  for (int i = 0; i < 3; ++i) {
    const WriterLock lock(db);
    ResultsWriter w(db);
    CaseSpec extra;
    std::string why;
    extra.Set("k1", 2.0 + i, &why);
    w.AddJob(extra);
  }
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job"), 9);
  Statement ic = r.db().Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(ic.Step());
  EXPECT_EQ(ic.Text(0), "ok");
}

}  // namespace
}  // namespace cavopt
