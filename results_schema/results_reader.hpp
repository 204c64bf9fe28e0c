// The reading side of the results store: jobs, solutions, flights, nodes and
// NLP points back as the core's and the case layer's types, and job
// selection for exports. Read-only: it opens the file read-only and in
// query-only mode, and never migrates (a writer does that, once).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "case/case_spec.hpp"
#include "case/result_records.hpp"
#include "core/derived_outputs.hpp"
#include "core/ipopt_solver.hpp"
#include "core/mesh.hpp"
#include "core/trajectory.hpp"
#include "results_schema/imported_point.hpp"
#include "results_schema/job_state.hpp"
#include "results_schema/sqlite_db.hpp"

namespace cavopt {

struct JobRecord {
  int64_t job_id = 0;
  std::string case_hash, label;
  JobStatus status = JobStatus::kPending;
  int attempts = 0;
  std::optional<int64_t> seed_job_id;
  std::optional<std::string> failure_reason;
  std::optional<double> wall_seconds;
  CaseSpec spec;
};

/// One row of `attempt`: a try at a job, from a seed or a guess.
struct AttemptRecord {
  int64_t job_id = 0;
  int attempt = 0;
  std::optional<int64_t> study_id;
  std::optional<int> round;  // none: written before schema v6, or outside a plan
  std::string start;         // "planned", "guess", a guess variant, "polish"
  std::optional<int64_t> seed_job_id;
  std::optional<int> seed_attempt;
  AttemptOutcome outcome = AttemptOutcome::kRunning;
  std::optional<double> cost_J;
  bool converged = false, kept = false;
  std::optional<int> iterations;  // all its Ipopt calls; none while running
  std::string reason;             // how it ended, in words ("" = none given)
  // Its factorization (schema v10; "" / none / 0 before).
  std::string linear_solver;
  std::optional<int> factorizations;
  int fallbacks = 0;
  std::string fallback_reason, watchdog_reason;  // "" = none
  std::string seed_import;  // the imported solution it started from (schema v11; "" = none)
};


/// Which jobs an export or query covers; the criteria are ANDed.
struct JobSelector {
  std::string study;              // study name; empty = any
  std::vector<int64_t> job_ids;   // empty = any
  std::string where;              // SQL condition on `job` columns, e.g. "nodes = 100"
  bool with_solution = true;      // only jobs that have a solution row
};

class ResultsReader {
 public:
  /// Opens an existing database of this build's schema version. Throws
  /// SqliteError for a missing file, a foreign or newer one, and for an older
  /// schema (naming the command that migrates it); writes nothing.
  explicit ResultsReader(const std::string& path,
                         double busy_timeout_s = Database::kDefaultBusyTimeoutS);

  std::vector<int64_t> SelectJobs(const JobSelector& selector) const;
  JobRecord Job(int64_t job_id) const;
  std::vector<JobRecord> Jobs(const JobSelector& selector) const;
  std::optional<SolutionRecord> Solution(int64_t job_id) const;
  /// The flight of a guidance job; empty for any other job.
  std::optional<FlightRecord> Flight(int64_t job_id) const;
  /// A guided flight's re-solves, in order.
  std::vector<CycleRecord> Cycles(int64_t job_id) const;
  NodeTable Nodes(int64_t job_id) const;
  /// The solution rebuilt as its interpolant (from the node table).
  std::optional<LglTrajectory> Trajectory(int64_t job_id) const;
  /// The mesh of the job's stored solution (one global segment for a
  /// solution stored before schema v5); nullopt without a solution.
  std::optional<Mesh> SolutionMesh(int64_t job_id) const;
  /// The refinement passes of the job's stored solution, in order.
  std::vector<MeshPassRecord> MeshPasses(int64_t job_id) const;
  /// dJ/dp of the job's stored solution per study-file key (schema v8; empty
  /// for a solution stored before it or without multipliers).
  std::vector<SensitivityRecord> Sensitivities(int64_t job_id) const;
  /// The stored NLP solution, for warm starts: a point of the CAV's LGL
  /// transcription (std::runtime_error, naming both, if it is another's).
  std::optional<StartPoint> NlpPoint(int64_t job_id) const;
  /// The stored NLP point read as a point of `as` (any transcription): its
  /// scheme, layout and sizes must be as's.
  std::optional<StartPoint> NlpPoint(int64_t job_id, const Transcription& as) const;
  /// One of the job's solutions as it was when attempt `attempt` found it
  /// (attempt_point, schema v6): the NLP point and its mesh.
  struct StoredPoint {
    StartPoint point;
    Mesh mesh;
  };
  std::optional<StoredPoint> AttemptPoint(int64_t job_id, int attempt) const;
  /// The attempts of one job, or of every job (job_id none), by job and number.
  std::vector<AttemptRecord> Attempts(std::optional<int64_t> job_id = std::nullopt) const;
  std::optional<AttemptRecord> Attempt(int64_t job_id, int attempt) const;

  /// The job's current solution as a start for the same problem elsewhere:
  /// its kept attempt of lowest J with a stored point (none: no converged
  /// solution, or one stored before schema v6 without its point), with that
  /// attempt's uid and this file as its origin; problem_hash is left empty.
  std::optional<ImportedPoint> SolutionAsImport(int64_t job_id) const;
  /// An imported solution (imported_point), point and mesh included.
  std::optional<ImportedPoint> Imported(const std::string& uid) const;

  Database& db() const { return db_; }

 private:
  mutable Database db_;
};

}  // namespace cavopt
