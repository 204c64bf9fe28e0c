// The worker process wrapper (sweep/worker_process.hpp): exit codes,
// signals, output capture, kill, its own process group.
#include "sweep/worker_process.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <fstream>
#include <thread>

#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::TempDir;

// Processes of the group that are alive (zombies waiting for init's reap do not count).
int LiveMembersOf(pid_t group) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    std::ifstream f(e.path() / "stat");
    std::string stat;
    if (!std::getline(f, stat)) continue;
    const size_t close = stat.rfind(')');  // the command name may hold spaces
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    long ppid = 0, pgrp = 0;
    rest >> state >> ppid >> pgrp;
    if (pgrp == group && state != 'Z' && state != 'X') ++n;
  }
  return n;
}

// Polls until the child ends; fails the test after `limit` (a hang).
bool WaitFor(WorkerProcess& p, std::chrono::seconds limit = std::chrono::seconds(20)) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!p.Poll()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

TEST(WorkerProcess, ReportsItsExitCodeAndCapturesItsOutput) {
  TempDir dir;
  const std::string out = dir.File("out.txt");
  WorkerProcess p({"/bin/sh", "-c", "echo first; echo 'the reason' >&2; echo; exit 3"}, out);
  ASSERT_TRUE(WaitFor(p));
  EXPECT_TRUE(p.Exited());
  EXPECT_EQ(p.ExitCode(), 3);
  EXPECT_EQ(p.Describe(), "exit 3");
  // stdout and stderr both go to the file; the last non-empty line is the message.
  EXPECT_EQ(LastLineOf(out), "the reason");
  std::ifstream f(out);
  std::string first;
  std::getline(f, first);
  EXPECT_EQ(first, "first");
}

TEST(WorkerProcess, ACrashIsASignalNotAnExitCode) {
  TempDir dir;
  WorkerProcess p({"/bin/sh", "-c", "kill -SEGV $$"}, dir.File("out.txt"));
  ASSERT_TRUE(WaitFor(p));
  EXPECT_FALSE(p.Exited());
  EXPECT_EQ(p.ExitCode(), -1);
  EXPECT_EQ(p.Describe().rfind("signal 11 (", 0), 0u) << p.Describe();
}

TEST(WorkerProcess, RunsInItsOwnProcessGroupAndIsKilledWholly) {
  TempDir dir;
  // The shell's child (sleep) is in the worker's group: Kill ends both.
  WorkerProcess p({"/bin/sh", "-c", "sleep 60 & wait"}, dir.File("out.txt"));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(p.Poll());
  EXPECT_EQ(LiveMembersOf(p.pid()), 2);  // the shell and its sleep
  EXPECT_EQ(getpgid(p.pid()), p.pid());  // not the terminal's group: Ctrl-C stays with the run
  const pid_t group = p.pid();
  p.Kill();
  ASSERT_TRUE(WaitFor(p));
  EXPECT_EQ(p.Describe().rfind("signal 9 (", 0), 0u) << p.Describe();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(LiveMembersOf(group), 0) << "a process of the worker's group survived";
}

TEST(WorkerProcess, DestroyingARunningWorkerKillsIt) {
  TempDir dir;
  pid_t pid = 0;
  {
    WorkerProcess p({"/bin/sleep", "60"}, dir.File("out.txt"));
    pid = p.pid();
    ASSERT_GT(pid, 0);
  }
  EXPECT_EQ(kill(pid, 0), -1);  // gone and reaped
  EXPECT_EQ(errno, ESRCH);
}

TEST(WorkerProcess, AMissingBinaryExits127) {
  TempDir dir;
  WorkerProcess p({"/nonexistent/cavopt", "worker"}, dir.File("out.txt"));
  ASSERT_TRUE(WaitFor(p));
  EXPECT_TRUE(p.Exited());
  EXPECT_EQ(p.ExitCode(), 127);
}

TEST(LastLineOf, MissingFileIsEmpty) { EXPECT_EQ(LastLineOf("/nonexistent/file"), ""); }

}  // namespace
}  // namespace cavopt
