// `cavopt run`: a study's cases solved in a pool of worker processes, each
// warm-started as planned (sweep/seed_planner.hpp), every attempt recorded,
// resumable after any interruption.
//
//   SweepRunner::Options options;            // 2 workers, 900 s job timeout
//   SweepRunner::Summary summary = RunSweep(options, study, "results.db");
//   std::cout << summary.Report();
//
// The cases come from a source (sweep/case_source.hpp): the study file's
// list, or one that adds cases while the run goes on.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "sweep/case_source.hpp"
#include "sweep/study_file.hpp"

namespace cavopt {

struct SweepRunner {
  struct Options {
    int workers = 2;
    /// A solve running longer is killed and recorded as a timeout. N = 100
    /// solves take seconds; the default only catches a hung solver.
    double job_timeout_s = 900.0;
    bool retry_failed = false;   // re-run jobs an earlier run left failed
    /// How long the run and its workers wait for another program's write
    /// lock on the database before the run stops (nothing is lost).
    double busy_timeout_s = 30.0;
    std::string worker_binary;   // empty: this program (/proc/self/exe)
    std::string log_dir;         // empty: "<database>.logs" next to it
    std::ostream* log = nullptr; // one line per finished job; null = silent
    /// Where a stop for the store and the WAL's warning go when `log` is
    /// null (--quiet): they say what to keep and how to resume.
    std::ostream* warnings = nullptr;
    bool live_progress = false;  // redraw a status line (for a terminal)
    /// Shard `shard_index` (1-based) of `shard_count`: run only this shard's
    /// share of the study's next wave, and stop (sweep/study_shards.hpp).
    /// 0 of 0: the whole study.
    int shard_index = 0, shard_count = 0;
    /// A shard that finishes its wave writes what it added here (an atomic
    /// rename; results_schema/database_merge.hpp, WriteShardDelta).
    std::string shard_publish;
    /// With shard_count: start nothing; count each shard's ready starts of
    /// the next wave (Summary::wave_starts) and write nothing but the
    /// study's registration.
    bool wave_dry_run = false;
    bool IsValid(std::string* why) const;
  };

  /// kStoreUnavailable: the database could not be written (busy past
  /// busy_timeout_s, disk full, I/O error); the run stopped, losing nothing.
  enum class Outcome { kFinished, kInterrupted, kAborted, kStoreUnavailable };

  struct Summary {
    Outcome outcome = Outcome::kFinished;
    int cases = 0;        // distinct cases of the study (and those its source added)
    int already_done = 0; // skipped: solved before this run (by any study)
    int solved = 0, failed = 0, pending = 0;  // by this run / left over
    int attempts = 0;
    int warm_converged = 0, cold_converged = 0;  // how the first solves ended
    /// Solved by this run although their first solve ended without a
    /// solution (a crashed or failed first start; another start found one).
    int solved_later = 0;
    int rounds = 0;             // 1 + polishing rounds run
    int polish_improved = 0;    // cases whose J polishing lowered
    double polish_largest_gain = 0.0;  // the largest relative fall of J
    int fixed_point_cases = 0;  // no neighbour's final solution improves them
    double wall_seconds = 0.0;
    /// A wave's dry run: shard i's starts ready now (index i - 1), and the
    /// starts left in the study (0: the study is complete).
    std::vector<int> wave_starts;
    int starts_left = 0;
    std::string log_dir;
    std::string stopped_because;  // kStoreUnavailable: the database's error
    std::string Report() const;
  };
};

/// Runs the study into the database (created if missing). Throws only for
/// problems with the database or the log folder; solver outcomes are data.
SweepRunner::Summary RunSweep(const SweepRunner::Options& options, const StudyDefinition& study,
                              const std::string& db_path);
/// The same with the cases of `source` (RunSweep above: StudyCaseSource).
/// A sharded run (and a wave's dry run) takes its initial cases only.
SweepRunner::Summary RunSweep(const SweepRunner::Options& options, CaseSource& source,
                              const std::string& db_path);

}  // namespace cavopt
