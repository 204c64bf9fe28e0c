// The worker's job execution (sweep/worker_job.hpp) in this process: read the
// job (and its seed) from the database, solve, store, close the attempt.
#include "sweep/worker_job.hpp"

#include <gtest/gtest.h>

#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::TempDir;

CaseSpec SmallCase(double k3) {
  CaseSpec s;
  std::string why;
  EXPECT_TRUE(s.Set("nodes", int64_t{25}, &why)) << why;
  EXPECT_TRUE(s.Set("k3", k3, &why)) << why;
  EXPECT_TRUE(s.Set("tolerance", 1e-6, &why)) << why;
  return s;
}

WorkerJob JobOf(const std::string& db, int64_t job, int attempt,
                std::optional<int64_t> seed = std::nullopt) {
  WorkerJob w;
  w.db_path = db;
  w.job_id = job;
  w.attempt = attempt;
  w.seed_job_id = seed;
  return w;
}

TEST(WorkerJob, SolvesColdThenWarmFromTheStoredSolution) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  ResultsWriter w(db);
  const int64_t first = w.AddJob(SmallCase(0.1));
  const int64_t second = w.AddJob(SmallCase(0.2));

  ASSERT_EQ(RunWorkerJob(JobOf(db, first, w.BeginAttempt(first, std::nullopt, "log"))),
            kWorkerConverged);
  ASSERT_EQ(RunWorkerJob(JobOf(db, second, w.BeginAttempt(second, first, "log"), first)),
            kWorkerConverged);

  const ResultsReader r(db);
  for (int64_t id : {first, second}) {
    EXPECT_EQ(r.Job(id).status, JobStatus::kDone);
    const auto s = r.Solution(id);
    ASSERT_TRUE(s && s->converged);
    EXPECT_LT(s->max_violation, 1e-6);
    EXPECT_EQ(r.Nodes(id).rows.rows(), 25);
    ASSERT_TRUE(r.NlpPoint(id));
    // The worker closed its attempt with the result, in one transaction.
    EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM attempt WHERE outcome = 'converged' AND"
                            " iterations = " + std::to_string(s->total_iterations) +
                            " AND job_id = " + std::to_string(id)),
              1);
  }
  const auto cold = r.Solution(first), warm = r.Solution(second);
  EXPECT_EQ(cold->seed, "guess");
  EXPECT_EQ(warm->seed, "seed(M=25)");
  EXPECT_EQ(r.Job(second).seed_job_id, first);
  // A warm start from a neighbour needs fewer iterations than the cold ladder.
  EXPECT_LT(warm->total_iterations, cold->total_iterations);
  // More k3 weight on the bank rate cannot make the weighted cost cheaper.
  EXPECT_GT(warm->metrics.cost_J, cold->metrics.cost_J);
}

TEST(WorkerJob, ASeedWithoutASolutionIsAnErrorAndStoresNothing) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  ResultsWriter w(db);
  const int64_t seed = w.AddJob(SmallCase(0.1));  // pending: nothing stored
  const int64_t job = w.AddJob(SmallCase(0.2));
  const int attempt = w.BeginAttempt(job, seed, "log");
  EXPECT_EQ(RunWorkerJob(JobOf(db, job, attempt, seed)), kWorkerError);
  const ResultsReader r(db);
  EXPECT_FALSE(r.Solution(job));
  EXPECT_EQ(r.Job(job).status, JobStatus::kRunning);  // the run decides what happens next
  EXPECT_EQ(Count(r.db(), "SELECT count(*) FROM attempt WHERE outcome = 'running'"), 1);
}

TEST(WorkerJob, AMissingDatabaseOrJobIsAnError) {
  TempDir dir;
  EXPECT_EQ(RunWorkerJob(JobOf(dir.File("missing.db"), 1, 1)), kWorkerError);
  const std::string db = dir.File("r.db");
  { ResultsWriter w(db); }
  EXPECT_EQ(RunWorkerJob(JobOf(db, 42, 1)), kWorkerError);
}

}  // namespace
}  // namespace cavopt
