// Output files land where they are asked to and nowhere else (issue 33,
// items 1-4): never over the input database or its companions, never
// through a symlink, never over a device or FIFO, and two writers of one
// target never mix their text.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "results_schema/replace_file.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

std::string Read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void Text(const std::string& text, std::ostream& f) { f << text; }

// What is left beside the target: no partial file survives a write.
int Leftovers(const TempDir& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(dir.File("x")).parent_path()))
    if (e.path().string().find(".partial") != std::string::npos) ++n;
  return n;
}

TEST(ReplaceFile, WritesAndAFailedWriteLeavesTheEarlierFile) {
  TempDir dir;
  const std::string out = dir.File("page.html");
  ReplaceFile(out, [](std::ostream& f) { Text("one", f); });
  EXPECT_EQ(Read(out), "one");
  struct stat st;
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);  // as any new file, not 0600
  EXPECT_THROW(ReplaceFile(out, [](std::ostream& f) { Text("two", f); throw std::runtime_error("x"); }),
               std::runtime_error);
  EXPECT_EQ(Read(out), "one");
  EXPECT_EQ(Leftovers(dir), 0);
}

TEST(ReplaceFile, RefusesTheInputDatabaseAndItsCompanions) {
  TempDir dir;
  const std::string db = dir.File("t.db");
  std::ofstream(db) << "database";
  std::ofstream(db + "-wal") << "wal";
  for (const std::string& target :
       {db, db + "-wal", db + "-shm", db + ".lock", db + "-journal",
        dir.File("sub/../t.db")}) {
    try {
      ReplaceFile(target, [](std::ostream& f) { Text("html", f); }, {db});
      ADD_FAILURE() << target << " was written";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("input database"), std::string::npos) << e.what();
    }
  }
  // The same file under another name (a hard link) is the input too.
  fs::create_hard_link(db, dir.File("alias.db"));
  EXPECT_THROW(ReplaceFile(dir.File("alias.db"), [](std::ostream& f) { Text("x", f); }, {db}),
               std::runtime_error);
  EXPECT_EQ(Read(db), "database");
  EXPECT_EQ(Read(db + "-wal"), "wal");
  EXPECT_FALSE(fs::exists(db + "-shm"));
  EXPECT_EQ(Leftovers(dir), 0);
}

TEST(ReplaceFile, NeverWritesThroughASymlink) {
  TempDir dir;
  const std::string victim = dir.File("victim.txt");
  std::ofstream(victim) << "precious";
  // A planted "<out>.partial" (the old fixed temporary name) is not opened.
  const std::string out = dir.File("page.html");
  fs::create_symlink(victim, out + ".partial");
  ReplaceFile(out, [](std::ostream& f) { Text("page", f); });
  EXPECT_EQ(Read(victim), "precious");
  EXPECT_EQ(Read(out), "page");
  EXPECT_FALSE(fs::is_symlink(out));
  // A target that is itself a symlink is refused.
  const std::string link = dir.File("link.html");
  fs::create_symlink(victim, link);
  try {
    ReplaceFile(link, [](std::ostream& f) { Text("page", f); });
    ADD_FAILURE() << "wrote through a symlink";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Read(victim), "precious");
  EXPECT_TRUE(fs::is_symlink(link));
}

TEST(ReplaceFile, NeverReplacesADeviceOrAFifo) {
  TempDir dir;
  const std::string fifo = dir.File("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& target : {fifo, std::string("/dev/null"), dir.File("")}) {
    try {
      ReplaceFile(target, [](std::ostream& f) { Text("x", f); });
      ADD_FAILURE() << target << " was replaced";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
  }
  struct stat st;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

// Two writers of one target: each write is whole, one of the two, never a mix.
TEST(ReplaceFile, TwoWritersOfOneTargetNeverMix) {
  TempDir dir;
  const std::string out = dir.File("page.html");
  const std::string a(200000, 'a'), b(200000, 'b');
  for (int round = 0; round < 10; ++round) {
    auto writer = [&](const std::string& text) {
      ReplaceFile(out, [&](std::ostream& f) {
        for (size_t i = 0; i < text.size(); i += 1000) {
          f << text.substr(i, 1000);
          f.flush();
          std::this_thread::yield();
        }
      });
    };
    std::thread t1(writer, a), t2(writer, b);
    t1.join();
    t2.join();
    const std::string got = Read(out);
    EXPECT_TRUE(got == a || got == b) << "round " << round << ": a mixed file";
  }
  EXPECT_EQ(Leftovers(dir), 0);
}

}  // namespace
}  // namespace cavopt
