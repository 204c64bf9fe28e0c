// The writing side of the results store. Every finished job is one
// transaction: its solution row, all its nodes, samples and NLP point appear
// together or not at all.
//
//   ResultsWriter w("results.db");       // created, or migrated to the latest schema, once
//   int64_t job = w.AddJob(spec);        // the same case twice is the same job
//   w.MarkRunning(job);
//   w.RecordResult(job, spec, result);   // or w.RecordFailure(job, "why")
//
// A job kind with rows of its own writes them inside RecordJob (one
// transaction with the job's closing), with WriteSolution, WriteTable and the
// declared records of results_schema/record_io.hpp.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <string>

#include <functional>

#include "case/case_spec.hpp"
#include "core/case_solver.hpp"
#include "core/derived_outputs.hpp"
#include "results_schema/imported_point.hpp"
#include "results_schema/job_state.hpp"
#include "results_schema/sqlite_db.hpp"

namespace cavopt {

struct StudyRecord {
  std::string name, description, file_path, file_text;
};

/// What an attempt starts from, for its `attempt` row (schema v6): the seed
/// job and which of its solutions (its attempt number), the study whose plan
/// asked for it, the round (1 = first solve, 2... = polishing) and the kind
/// of start ("neighbour", "guess" or a guess variant's name).
struct AttemptStart {
  std::optional<int64_t> seed_job_id;
  std::optional<int> seed_attempt;
  std::optional<int64_t> study_id;
  std::optional<int> round;
  std::string start;  // empty: "neighbour" or "guess", as the seed says
  std::string seed_import;  // an imported solution's uid (start "imported")
};

/// How a job that ran ends: done (no reason) or failed, and the attempt
/// (if any) closed with it.
struct JobEnd {
  std::string failure_reason;  // empty = done
  double wall_seconds = 0.0;
  std::optional<int64_t> seed_job_id;  // whose solution seeded it
  std::optional<int> attempt;          // the attempt row to close
  std::optional<int> iterations;
};

class ResultsWriter {
 public:
  explicit ResultsWriter(const std::string& path,
                         double busy_timeout_s = Database::kDefaultBusyTimeoutS);

  /// The study's id; a study of the same name and file text is reused.
  int64_t AddStudy(const StudyRecord& study);
  /// The job of this case: inserted as pending if new, else the existing one.
  int64_t AddJob(const CaseSpec& spec);
  /// Records that `study_id` asked for `job_id` as its `position`-th case.
  void LinkJob(int64_t study_id, int64_t job_id, int position);
  /// The study's first `jobs.size()` cases are `jobs` now: a job linked at
  /// one of those positions that is none of them (a case whose identity a
  /// newer program changed, e.g. a new default) is unlinked from the study;
  /// the job and its results stay in the database. Returns how many.
  int UnlinkReplacedJobs(int64_t study_id, const std::vector<int64_t>& jobs);

  /// status = running, attempts + 1, started_at = now, seed recorded.
  void MarkRunning(int64_t job_id, std::optional<int64_t> seed_job_id = std::nullopt);
  /// Stores a solve that ran (converged or not); job status done or failed.
  /// A job that already has a converged solution keeps it unless this one
  /// converged to a lower J; the attempt is closed either way, saying so.
  /// With `attempt`, that attempt row is closed in the same transaction, so
  /// a run killed right after the solve still knows how the attempt ended.
  /// True if this result was stored.
  bool RecordResult(int64_t job_id, const CaseSpec& spec, const CaseResult& result,
                    std::optional<int64_t> seed_job_id = std::nullopt,
                    std::optional<int> attempt = std::nullopt);
  /// Whether RecordResult would store `result` as the database stands: it
  /// replaces no converged solution of lower or equal J. The stored J only
  /// falls, so false stays false.
  bool WouldStore(int64_t job_id, const CaseResult& result);
  /// In one transaction: `rows` writes the job's result rows (with the
  /// Write* members or db()), then the job and its attempt are closed as `end` says.
  void RecordJob(int64_t job_id, const std::function<void()>& rows, const JobEnd& end);
  /// The solution of a solve: its `solution`, `node`, `sample` and
  /// `nlp_point` rows (replacing earlier ones). Inside RecordJob.
  void WriteSolution(int64_t job_id, const CavParameters& params, const CaseResult& result);
  /// The job's `nlp_point` row: `point` and the scheme and layout of the
  /// transcription it is a point of (replacing an earlier row). Inside
  /// RecordJob; WriteSolution writes it for a case.
  void WriteNlpPoint(int64_t job_id, const Transcription& of, const StartPoint& point);
  /// A per-job table's rows, numbered by `index_column` from 0.
  void WriteTable(const std::string& table, const char* index_column, int64_t job_id,
                  const NodeTable& rows);
  /// A job that produced no solution (crash, timeout, invalid case).
  void RecordFailure(int64_t job_id, const std::string& reason, double wall_seconds = 0.0);
  /// Jobs left `running` by a killed run go back to pending (their open
  /// attempts, and the run itself, become 'interrupted'); returns how many.
  /// Only for a caller that holds the run lock (no other run is active).
  int ResetInterrupted();

  /// MarkRunning plus a new `attempt` row; returns the attempt's number.
  int BeginAttempt(int64_t job_id, std::optional<int64_t> seed_job_id,
                   const std::string& ipopt_log);
  int BeginAttempt(int64_t job_id, const AttemptStart& start, const std::string& ipopt_log);
  /// Closes an attempt that is still open (a closed one is left as it is).
  void EndAttempt(int64_t job_id, int attempt, AttemptOutcome outcome,
                  const std::string& reason, std::optional<int> iterations, double wall_seconds);
  /// A job interrupted by the user goes back to pending.
  void MarkPending(int64_t job_id);
  void SetPlannedSeed(int64_t job_id, std::optional<int64_t> seed_job_id);
  /// After a run's tasks on a job: done if it has a converged solution,
  /// else failed (with `reason` if it has none yet); a job with tasks still
  /// to run goes back to pending.
  void SettleJob(int64_t job_id, bool complete, const std::string& reason);
  /// The attempt whose solution the job holds now (or held at the end of
  /// round `as_of_round` of a plan), its point kept in `attempt_point` (a
  /// solution stored before schema v6 is entered there under its last
  /// converged attempt, or 0). None: no converged solution (by then).
  std::optional<int> SolutionVersion(int64_t job_id, std::optional<int> as_of_round = std::nullopt);
  void SetOptimumCheck(int64_t job_id, OptimumCheck check);
  /// Copies a solution into imported_point, once (by its uid).
  void Import(const ImportedPoint& point);

  /// `run` rows: one per `cavopt run`; `shard` = (index, count), 1-based,
  /// for a run of one shard of a study.
  int64_t BeginRun(std::optional<int64_t> study_id, int workers,
                   std::optional<std::pair<int, int>> shard = std::nullopt);
  void EndRun(int64_t run_id, const std::string& outcome, int done, int failed);

  Database& db() { return db_; }
  /// The WAL folded into the database file (after a run: the .db alone holds
  /// every committed result).
  bool Checkpoint() { return db_.Checkpoint(); }

 private:
  void FinishJob(int64_t job_id, const JobEnd& end);
  std::optional<double> StoredCost(int64_t job_id);  // the converged solution's J
  void WriteAttemptPoint(int64_t job_id, int attempt, const CaseResult& r);
  void WriteAttemptFactorization(int64_t job_id, int attempt, const CaseResult& r);
  void InsertNlpPoint(int64_t job_id, CollocationScheme scheme, int layout, const StartPoint& p);
  Database db_;
};

}  // namespace cavopt
