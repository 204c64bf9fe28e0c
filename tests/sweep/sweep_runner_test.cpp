// The sweep engine end to end: worker processes, crashes, timeouts, and a
// run killed with SIGKILL and resumed.
#include "sweep/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "results_schema/results_reader.hpp"

namespace cavopt {
namespace {

const std::string kFixtures = CAVOPT_SWEEP_FIXTURES;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string TempDb(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cavopt-sweep-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return (dir / "r.db").string();
}

int64_t Count(const ResultsReader& r, const std::string& sql) {
  Statement s = r.db().Prepare(sql);
  s.Step();
  return s.Int(0);
}

StudyDefinition Load(const std::string& text) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  EXPECT_TRUE(ParseStudyText(text, "test.toml", &s, &errors));
  return s;
}

// One planned start per case and its cold fallback (guess_start = false):
// the counts below are the runner's handling of faults, not the search's.
TEST(SweepRunner, CrashedAndHungSolvesAreRecordedAndTheRunGoesOn) {
  const StudyDefinition study = Load(R"(
[study]
name = "faults"
guess_start = false
polish_passes = 0
[base]
nodes = 30
[[sweep]]
kind = "grid"
q_min_kpa = [11.97, 15.0, 18.0, 21.0]
)");
  setenv("CAVOPT_REAL", CAVOPT_BINARY, 1);
  SweepRunner::Options o;
  o.worker_binary = kFixtures + "/fake_worker.sh";
  // The cold N = 30 root takes ~2 s alone; 30 s leaves a loaded CI machine
  // (ctest -j2) 15 times that before a real solve would count as hung.
  o.job_timeout_s = 30.0;
  const std::string db = TempDb("faults");
  const SweepRunner::Summary s = RunSweep(o, study, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
  EXPECT_EQ(s.solved, 2);
  EXPECT_EQ(s.failed, 2);

  const ResultsReader r(db);
  const JobRecord crashed = r.Job(2), hung = r.Job(3);
  EXPECT_EQ(crashed.status, JobStatus::kFailed);
  ASSERT_TRUE(crashed.failure_reason);
  EXPECT_NE(crashed.failure_reason->find("signal 11"), std::string::npos) << *crashed.failure_reason;
  EXPECT_EQ(hung.status, JobStatus::kFailed);
  ASSERT_TRUE(hung.failure_reason);
  EXPECT_NE(hung.failure_reason->find("timeout"), std::string::npos) << *hung.failure_reason;
  // Its planned start, warm from the planned seed, made again after its
  // crash (issue 34: the same start, not another), then the cold one after
  // it, made twice too; all recorded. The hung job's the same, by timeouts.
  EXPECT_EQ(crashed.attempts, 4);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 2 AND outcome = 'crashed'"), 4);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt a JOIN job j USING (job_id) WHERE a.job_id = 2"
                     " AND a.start = 'planned' AND a.round = 1"
                     " AND a.seed_job_id IS j.planned_seed_job_id"), 2);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 2 AND start = 'guess'"
                     " AND seed_job_id IS NULL"), 2);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 3 AND outcome = 'timeout'"), 4);
  // The others converged, with constraints satisfied.
  for (int64_t id : {1, 4}) {
    const auto sol = r.Solution(id);
    ASSERT_TRUE(sol && sol->converged) << id;
    EXPECT_LE(sol->max_violation, 1e-6);
    EXPECT_GE(sol->metrics.min_q_kpa, r.Job(id).spec.Real("q_min_kpa") - 1e-6);
  }
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE status = 'running'"), 0);
  EXPECT_EQ(Count(r, "SELECT outcome = 'finished' FROM run"), 1);

  // A rerun leaves failed jobs failed; --retry-failed runs them again (here
  // with the real worker, which solves them) and keeps their earlier attempts.
  SweepRunner::Options again;
  again.worker_binary = CAVOPT_BINARY;
  const SweepRunner::Summary kept = RunSweep(again, study, db);
  EXPECT_EQ(kept.failed, 2);
  EXPECT_EQ(kept.solved, 0);
  EXPECT_EQ(kept.attempts, 0);
  again.retry_failed = true;
  const SweepRunner::Summary retried = RunSweep(again, study, db);
  EXPECT_EQ(retried.solved, 2);
  EXPECT_EQ(retried.failed, 0);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE status = 'done'"), 4);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 2"), 5);  // 4 crashed, 1 solved
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 2 AND outcome = 'crashed'"), 4);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 2 AND outcome = 'converged'"), 1);
}

// Polls the database of a running `cavopt run` until `sql` gives 1; false
// after 60 s (the caller asserts it: a wait that times out fails the test).
[[nodiscard]] bool WaitUntil(const std::string& db, const std::string& sql) {
  for (int i = 0; i < 1200; ++i) {
    usleep(50000);
    if (!std::filesystem::exists(db)) continue;
    try {
      const ResultsReader r(db);
      if (Count(r, sql) == 1) return true;
    } catch (const std::exception&) {  // the schema may still be being created
    }
  }
  return false;
}

pid_t StartRun(const std::string& study, const std::string& db) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl(CAVOPT_BINARY, CAVOPT_BINARY, "run", study.c_str(), "--db", db.c_str(), "--quiet",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Workers of a run on `db` still alive (they must die with their parent).
int WorkersOf(const std::string& db) {
  int n = 0;
  for (const auto& p : std::filesystem::directory_iterator("/proc")) {
    std::ifstream f(p.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (cmd.find(std::string("worker") + '\0' + "--db" + '\0' + db) != std::string::npos) ++n;
  }
  return n;
}

// Per case: its chosen J (as stored, to the bit), the case that seeded the
// chosen solution, and how it was found. Two runs that agree here chose the
// same optima by the same way.
std::map<std::string, std::string> Outcomes(const std::string& path) {
  const ResultsReader rr(path);
  std::map<std::string, std::string> out;
  Statement q = rr.db().Prepare(
      "SELECT j.case_hash, printf('%.17g', s.cost_J), coalesce(sj.case_hash, 'cold'),"
      " coalesce(a.start, '?'), coalesce(a.round, 0), j.optimum_check FROM job j"
      " JOIN solution s USING (job_id) LEFT JOIN job sj ON sj.job_id = j.seed_job_id"
      " LEFT JOIN attempt a ON a.job_id = j.job_id AND a.kept = 1 AND a.cost_J = s.cost_J");
  while (q.Step())
    out[q.Text(0)] = q.Text(1) + " seed " + q.Text(2).substr(0, 8) + " " + q.Text(3) + " round " +
                     std::to_string(q.Int(4)) + " " + q.Text(5);
  return out;
}

// Starts made twice: the same round, start and seed solution of one job,
// each with a final outcome.
int64_t Repeated(const ResultsReader& r) {
  return Count(r, "SELECT count(*) FROM (SELECT job_id FROM attempt WHERE outcome NOT IN"
                  " ('running', 'interrupted') GROUP BY job_id, round, start, seed_job_id,"
                  " seed_attempt HAVING count(*) > 1)");
}

TEST(SweepRunner, KilledRunResumesWithTheResultsOfAnUninterruptedRun) {
  const std::string study = kFixtures + "/small_n30.toml";
  const std::string db = TempDb("resume");
  const pid_t pid = StartRun(study, db);
  ASSERT_GT(pid, 0);
  // Kill it once two jobs are stored and a start is in flight, so that its
  // path (left running, made again) is taken.
  // (In flight means an open attempt; the job's status is only a proxy.)
  ASSERT_TRUE(WaitUntil(db, "SELECT (SELECT sum(status = 'done') FROM job) >= 2 AND"
                            " (SELECT count(*) FROM attempt WHERE outcome = 'running') >= 1"));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  usleep(200000);
  EXPECT_EQ(WorkersOf(db), 0) << "a worker outlived its run";
  std::map<int64_t, std::string> finished_before;  // final attempts before the kill
  {
    const ResultsReader r(db);
    Statement s = r.db().Prepare(
        "SELECT job_id * 1000 + attempt, finished_at FROM attempt WHERE outcome != 'running'");
    while (s.Step()) finished_before[s.Int(0)] = s.Text(1);
    EXPECT_LT(Count(r, "SELECT count(*) FROM job WHERE status = 'done'"), 6)
        << "the run finished before it could be killed";
  }

  const pid_t again = StartRun(study, db);
  ASSERT_EQ(waitpid(again, &status, 0), again);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);

  const ResultsReader r(db);
  Statement ic = r.db().Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(ic.Step());
  EXPECT_EQ(ic.Text(0), "ok");
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job"), 6);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE status = 'done'"), 6);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM solution WHERE converged"), 6);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE outcome = 'running'"), 0);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM (SELECT job_id FROM node GROUP BY job_id HAVING count(*) = 30)"), 6);
  // What was made before the kill was not made again, and nothing twice.
  EXPECT_EQ(Repeated(r), 0);
  for (const auto& [key, at] : finished_before) {
    Statement s = r.db().Prepare("SELECT finished_at FROM attempt WHERE job_id * 1000 + attempt = ?");
    s.Bind(1, key);
    ASSERT_TRUE(s.Step());
    EXPECT_EQ(s.Text(0), at) << key;
  }
  EXPECT_EQ(Count(r, "SELECT count(*) FROM run"), 2);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM run WHERE outcome = 'interrupted'"), 1);  // the killed one
  EXPECT_EQ(Count(r, "SELECT count(*) FROM run WHERE outcome = 'running'"), 0);
  // The start in flight at the kill: its attempt closed as interrupted, then made again.
  EXPECT_GE(Count(r, "SELECT count(*) FROM attempt WHERE outcome = 'interrupted'"), 1);
  // Warm starts take far fewer iterations than cold ones.
  Statement w = r.db().Prepare(
      "SELECT avg(iterations) FILTER (WHERE seed_job_id IS NOT NULL),"
      " avg(iterations) FILTER (WHERE seed_job_id IS NULL) FROM attempt WHERE outcome = 'converged'");
  ASSERT_TRUE(w.Step());
  EXPECT_LT(w.Double(0), 0.5 * w.Double(1)) << "warm " << w.Double(0) << " cold " << w.Double(1);

  // A third run has nothing to do.
  const int64_t attempts = Count(r, "SELECT count(*) FROM attempt");
  const pid_t third = StartRun(study, db);
  waitpid(third, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt"), attempts);

  // Against an uninterrupted run of the same study: every case has the
  // same J to the bit, from the same seed, found by the same start.
  const std::string clean = TempDb("resume-clean");
  const pid_t whole = StartRun(study, clean);
  ASSERT_EQ(waitpid(whole, &status, 0), whole);
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(Outcomes(db), Outcomes(clean));
}

// Ctrl-C: no new jobs, the running ones finish and are kept; exit 130; the
// same command then finishes the study.
TEST(SweepRunner, InterruptLetsRunningSolvesFinishThenResumes) {
  const std::string study = kFixtures + "/small_n30.toml";
  const std::string db = TempDb("interrupt");
  const pid_t pid = StartRun(study, db);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitUntil(db, "SELECT count(*) >= 1 FROM job WHERE status = 'done'"));  // the cold root
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  {
    const ResultsReader r(db);
    EXPECT_GE(Count(r, "SELECT count(*) FROM job WHERE status = 'done'"), 1);
    // Nothing left half-done: the in-flight starts finished and were stored.
    EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE status = 'running'"), 0);
    EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE outcome IN ('running', 'interrupted')"), 0);
    EXPECT_EQ(Count(r, "SELECT outcome = 'interrupted' FROM run"), 1);
  }
  const pid_t again = StartRun(study, db);
  ASSERT_EQ(waitpid(again, &status, 0), again);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const ResultsReader r(db);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE status = 'done'"), 6);
  EXPECT_EQ(Repeated(r), 0);  // no start made twice
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE outcome = 'interrupted'"), 0);
}

// A second Ctrl-C aborts the running solves: their jobs go back to pending.
// Job 3 of the fake worker sleeps a minute, so it is surely in flight when
// the two Ctrl-Cs come (the signals are sent to this process, where the
// runner's handler is installed for the run).
// Five cases, one start each, run by the fake worker one at a time (job 3
// is then the only one running when a test's signals come).
StudyDefinition FiveCases(const std::string& name) {
  return Load(R"([study]
name = ")" + name + R"("
guess_start = false
extra_starts = []
polish_passes = 0
[base]
nodes = 30
[[sweep]]
kind = "grid"
q_min_kpa = [11.97, 15.0, 18.0, 21.0, 24.0]
)");
}
SweepRunner::Options OneFakeWorker() {
  setenv("CAVOPT_REAL", CAVOPT_BINARY, 1);
  SweepRunner::Options o;
  o.worker_binary = kFixtures + "/fake_worker.sh";
  o.workers = 1;
  return o;
}

TEST(SweepRunner, SecondInterruptAbortsRunningSolves) {
  const StudyDefinition study = FiveCases("abort");
  SweepRunner::Options o = OneFakeWorker();
  o.job_timeout_s = 120;  // bounds the test should the signals never come
  const std::string db = TempDb("abort");
  std::thread signals([&] {
    if (!WaitUntil(db, "SELECT status = 'running' FROM job WHERE job_id = 3")) return;
    kill(getpid(), SIGINT);
    usleep(200000);
    kill(getpid(), SIGINT);
  });
  const SweepRunner::Summary s = RunSweep(o, study, db);
  signals.join();
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kAborted);
  const ResultsReader r(db);
  // Job 3 was running: aborted, its attempt interrupted, the job pending again.
  EXPECT_EQ(Count(r, "SELECT status = 'pending' FROM job WHERE job_id = 3"), 1);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 3 AND outcome = 'interrupted'"
                     " AND reason = 'aborted by the user'"), 1);
  // The jobs after it in the plan never started: pending with no attempt at all.
  const int64_t never = Count(r, "SELECT count(*) FROM job WHERE attempts = 0");
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE attempts = 0 AND status = 'pending'"), never);
  EXPECT_EQ(s.pending, never + 1);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE status = 'running'"), 0);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE outcome = 'running'"), 0);
  EXPECT_EQ(Count(r, "SELECT outcome = 'aborted' FROM run"), 1);
  EXPECT_EQ(WorkersOf(db), 0);
}

// One Ctrl-C: the start in flight finishes and is stored, and no new start
// begins after it, though the queue is not empty (issue 33: a mutant that
// let new jobs start after the first Ctrl-C passed every test). Job 3 of the
// fake worker waits 3 s before it solves, so it is in flight at the signal.
TEST(SweepRunner, FirstInterruptStartsNothingNew) {
  const StudyDefinition study = FiveCases("interrupt-once");
  setenv("CAVOPT_FAKE_HANG_S", "3", 1);
  SweepRunner::Options o = OneFakeWorker();
  o.job_timeout_s = 120;
  const std::string db = TempDb("interrupt-once");
  std::thread signal([&] {
    if (WaitUntil(db, "SELECT status = 'running' FROM job WHERE job_id = 3")) kill(getpid(), SIGINT);
  });
  const SweepRunner::Summary s = RunSweep(o, study, db);
  signal.join();
  unsetenv("CAVOPT_FAKE_HANG_S");
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kInterrupted);
  const ResultsReader r(db);
  // Job 3 finished its solve and kept it.
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE job_id = 3 AND status = 'done'"), 1);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 3 AND outcome = 'converged'"), 1);
  // Nothing started after it: every job without an attempt is still pending,
  // and there are some (the plan had more to do).
  const int64_t never = Count(r, "SELECT count(*) FROM job WHERE attempts = 0");
  EXPECT_GT(never, 0);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM job WHERE attempts = 0 AND status = 'pending'"), never);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE started_at >"
                     " (SELECT max(started_at) FROM attempt WHERE job_id = 3)"), 0);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE outcome = 'running'"), 0);
  EXPECT_EQ(Count(r, "SELECT outcome = 'interrupted' FROM run"), 1);
}

// The root's first start crashes once and is made again, the same start
// (issue 34): the run ends with the answers of a run without the crash, bit
// for bit, and its summary counts every case solved. (Before, the
// neighbours started from the guess and polishing solved the root later:
// other optima, and issue 33 item 12's "solved now 2" of 3.)
TEST(SweepRunner, AStartWhoseWorkerCrashedIsMadeAgainAndTheAnswersAreTheSame) {
  const StudyDefinition study = Load(R"([study]
name = "crash-once"
polish_passes = 1
[base]
nodes = 30
[[sweep]]
kind = "grid"
q_min_kpa = [11.97, 15.0, 18.0]
)");
  const std::string db = TempDb("crash-once");
  setenv("CAVOPT_REAL", CAVOPT_BINARY, 1);
  setenv("CAVOPT_FAKE_CRASH_ONCE", (db + ".crashed").c_str(), 1);
  SweepRunner::Options o;
  o.worker_binary = kFixtures + "/fake_worker.sh";
  const SweepRunner::Summary s = RunSweep(o, study, db);
  unsetenv("CAVOPT_FAKE_CRASH_ONCE");
  const std::string clean_db = TempDb("crash-once-clean");
  SweepRunner::Options real;
  real.worker_binary = CAVOPT_BINARY;
  RunSweep(real, study, clean_db);
  const ResultsReader r(db), clean(clean_db);
  ASSERT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 1 AND outcome = 'crashed'"), 1);
  EXPECT_EQ(Count(r, "SELECT count(*) FROM attempt WHERE job_id = 1 AND round = 1 AND start = 'planned'"), 2);
  const int64_t solved = Count(r, "SELECT count(*) FROM solution WHERE converged");
  EXPECT_EQ(solved, 3) << s.Report();
  EXPECT_EQ(s.solved, solved) << s.Report();
  EXPECT_EQ(s.failed, 0) << s.Report();
  EXPECT_EQ(s.solved, s.warm_converged + s.cold_converged + s.solved_later) << s.Report();
  for (int64_t job = 1; job <= 3; ++job) {
    const auto a = r.Solution(job), b = clean.Solution(job);
    ASSERT_TRUE(a && b) << job;
    EXPECT_TRUE(SameBits(a->metrics.cost_J, b->metrics.cost_J))
        << job << ": " << a->metrics.cost_J << " against " << b->metrics.cost_J;
  }
}

TEST(SweepRunner, BrokenStudyWritesNoDatabase) {
  const std::string db = TempDb("broken");
  const std::string cmd = std::string(CAVOPT_BINARY) + " run " + kFixtures +
                          "/broken.toml --db " + db + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  EXPECT_FALSE(std::filesystem::exists(db));
}

// Flights of one mission (they differ only in their dispersion) share the
// initial plan: once one is done, the others adopt its stored plan instead
// of solving it again, and record where it came from.
TEST(SweepRunner, FlightsOfOneMissionShareTheInitialPlan) {
  const StudyDefinition study = Load(R"(
[study]
name = "flights"
[base]
mode = "guidance"
nodes = 25
tolerance = 1e-6
guidance_cycle_s = 200
[[sweep]]
kind = "grid"
mass_offset = [0.0, 0.01, -0.01, 0.005]
)");
  SweepRunner::Options o;
  o.worker_binary = CAVOPT_BINARY;
  std::ostringstream log;
  o.log = &log;
  const std::string db = TempDb("flights");
  const SweepRunner::Summary s = RunSweep(o, study, db);
  EXPECT_EQ(s.outcome, SweepRunner::Outcome::kFinished);
  ASSERT_EQ(s.solved, 4);
  // Each flight's line says what it flew; a stored flight is never "not kept".
  EXPECT_EQ(log.str().find("not kept"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("flown: e_pos"), std::string::npos) << log.str();
  const ResultsReader r(db);
  int adopted = 0;
  for (int64_t id = 1; id <= 4; ++id) {
    const JobRecord j = r.Job(id);
    const std::optional<SolutionRecord> sol = r.Solution(id);
    ASSERT_TRUE(sol && sol->converged) << id;
    ASSERT_TRUE(r.Flight(id) && r.Flight(id)->impacted) << id;
    if (!j.seed_job_id) {
      EXPECT_GT(sol->total_iterations, 0) << id;  // solved its own plan
      continue;
    }
    ++adopted;
    const int64_t from = *j.seed_job_id;
    EXPECT_FALSE(r.Job(from).seed_job_id) << "a plan's source solved it itself";
    EXPECT_EQ(sol->total_iterations, 0) << id;
    EXPECT_EQ(sol->seed, "plan of job " + std::to_string(from));
    EXPECT_EQ(Count(r, "SELECT seed_job_id FROM attempt WHERE job_id = " + std::to_string(id)),
              from);
    // The plan is the source's, node for node, to the bit.
    const auto nodes = [&](int64_t job) {
      Statement q = r.db().Prepare(
          "SELECT group_concat(printf('%.17g %.17g', t_s, x_m), ';') FROM node WHERE job_id = ?");
      q.Bind(1, job);
      q.Step();
      return q.Text(0);
    };
    EXPECT_EQ(nodes(id), nodes(from)) << id;
  }
  // The plan decides, not which flight finishes first: the mission's first
  // flight in plan order (the least case hash) solves the plan, the other
  // three wait for it and adopt it.
  EXPECT_EQ(adopted, 3);
  const int64_t owner = Count(r, "SELECT job_id FROM job ORDER BY case_hash LIMIT 1");
  EXPECT_FALSE(r.Job(owner).seed_job_id);
  for (int64_t id = 1; id <= 4; ++id) {
    if (id == owner) continue;
    EXPECT_EQ(r.Job(id).seed_job_id, owner) << id;
  }
}

}  // namespace
}  // namespace cavopt
