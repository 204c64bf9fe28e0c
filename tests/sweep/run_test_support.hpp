// What the tests that run real studies share: a run whose workers are the
// built program, and a poll of a running study's database.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include <filesystem>
#include <string>

#include "results_schema/results_reader.hpp"
#include "sweep/sweep_runner.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt::testing {

/// Default options with the built `cavopt` as the workers' program.
inline SweepRunner::Options RealWorkers() {
  SweepRunner::Options o;
  o.worker_binary = CAVOPT_BINARY;
  return o;
}

/// Polls the database of a running `cavopt run` until `sql` gives 1; false
/// after `seconds` (the caller asserts it: a wait that times out fails the test).
[[nodiscard]] inline bool WaitUntil(const std::string& db, const std::string& sql, double seconds = 60) {
  for (int i = 0; i < static_cast<int>(seconds * 20); ++i) {
    usleep(50000);
    if (!std::filesystem::exists(db)) continue;
    try {
      if (Count(ResultsReader(db).db(), sql) == 1) return true;
    } catch (const std::exception&) {  // the schema may still be being created
    }
  }
  return false;
}

/// The starts made twice to their end (0 after a resumed run: one
/// interrupted by a kill is made again, one that ended is not).
inline int64_t StartsMadeTwice(const Database& db) {
  return Count(db, "SELECT count(*) FROM (SELECT job_id FROM attempt WHERE outcome NOT IN"
                   " ('running', 'interrupted') GROUP BY job_id, round, start, seed_job_id,"
                   " seed_attempt HAVING count(*) > 1)");
}

/// How a run killed mid-way ended: whether `sql` gave 1 before the kill,
/// and whether the run died of the signal.
struct KilledRun {
  bool reached = false, killed = false;
};

/// Runs `run` in a child process until `sql` gives 1 on `db` (at most
/// `seconds`) and `settle_us` more, then kills it with SIGKILL and waits for
/// it (and a moment for its workers, which die with it).
template <class Run>
KilledRun RunAndKillWhen(const std::string& db, const std::string& sql, double seconds,
                         useconds_t settle_us, Run run) {
  KilledRun k;
  const pid_t pid = fork();
  if (pid == 0) {
    try {  // the child must not go on to run the other tests
      run();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "the run to be killed: %s\n", e.what());
      _exit(1);
    }
    _exit(0);
  }
  if (pid < 0) return k;
  k.reached = WaitUntil(db, sql, seconds);
  usleep(settle_us);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  usleep(200000);
  k.killed = WIFSIGNALED(status);
  return k;
}

}  // namespace cavopt::testing
