#include "sweep/sweep_runner.hpp"

#include "sweep/design_case_source.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <sstream>
#include <thread>

#include "core/ipopt_solver.hpp"
#include "sweep/polish_history.hpp"
#include "sweep/sweep_run.hpp"
#include "sweep/worker_job.hpp"

namespace cavopt {

namespace {

// Ctrl-C count. A signal handler can only reach static storage, so this one
// flag is the exception to "no globals"; it is read only by RunSweep.
volatile std::sig_atomic_t g_interrupts = 0;
extern "C" void OnInterrupt(int) { g_interrupts = g_interrupts + 1; }

// Installs the handler for the duration of a run.
class InterruptScope {
 public:
  InterruptScope() {
    g_interrupts = 0;
    struct sigaction sa {};
    sa.sa_handler = OnInterrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

using sweep_run::Fmt;

namespace sweep_run {

void Sweep::Log(const std::string& line) {
  if (!o_.log) return;
  if (o_.live_progress) *o_.log << "\r\033[K";
  *o_.log << line << "\n";
  Progress(true);
}

void Sweep::Warn(const std::string& line) {
  if (o_.log) return Log(line);
  if (o_.warnings) *o_.warnings << line << "\n";
}

void Sweep::StopForStore(const std::string& why) {
  if (!stop_) Warn("the database could not be written (" + why + "): no new jobs; resume with the same command");
  stop_ = true;
  s_.outcome = SweepRunner::Outcome::kStoreUnavailable;
  s_.stopped_because = why;
}

void Sweep::Progress(bool force) {
  if (!o_.log || !o_.live_progress) return;
  if (!force && Since(last_progress_) < 0.5) return;
  last_progress_ = Clock::now();
  std::ostringstream s;
  int done = 0;
  for (const auto& [id, j] : jobs_) done += j.first.Solved();
  s << "\r\033[K[round " << round_ << ": " << done << " solved / " << jobs_.size() << "]";
  for (const auto& r : running_)
    s << " job " << r->task.job_id << " (" << Fmt("%.0f", Since(r->started)) << " s)";
  const size_t left = queue_.size() + running_.size();
  if (!attempt_seconds_.empty() && left > 0) {
    double mean = 0;
    for (double x : attempt_seconds_) mean += x;
    mean /= double(attempt_seconds_.size());
    s << " round ETA " << Fmt("%.0f", mean * double(left) / o_.workers) << " s";
  }
  *o_.log << s.str() << std::flush;
}

void Sweep::Launch(Task t) {
  const int next_attempt = reader_.Job(t.job_id).attempts + 1;
  const std::string stem =
      "job-" + std::to_string(t.job_id) + "-attempt-" + std::to_string(next_attempt);
  const std::filesystem::path dir(log_dir_);
  const std::string ipopt_log = (dir / (stem + ".ipopt.log")).string();
  const std::string out_file = (dir / (stem + ".out")).string();
  const std::string rel =
      std::filesystem::relative(ipopt_log, std::filesystem::path(db_path_).parent_path()).string();
  AttemptStart as;
  as.seed_job_id = t.seed;
  as.seed_attempt = t.seed_attempt;
  as.study_id = study_id_;
  as.round = t.round;
  as.start = ToString(t.start);
  as.seed_import = t.seed_import;
  int attempt = 0;
  try {
    attempt = writer_.BeginAttempt(t.job_id, as, rel);
  } catch (const SqliteError& e) {
    if (!e.IsUnavailable()) throw;
    StopForStore(e.what());  // nothing was written: the start waits for the next run
    queue_.push_front(std::move(t));
    return;
  }
  std::vector<std::string> argv = {binary_, "worker", "--db", db_path_, "--job",
                                   std::to_string(t.job_id), "--attempt", std::to_string(attempt),
                                   "--ipopt-log", ipopt_log, "--busy-timeout",
                                   Fmt("%.17g", o_.busy_timeout_s), "--threads",
                                   std::to_string(SolveThreadsFor(o_.workers))};
  if (t.seed) {
    argv.push_back("--seed-job");
    argv.push_back(std::to_string(*t.seed));
    if (study_.search.seed_perturbation > 0) {
      argv.push_back("--seed-perturbation");
      argv.push_back(Fmt("%.17g", study_.search.seed_perturbation));
    }
    if (study_.search.seed_limit_path) argv.push_back("--seed-limit-path");
    if (jobs_.at(t.job_id).starts_on_seed_mesh) argv.push_back("--start-on-seed-mesh");
    if (study_.search.watchdog_factor > 0) {
      argv.push_back("--watchdog-factor");
      argv.push_back(Fmt("%.17g", study_.search.watchdog_factor));
      argv.push_back("--watchdog-floor");
      argv.push_back(std::to_string(study_.search.watchdog_floor_iterations));
    }
  }
  WorkerProcess proc(argv, out_file);
  ++s_.attempts;
  jobs_.at(t.job_id).touched = true;
  running_.push_back(std::make_unique<Running>(
      Running{std::move(t), std::move(proc), attempt, Clock::now(), false, out_file}));
}

void Sweep::Finish(Running& r) {
  const double wall = Since(r.started);
  const Task& t = r.task;
  JobState& j = jobs_.at(t.job_id);
  const std::optional<AttemptRecord> closed = reader_.Attempt(t.job_id, r.attempt);
  const bool stored = closed && closed->outcome != AttemptOutcome::kRunning;
  // A worker that could not store its result (busy past the timeout, disk
  // full): not a try of the job's; it waits for the next run, and so do the rest.
  if (!stored && !r.timed_out && r.process.Exited() &&
      r.process.ExitCode() == kWorkerStoreUnavailable) {
    const std::string last = LastLineOf(r.out_file);
    const std::string reason =
        last.empty() ? "the worker could not write the database (its message could not be saved)" : last;
    writer_.EndAttempt(t.job_id, r.attempt, AttemptOutcome::kInterrupted, reason, std::nullopt, wall);
    writer_.SettleJob(t.job_id, false, reason);
    Log("job " + std::to_string(t.job_id) + " [" + j.input.spec.Label() + "] not stored: " + reason);
    ++pending_again_;
    StopForStore(reason);
    return;
  }
  // What the database says wins: a worker killed (timeout) just after it
  // committed its result has still made its attempt. A worker that stored a
  // result closed its attempt in the same transaction; the run closes only
  // the attempts of workers that stored nothing.
  AttemptOutcome outcome;
  std::string reason;
  if (stored) {
    outcome = closed->outcome;
    if (!closed->converged) reason = reader_.Job(t.job_id).failure_reason.value_or("not converged");
  } else if (r.timed_out) {
    outcome = AttemptOutcome::kTimeout;
    reason = "timeout: killed after " + Fmt("%.0f", o_.job_timeout_s) + " s";
  } else {
    outcome = AttemptOutcome::kCrashed;
    const std::string last = LastLineOf(r.out_file);
    reason = "worker " + r.process.Describe() + (last.empty() ? "" : ": " + last);
  }
  if (!stored) writer_.EndAttempt(t.job_id, r.attempt, outcome, reason, std::nullopt, wall);
  attempt_seconds_.push_back(wall);
  const bool converged = stored && closed->converged;
  if (!converged) j.last_reason = reason;
  if (!stored && RepeatAfterAccident(t, r.attempt)) {
    Log("job " + std::to_string(t.job_id) + " [" + j.input.spec.Label() + "] round " +
        std::to_string(t.round) + " " + ToString(t.start) + ": " + ToString(outcome) + " (" +
        reason + "), attempt " + std::to_string(r.attempt) + "; the same start again");
    return;
  }
  --j.outstanding;

  if (t.round == 1 && t.start == kPlanned) {
    if (EndPlanned(j, t.seed, SolutionOf(converged, r.attempt), reason)) {  // the cold start after a failed warm one
      ++j.outstanding;
      queue_.push_front({t.job_id, 1, kGuess, std::nullopt, std::nullopt, true});
    }
  } else if (t.round == 1 && t.start == kGuess) {
    j.first.GuessEnded(SolutionOf(converged, r.attempt));
  }
  AfterFirstSolve(j);
  if (j.outstanding == 0) writer_.SettleJob(t.job_id, j.first.Ended(), j.last_reason);

  std::ostringstream line;
  line << "job " << t.job_id << " [" << j.input.spec.Label() << "] round " << t.round << " "
       << ToString(t.start) << ": ";
  const std::string from = t.seed ? "warm from job " + std::to_string(*t.seed)
                           : !t.seed_import.empty() ? "warm from imported solution " + t.seed_import.substr(0, 8)
                                                    : std::string("cold");
  if (converged && closed->kept && t.seed_import.empty()) {
    line << kinds_.For(j.input.spec).DoneLine(reader_, t.job_id, wall, t.seed);
  } else if (converged) {
    line << "converged J=" << Fmt("%.6g", closed->cost_J.value_or(0.0)) << " " << Fmt("%.2f", wall)
         << " s " << from << (closed->kept ? ", kept" : ", not kept: the solution's J is as low or lower");
  } else {
    line << ToString(outcome) << " (" << reason << ") " << Fmt("%.2f", wall) << " s, attempt "
         << r.attempt << " " << from;
  }
  Log(line.str());
}

// A start whose worker crashed or timed out is made again, from the same
// seed, at once (kAccidentRepeats times): its outcome must not depend on the
// accident. True if it was queued again.
bool Sweep::RepeatAfterAccident(const Task& t, int attempt) {
  const std::vector<AttemptRecord> attempts = reader_.Attempts(t.job_id);
  const auto it = std::find_if(attempts.begin(), attempts.end(),
                               [&](const AttemptRecord& a) { return a.attempt == attempt; });
  if (it == attempts.end() || !ByAccident(it->outcome) ||
      AccidentsOfStart(attempts, *it) > kAccidentRepeats)
    return false;
  Task again = t;
  again.seed_chosen = true;  // the seed it had
  queue_.push_front(std::move(again));
  return true;
}

SweepRunner::Summary Sweep::Run() {
  if (!o_.shard_publish.empty()) baseline_ = ReadShardBaseline(db_path_);
  Prepare();
  const bool sharded = o_.shard_count > 0;
  if (sharded) {
    SelectWave();
    if (o_.wave_dry_run) {
      s_.wall_seconds = Since(t0_);
      s_.log_dir = log_dir_;
      return s_;
    }
  }
  counting_ = true;
  const int64_t run_id = writer_.BeginRun(
      study_id_, o_.workers, sharded ? std::optional(std::pair{o_.shard_index, o_.shard_count}) : std::nullopt);
  const InterruptScope interrupts;  // to the run's end: its record is written whatever comes
  Loop(sharded);
  if (s_.outcome == SweepRunner::Outcome::kFinished && g_interrupts > 0)
    s_.outcome = SweepRunner::Outcome::kInterrupted;
  s_.pending = static_cast<int>(queue_.size()) + aborted_ + pending_again_;
  // Failed: the cases whose first solve ended without a solution and that
  // no later start solved either. Solved now also counts the cases without
  // a solution when the run began that one of its later starts solved (a
  // crashed first start: "solved now 7" of 8, issue 33 item 12).
  int newly_solved = 0;
  for (const auto& [id, j] : jobs_) {
    const std::optional<SolutionRecord> sol = reader_.Solution(id);
    const bool solved = sol && sol->converged;
    newly_solved += solved && !j.had_solution;
    if (j.first.Ended()) s_.failed += !solved;
  }
  s_.solved_later = std::max(0, newly_solved - s_.solved);
  s_.solved += s_.solved_later;
  if (o_.log && o_.live_progress) *o_.log << "\r\033[K" << std::flush;
  Close(run_id, sharded);
  s_.wall_seconds = Since(t0_);
  s_.log_dir = log_dir_;
  return s_;
}

// Rounds of starts until the last one ends, or a Ctrl-C, or the store stops
// the run. Between rounds (the pool idle, nothing queued) the source may add
// cases; then polishing's next round.
void Sweep::Loop(bool sharded) {
  bool announced = false;
  for (;;) {
    if (g_interrupts >= 2) {
      AbortRunning();
      break;
    }
    if (g_interrupts == 1 && !announced) {
      announced = true;
      Log("interrupted: no new jobs; waiting for " + std::to_string(running_.size()) +
          " running (Ctrl-C again to abort them)");
    }
    const bool none_ready = Dispatch();
    if (sharded && running_.empty() && (queue_.empty() || none_ready)) break;  // the wave's end
    if (running_.empty() && (queue_.empty() || g_interrupts > 0 || stop_)) {
      if (g_interrupts > 0 || stop_ || sharded) break;
      if (AddFromSource() || NextRound()) continue;
      break;
    }
    PollRunning();
    Progress();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// Starts the first queued start that is ready, in plan order, while a
// worker is free. True when none is ready: everything waits on a first
// solve in flight (a shard: or on another shard's).
bool Sweep::Dispatch() {
  while (g_interrupts == 0 && !stop_ && static_cast<int>(running_.size()) < o_.workers) {
    auto it = queue_.begin();
    for (; it != queue_.end(); ++it)
      if (Ready(*it)) break;
    if (it == queue_.end()) return true;
    Task t = std::move(*it);
    queue_.erase(it);
    if (t.dropped) {  // the first solve waits for the guess start instead
      JobState& j = jobs_.at(t.job_id);
      j.first.PlannedDropped();
      --j.outstanding;
      AfterFirstSolve(j);
      continue;
    }
    Launch(std::move(t));
  }
  return false;
}

// Kills the starts that overran the timeout, and finishes those that ended.
void Sweep::PollRunning() {
  for (size_t i = 0; i < running_.size();) {
    Running& r = *running_[i];
    if (!r.timed_out && Since(r.started) > o_.job_timeout_s) {
      r.timed_out = true;
      r.process.Kill();
    }
    if (!r.process.Poll()) {
      ++i;
      continue;
    }
    std::unique_ptr<Running> done = std::move(running_[i]);
    running_.erase(running_.begin() + long(i));
    try {
      Finish(*done);
    } catch (const SqliteError& e) {
      // The run's own write failed: the attempt stays open and is closed
      // as interrupted by the next run, which makes that start again.
      if (!e.IsUnavailable()) throw;
      ++pending_again_;
      StopForStore(e.what());
    }
  }
}

// A second Ctrl-C: the running starts are killed and their jobs pending again.
void Sweep::AbortRunning() {
  for (auto& r : running_) {
    r->process.Kill();
    while (!r->process.Poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    writer_.EndAttempt(r->task.job_id, r->attempt, AttemptOutcome::kInterrupted,
                       "aborted by the user", std::nullopt, Since(r->started));
    writer_.SettleJob(r->task.job_id, false, "");
    ++aborted_;
  }
  running_.clear();
  s_.outcome = SweepRunner::Outcome::kAborted;
}

// The run's end: the polishing verdicts (a finished run), its run row, and
// every committed result into the .db file itself.
void Sweep::Close(int64_t run_id, bool sharded) {
  try {
    if (s_.outcome == SweepRunner::Outcome::kFinished && !sharded) Conclude();
    writer_.EndRun(run_id,
                   s_.outcome == SweepRunner::Outcome::kFinished ? "finished"
                   : s_.outcome == SweepRunner::Outcome::kAborted ? "aborted"
                                                                  : "interrupted",
                   s_.solved, s_.failed);
    // A copy of the .db file alone is then the whole database.
    if (!writer_.Checkpoint())
      Warn("a reader holds part of the results in " + db_path_ +
          "-wal (safe there; folded into the .db file by the next command that writes)");
  } catch (const SqliteError& e) {
    if (!e.IsUnavailable()) throw;
    s_.outcome = SweepRunner::Outcome::kStoreUnavailable;
    if (s_.stopped_because.empty()) s_.stopped_because = e.what();
    Warn(std::string("the run's end could not be recorded (") + e.what() +
        "); every committed result is safe in " + db_path_ + "-wal: keep it beside " + db_path_ +
        " (a copy of the .db alone lacks them) until a command that writes folds it in");
  }
  if (sharded && !o_.shard_publish.empty() && s_.outcome == SweepRunner::Outcome::kFinished)
    WriteShardDelta(db_path_, o_.shard_publish, baseline_);
}

}  // namespace sweep_run

bool SweepRunner::Options::IsValid(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (workers < 1 || workers > 256) return fail("workers: must be in [1, 256]");
  if (!(job_timeout_s > 0)) return fail("job_timeout_s: must be > 0");
  if (!(busy_timeout_s >= 0 && busy_timeout_s <= 3600))
    return fail("busy_timeout_s: must lie in [0, 3600] seconds");
  if (shard_count < 0 || shard_count > 100000) return fail("shard_count: must be in [0, 100000]");
  if (shard_count == 0 && (shard_index != 0 || wave_dry_run))
    return fail("shard_index: a shard (or a wave's dry run) needs shard_count");
  if (shard_count > 0 && !wave_dry_run && (shard_index < 1 || shard_index > shard_count))
    return fail("shard_index: must be in [1, shard_count]");
  if (!shard_publish.empty() && (shard_count == 0 || wave_dry_run))
    return fail("shard_publish: only a shard's run publishes");
  return true;
}

std::string SweepRunner::Summary::Report() const {
  std::ostringstream s;
  const std::string stopped =
      "stopped: the database could not be written (" + stopped_because + "); resume with the same command";
  const char* o = outcome == Outcome::kFinished      ? "finished"
                  : outcome == Outcome::kStoreUnavailable ? stopped.c_str()
                  : outcome == Outcome::kInterrupted ? "interrupted (resume with the same command)"
                                                     : "aborted (resume with the same command)";
  s << "Sweep " << o << "\n"
    << "  cases            " << cases << " (" << already_done << " solved before this run)\n"
    << "  solved now       " << solved << " (" << warm_converged << " warm, " << cold_converged
    << " cold" << (solved_later ? ", " + std::to_string(solved_later) + " by a later start" : "")
    << ") in " << attempts << " attempt(s)\n"
    << "  failed           " << failed << "\n"
    << "  rounds           " << rounds << " (" << polish_improved
    << " case(s) improved by polishing, the most by " << Fmt("%.3g", 100 * polish_largest_gain)
    << " %; " << fixed_point_cases << " at a neighbour fixed point)\n"
    << "  still pending    " << pending << "\n"
    << "  wall time        " << Fmt("%.1f", wall_seconds) << " s\n"
    << "  logs             " << log_dir << "\n";
  return s.str();
}

SweepRunner::Summary RunSweep(const SweepRunner::Options& options, CaseSource& source,
                              const std::string& db_path) {
  sweep_run::Sweep sweep(options, source, db_path);
  return sweep.Run();
}

SweepRunner::Summary RunSweep(const SweepRunner::Options& options, const StudyDefinition& study,
                              const std::string& db_path) {
  if (!study.searches.empty()) {
    DesignCaseSource source(study);
    return RunSweep(options, source, db_path);
  }
  StudyCaseSource source(study);
  return RunSweep(options, source, db_path);
}

}  // namespace cavopt
