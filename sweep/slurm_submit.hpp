// `cavopt submit`: a study run on a Slurm cluster as job arrays, one wave at
// a time (sweep/study_shards.hpp), merged into one database (issue 14).
//
// One call merges the shards that finished since the last call, plans the
// next wave on the merged results and submits it: a job array (one task per
// shard with work, each solving on node-local scratch into its own shard
// database) and a merge job that depends on it (`--dependency=afterok`) and
// makes the same call again. So one `cavopt submit` runs the whole study,
// and calling it again after a failure submits only what is missing.
//
//   SlurmSubmit::Options o;  o.tasks = 4;
//   SlurmSubmit::Summary s = SubmitStudy(o, "studies/x.toml", study, "x.db");
//   std::cout << s.Report();
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "sweep/study_file.hpp"

namespace cavopt {

struct SlurmSubmit {
  struct Options {
    int tasks = 4;             // shards: array tasks of a wave, at most
    int workers_per_task = 1;  // worker processes (and CPUs) per task
    std::string partition;     // sbatch --partition, if set
    std::string time;          // sbatch --time, if set (Slurm's format)
    bool dry_run = false;      // print the scripts; submit and write nothing
    std::string binary;        // empty: this program
    std::ostream* log = nullptr;
    bool IsValid(std::string* why) const;
  };
  enum class Outcome { kSubmitted, kComplete, kAlreadyQueued, kDryRun };
  struct Summary {
    Outcome outcome = Outcome::kSubmitted;
    int merged_shards = 0;     // merged by this call
    int wave = 0;              // the wave submitted (or printed)
    std::vector<int> shards;   // its array task ids
    int starts_left = 0;       // starts of the study still to run
    std::string array_job, merge_job;  // Slurm job ids
    std::vector<std::string> queued;   // kAlreadyQueued: the study's jobs in the queue
    std::string Report() const;
  };
};

/// `study_path` is the study file the tasks read; `db_path` the merged
/// database (created by the first call). Throws std::runtime_error with
/// context when Slurm's commands fail or a file cannot be written.
SlurmSubmit::Summary SubmitStudy(const SlurmSubmit::Options& options, const std::string& study_path,
                                 const StudyDefinition& study, const std::string& db_path);

/// For `cavopt status`: the waves of a submitted study (shards published,
/// merged) and its jobs in Slurm's queue. Empty if it was never submitted.
std::string SlurmProgress(const std::string& db_path);

/// The folder beside a database that holds its waves' scripts and shards.
std::string SlurmFolder(const std::string& db_path);

}  // namespace cavopt
