// The run loop of `cavopt run` (sweep/sweep_runner.hpp), internal to the
// sweep: one Sweep per run, its members split by idea over
// sweep_runner.cpp (the loop, its workers and the run's record),
// sweep_cases.cpp (the cases: registered, planned, restored, added, queued)
// and sweep_rounds.cpp (seeds ready, polishing rounds, waves, verdicts).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/case_solver.hpp"
#include "results_schema/database_merge.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/writer_lock.hpp"
#include "sweep/case_source.hpp"
#include "sweep/first_solve.hpp"
#include "sweep/imported_starts.hpp"
#include "sweep/job_kind.hpp"
#include "sweep/seed_planner.hpp"
#include "sweep/start_kind.hpp"
#include "sweep/study_shards.hpp"
#include "sweep/sweep_runner.hpp"
#include "sweep/worker_process.hpp"

namespace cavopt::sweep_run {

using Clock = std::chrono::steady_clock;
inline double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// One start of one job (sweep/start_kind.hpp): round 1 is the planned start
// and the study's extra starts (guess variants); rounds 2... are polishing
// starts from a neighbour's solution, named exactly (seed_attempt).
struct Task {
  int64_t job_id = 0;
  int round = 1;
  Start start;
  std::optional<int64_t> seed;      // fixed, or for a planned start chosen when it is ready
  std::optional<int> seed_attempt;  // which of the seed's solutions
  bool seed_chosen = false;
  bool dropped = false;  // a planned start that need not run (Ready says why)
  std::string seed_import = {};  // an imported start's solution (imported_point uid)
};

inline const Start kPlanned{StartKind::kPlanned, {}}, kGuess{StartKind::kGuess, {}},
    kPolish{StartKind::kPolish, {}}, kImported{StartKind::kImported, {}};

// A job's place in the plan and its first solve (sweep/first_solve.hpp).
struct JobState {
  PlanInput input;
  std::optional<int64_t> planned_seed;
  std::vector<Start> extra_starts;  // the run's and its own study file's
  AttemptHistory history;
  bool polishable = false;     // neighbours' solutions may improve it
  bool seeds_from_best = false;  // warm from its seed's best round-1 start (CaseSource)
  bool starts_on_seed_mesh = false;  // its seeded round-1 starts refine from the seed's mesh (CaseSource)
  FirstSolve first;
  int outstanding = 0;         // its tasks queued or running
  bool touched = false;        // this run started a task of it
  bool had_solution = false;   // a converged solution when the run began
  std::string last_reason;
};

// The planned start ended (the one place, live or read back on a resume):
// its seed is tried. True when its cold fallback must follow: not after a
// warm start whose closest approach showed the target out of reach
// (core/case_solver.hpp), since a cold guess at such a target is what that
// check replaces (measured on one footprint ray: 13-21 s a case, and it
// found no target its warm start had not). The heat check's verdict is
// followed by the guess: from another start its lowest heat load may lie
// lower.
inline bool EndPlanned(JobState& j, std::optional<int64_t> seed, std::optional<int> solution,
                       std::string_view reason) {
  j.history.tried.insert(seed.value_or(0));
  const bool settled = seed && !solution && ShowsTargetUnreachable(reason);
  return j.first.PlannedEnded(seed.has_value() && !settled, solution);
}

inline std::optional<int> SolutionOf(bool converged, int attempt) {
  return converged ? std::optional(attempt) : std::nullopt;
}

struct Running {
  Task task;
  WorkerProcess process;
  int attempt = 0;
  Clock::time_point started;
  bool timed_out = false;
  std::string out_file;
};

inline std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

class Sweep {
 public:
  Sweep(const SweepRunner::Options& o, CaseSource& source, const std::string& db_path)
      : o_(o), source_(source), study_(source.Study()),
        db_path_(std::filesystem::absolute(db_path).string()), lock_(db_path_),
        writer_(db_path_, o.busy_timeout_s), reader_(db_path_, o.busy_timeout_s) {}

  SweepRunner::Summary Run();

 private:
  void Prepare();
  std::vector<int64_t> Register(const std::vector<StudyCase>& initial);
  std::set<int64_t> RestoreAdded();
  void AddJobState(const PlanInput& in, std::optional<int64_t> planned_seed,
                   const std::vector<std::string>& own_extra_starts);
  void PlanNeighbours();
  void Begin(JobState& j, bool todo, const std::vector<AttemptRecord>& made);
  bool AddFromSource();
  bool IsCold(const CaseSpec& spec) const;
  void SelectWave();
  int ShardOf(const Task& t, int index_in_round) const;
  void QueueRoundOne(JobState& j, const std::vector<AttemptRecord>& attempts, bool retry);
  bool NextRound();
  bool Ready(Task& t);
  void Launch(Task t);
  void Finish(Running& r);
  bool RepeatAfterAccident(const Task& t, int attempt);
  void AfterFirstSolve(JobState& j);
  void Loop(bool sharded);
  bool Dispatch();
  void PollRunning();
  void AbortRunning();
  void Close(int64_t run_id, bool sharded);
  void Conclude();
  void Progress(bool force = false);
  void StopForStore(const std::string& why);
  void Log(const std::string& line);
  /// Log, or with no log the warnings stream: what the user must act on.
  void Warn(const std::string& line);

  const SweepRunner::Options& o_;
  CaseSource& source_;
  const StudyDefinition& study_;
  std::string db_path_;
  WriterLock lock_;  // held for the whole run, its connections' lifetime included
  ResultsWriter writer_;
  ResultsReader reader_;
  std::string log_dir_, binary_;
  std::deque<Task> queue_;
  std::vector<std::unique_ptr<Running>> running_;
  JobKinds kinds_;
  std::map<int64_t, JobState> jobs_;
  std::vector<int64_t> order_;                       // plan order
  std::map<int64_t, std::vector<int64_t>> neighbours_;  // polishing
  std::map<int64_t, ShardPlace> place_;  // a sharded run: each case's first solve
  std::unique_ptr<ImportedStarts> imports_;  // read when the run begins
  int round_ = 1;
  int initial_cases_ = 0;  // the source's initial cases; those added are linked after them
  int added_ = 0;          // cases the source added to the study (by this run or earlier ones)
  int pending_again_ = 0;  // tasks whose worker could not store its result
  int aborted_ = 0;        // running starts a second Ctrl-C sent back to pending
  std::vector<double> attempt_seconds_;
  SweepRunner::Summary s_;
  ShardBaseline baseline_;  // a shard: what its database held before the run
  Clock::time_point t0_ = Clock::now(), last_progress_{};
  int64_t study_id_ = 0;
  bool stop_ = false;  // the database could not be written: no new tasks
  bool counting_ = false;  // first solves that end now are this run's
};

}  // namespace cavopt::sweep_run
