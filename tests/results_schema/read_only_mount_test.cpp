// A results database on a read-only mount can be read (status, export):
// SQLite cannot make the WAL's shared-memory file there, so the reader opens
// it immutable. Skipped where this process may not mount (it needs root).
#include <gtest/gtest.h>
#include <sys/mount.h>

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
  if (mount(src.c_str(), ro.c_str(), nullptr, MS_BIND, nullptr) != 0)
    GTEST_SKIP() << "cannot bind-mount here: " << std::strerror(errno);
  struct Unmount {
    std::string path;
    ~Unmount() { umount2(path.c_str(), MNT_DETACH); }
  } unmount{ro};
  ASSERT_EQ(mount(nullptr, ro.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr), 0)
      << std::strerror(errno);
  const ResultsReader r(ro + "/r.db");
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM job"), 1);
  EXPECT_EQ(r.Job(1).status, JobStatus::kPending);
  // Writing there fails as it must, with the file named.
  EXPECT_THROW(ResultsWriter(ro + "/r.db").AddJob(CaseSpec()), SqliteError);
}

}  // namespace
}  // namespace cavopt
