// The writing side of the results store. Every finished job is one
// transaction: its solution row, all its nodes, samples and NLP point appear
// together or not at all.
//
//   ResultsWriter w("results.db");       // created or migrated to the latest schema
//   int64_t job = w.AddJob(spec);        // the same case twice is the same job
//   w.MarkRunning(job);
//   w.RecordResult(job, spec, result);   // or w.RecordFailure(job, "why")
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/case_solver.hpp"
#include "core/case_spec.hpp"
#include "core/guidance_simulation.hpp"
#include "results_schema/sqlite_db.hpp"

namespace cavopt {

struct StudyRecord {
  std::string name, description, file_path, file_text;
};

class ResultsWriter {
 public:
  explicit ResultsWriter(const std::string& path);

  /// The study's id; a study of the same name and file text is reused.
  int64_t AddStudy(const StudyRecord& study);
  /// The job of this case: inserted as pending if new, else the existing one.
  int64_t AddJob(const CaseSpec& spec);
  /// Records that `study_id` asked for `job_id` as its `position`-th case.
  void LinkJob(int64_t study_id, int64_t job_id, int position);

  /// status = running, attempts + 1, started_at = now, seed recorded.
  void MarkRunning(int64_t job_id, std::optional<int64_t> seed_job_id = std::nullopt);
  /// Stores a solve that ran (converged or not); job status done or failed.
  /// With `attempt`, that attempt row is closed in the same transaction, so
  /// a run killed right after the solve still knows how the attempt ended.
  void RecordResult(int64_t job_id, const CaseSpec& spec, const CaseResult& result,
                    std::optional<int64_t> seed_job_id = std::nullopt,
                    std::optional<int> attempt = std::nullopt);
  /// Stores a closed-loop flight (mode = guidance): its initial plan as the
  /// job's solution, and the guidance_run, guidance_cycle, guidance_sample rows.
  /// `plan_job`: the job whose stored plan the flight took as its initial plan.
  void RecordGuidance(int64_t job_id, const CaseSpec& spec, const GuidanceResult& result,
                      double wall_seconds, std::optional<int> attempt = std::nullopt,
                      std::optional<int64_t> plan_job = std::nullopt);
  /// A job that produced no solution (crash, timeout, invalid case).
  void RecordFailure(int64_t job_id, const std::string& reason, double wall_seconds = 0.0);
  /// Jobs left `running` by a killed run go back to pending (their open
  /// attempts, and the run itself, become 'interrupted'); returns how many.
  /// Only for a caller that holds the run lock (no other run is active).
  int ResetInterrupted();

  /// MarkRunning plus a new `attempt` row; returns the attempt's number.
  int BeginAttempt(int64_t job_id, std::optional<int64_t> seed_job_id,
                   const std::string& ipopt_log);
  /// Closes an attempt. outcome: converged, not_converged, crashed, timeout, interrupted.
  void EndAttempt(int64_t job_id, int attempt, const std::string& outcome,
                  const std::string& reason, std::optional<int> iterations, double wall_seconds);
  /// A job interrupted by the user goes back to pending.
  void MarkPending(int64_t job_id);
  void SetPlannedSeed(int64_t job_id, std::optional<int64_t> seed_job_id);

  /// `run` rows: one per `cavopt run`.
  int64_t BeginRun(std::optional<int64_t> study_id, int workers);
  void EndRun(int64_t run_id, const std::string& outcome, int done, int failed);

  Database& db() { return db_; }

 private:
  void WriteSolutionRows(int64_t job_id, const CavParameters& params, const CaseResult& r);
  /// Job status done (reason empty) or failed, and its attempt closed.
  void FinishJob(int64_t job_id, const std::string& reason, double wall_seconds,
                 std::optional<int64_t> seed, std::optional<int> attempt,
                 std::optional<int> iterations);
  Database db_;
};

}  // namespace cavopt
