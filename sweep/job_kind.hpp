// Job kinds: what a case of each `mode` is, for the run loop and the worker.
// A kind owns its seed choice, its solve in the worker process and the rows
// it stores, so adding a kind is one new file here and one line in
// JobKinds (sweep/job_kinds.cpp); nothing else in the sweep, the store or the
// CLI tests a mode.
//
//   JobKinds kinds;                              // one of each kind, per run
//   const JobKind& kind = kinds.For(spec);       // by the case's `mode`
//   int exit_code = kind.Execute(worker_job, spec);
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "case/case_spec.hpp"
#include "results_schema/results_reader.hpp"
#include "sweep/worker_job.hpp"

namespace cavopt {

/// What the run knows of a job's attempts so far, for its next seed.
struct AttemptHistory {
  int64_t job_id = 0;
  std::optional<int64_t> planned_seed;  // the plan's seed (sweep/seed_planner.hpp)
  std::set<int64_t> tried;              // seeds already tried
};

/// The run's view of the other jobs, for a kind's seed choice.
struct SeedContext {
  /// Whether a job's first solve (its planned start, and the cold one after
  /// it if that failed) has ended with a solution, or without one.
  std::function<bool(int64_t)> is_done, is_failed;
};

class JobKind {
 public:
  virtual ~JobKind() = default;
  /// The `mode` value of its cases.
  virtual std::string_view Name() const = 0;
  /// Whether the seed planner chains it from neighbours (and a failed warm
  /// start retries the next neighbour); false: it starts on its own.
  virtual bool SeedsFromNeighbours() const = 0;
  /// The seed of the job's next attempt: false while it must wait (its seed
  /// is still being solved), true with *seed (none = cold) to start it.
  virtual bool ChooseSeed(const CaseSpec& spec, const AttemptHistory& history,
                          const SeedContext& context, std::optional<int64_t>* seed) const = 0;
  /// A job of this kind is to be run, in plan order (before any ChooseSeed).
  virtual void OnQueued(int64_t job_id, const CaseSpec& spec) = 0;
  /// A job of this kind is done (solved before the run, or by it).
  virtual void OnDone(int64_t job_id, const CaseSpec& spec) = 0;
  /// The worker process's part: read what it needs, solve, store the result
  /// rows and close the attempt in one transaction. Returns a WorkerExit code;
  /// may throw for problems with the database (the worker reports them).
  virtual int Execute(const WorkerJob& job, const CaseSpec& spec) const = 0;
  /// The run log's line for a job it solved (after "job N [label] ").
  virtual std::string DoneLine(const ResultsReader& reader, int64_t job_id, double wall_seconds,
                               std::optional<int64_t> seed) const = 0;
};

/// One object of each kind; values, owned by whoever runs jobs.
class JobKinds {
 public:
  JobKinds();
  /// The kind of the case's `mode` (every mode the case layer accepts has one).
  JobKind& For(const CaseSpec& spec);
  const JobKind& For(const CaseSpec& spec) const;

 private:
  size_t Index(const CaseSpec& spec) const;
  std::vector<std::unique_ptr<JobKind>> kinds_;
};

std::unique_ptr<JobKind> MakeOptimizeJobKind();
std::unique_ptr<JobKind> MakeGuidanceJobKind();

}  // namespace cavopt
