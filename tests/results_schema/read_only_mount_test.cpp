// A results database on a read-only mount can be read (status, export):
// SQLite cannot make the WAL's shared-memory file there, so the reader opens
// it immutable. Skipped where this process may not mount (it needs root).
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::TempDir;

// `src` seen read-only at `ro` (a bind mount, remounted read-only) for the
// object's life; bound false (and why) where this process may not mount.
struct ReadOnlyView {
  ReadOnlyView(const std::string& src, const std::string& ro) : path(ro) {
    if (mount(src.c_str(), ro.c_str(), nullptr, MS_BIND, nullptr) != 0) {
      why = std::strerror(errno);
      return;
    }
    bound = true;
    read_only = mount(nullptr, ro.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr) == 0;
    if (!read_only) why = std::strerror(errno);
  }
  ~ReadOnlyView() { umount2(path.c_str(), MNT_DETACH); }
  ReadOnlyView(const ReadOnlyView&) = delete;
  ReadOnlyView& operator=(const ReadOnlyView&) = delete;
  std::string path, why;
  bool bound = false, read_only = false;
};

TEST(ReadOnlyMount, AResultsDatabaseThereIsReadable) {
  TempDir dir;
  const std::string src = dir.File("src"), ro = dir.File("ro");
  std::filesystem::create_directories(src);
  std::filesystem::create_directories(ro);
  {
    ResultsWriter w(src + "/r.db");
    w.AddJob(CaseSpec());
  }  // closed: checkpointed, no -wal or -shm left
  ASSERT_FALSE(std::filesystem::exists(src + "/r.db-shm"));
  const ReadOnlyView view(src, ro);
  if (!view.bound) GTEST_SKIP() << "cannot bind-mount here: " << view.why;
  ASSERT_TRUE(view.read_only) << view.why;
  const ResultsReader r(ro + "/r.db");
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job"), 1);
  EXPECT_EQ(r.Job(1).status, JobStatus::kPending);
  // Writing there fails as it must, with the file named.
  EXPECT_THROW(ResultsWriter(ro + "/r.db").AddJob(CaseSpec()), SqliteError);
}

// A killed writer's results still in the WAL cannot be read on a read-only
// mount (the immutable read ignores the WAL): refused, saying so, rather
// than an older database shown as the current one.
TEST(ReadOnlyMount, ResultsStillInTheWalAreNotSilentlyLeftOut) {
  TempDir dir;
  const std::string src = dir.File("src"), ro = dir.File("ro");
  std::filesystem::create_directories(src);
  std::filesystem::create_directories(ro);
  {
    ResultsWriter w(src + "/r.db");
    w.AddJob(CaseSpec());
  }
  const pid_t child = fork();
  if (child == 0) {  // dies without closing: the second job stays in the WAL
    ResultsWriter w(src + "/r.db");
    w.db().Exec("PRAGMA wal_autocheckpoint = 0");
    CaseSpec other;
    std::string why;
    other.Set("q_min_kpa", 15.0, &why);
    w.AddJob(other);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_GT(std::filesystem::file_size(src + "/r.db-wal"), 0u);
  // Without its -shm (copied to the read-only medium with the .db and the
  // -wal only); with the -shm there, SQLite reads the WAL even read-only.
  std::filesystem::remove(src + "/r.db-shm");
  const ReadOnlyView view(src, ro);
  if (!view.bound) GTEST_SKIP() << "cannot bind-mount here: " << view.why;
  ASSERT_TRUE(view.read_only) << view.why;
  try {
    const ResultsReader r(ro + "/r.db");
    ADD_FAILURE() << "read " << Count(r.db(), "SELECT count(*) FROM job") << " job(s) of 2";
  } catch (const SqliteError& e) {
    EXPECT_NE(std::string(e.what()).find("-wal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("copy the database with its -wal"), std::string::npos)
        << e.what();
  }
  // Where it can be read whole, both jobs are there.
  EXPECT_EQ(Count(ResultsReader(src + "/r.db").db(), "SELECT count(*) FROM job"), 2);
}

}  // namespace
}  // namespace cavopt
