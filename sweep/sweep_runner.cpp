#include "sweep/sweep_runner.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/writer_lock.hpp"
#include "sweep/job_kind.hpp"
#include "sweep/seed_planner.hpp"
#include "sweep/study_plan.hpp"
#include "sweep/worker_job.hpp"
#include "sweep/worker_process.hpp"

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

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string SelfExe() {
  return std::filesystem::read_symlink("/proc/self/exe").string();
}

struct Pending {
  int64_t job_id = 0;
  CaseSpec spec;
  AttemptHistory history;
  bool cold = false;  // no neighbour seeds (the study's seeding, or the job's kind)
  bool force_cold = false;
  bool tried_cold = false;
  int warm_tries = 0;
};

struct Running {
  Pending job;
  WorkerProcess process;
  int attempt = 0;
  std::optional<int64_t> seed;
  Clock::time_point started;
  bool timed_out = false;
  std::string out_file;
};

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

class Sweep {
 public:
  Sweep(const SweepRunner::Options& o, const StudyDefinition& study, const std::string& db_path)
      : o_(o), study_(study), db_path_(std::filesystem::absolute(db_path).string()),
        lock_(db_path_), writer_(db_path_, o.busy_timeout_s), reader_(db_path_, o.busy_timeout_s) {}

  SweepRunner::Summary Run();

 private:
  void Prepare();
  bool Ready(Pending& p, std::optional<int64_t>* seed);
  void Start(Pending p, std::optional<int64_t> seed);
  void Finish(Running& r);
  void Retry(Pending p, AttemptOutcome outcome, const std::string& reason);
  std::optional<int64_t> NextNeighbour(const Pending& p) const;
  void Progress(bool force = false);
  void StopForStore(const std::string& why);
  void Log(const std::string& line);
  void AddSolved(int64_t job_id, const CaseSpec& spec);

  const SweepRunner::Options& o_;
  const StudyDefinition& study_;
  std::string db_path_;
  WriterLock lock_;  // held for the whole run, its connections' lifetime included
  ResultsWriter writer_;
  ResultsReader reader_;
  std::string log_dir_, binary_;
  std::unique_ptr<CaseDistance> distance_;
  std::deque<Pending> queue_;
  std::vector<std::unique_ptr<Running>> running_;
  JobKinds kinds_;
  std::vector<PlanInput> solved_;  // done jobs: seeds for anyone
  std::set<int64_t> done_, failed_;
  int pending_again_ = 0;  // jobs whose worker could not store its result
  std::vector<double> attempt_seconds_;
  SweepRunner::Summary s_;
  Clock::time_point t0_ = Clock::now(), last_progress_{};
  int total_ = 0;
  int64_t study_id_ = 0;
  bool stop_ = false;  // the database could not be written: no new jobs
};

void Sweep::Log(const std::string& line) {
  if (!o_.log) return;
  if (o_.live_progress) *o_.log << "\r\033[K";
  *o_.log << line << "\n";
  Progress(true);
}

void Sweep::StopForStore(const std::string& why) {
  if (!stop_) Log("the database could not be written (" + why + "): no new jobs; resume with the same command");
  stop_ = true;
  s_.outcome = SweepRunner::Outcome::kStoreUnavailable;
  s_.stopped_because = why;
}

void Sweep::Progress(bool force) {
  if (!o_.log || !o_.live_progress) return;
  if (!force && Since(last_progress_) < 0.5) return;
  last_progress_ = Clock::now();
  std::ostringstream s;
  s << "\r\033[K[" << s_.solved + s_.already_done << " done, " << s_.failed << " failed / "
    << total_ << "]";
  for (const auto& r : running_)
    s << " job " << r->job.job_id << " (" << Fmt("%.0f", Since(r->started)) << " s)";
  const size_t left = queue_.size() + running_.size();
  if (!attempt_seconds_.empty() && left > 0) {
    double mean = 0;
    for (double x : attempt_seconds_) mean += x;
    mean /= double(attempt_seconds_.size());
    s << " ETA " << Fmt("%.0f", mean * double(left) / o_.workers) << " s";
  }
  *o_.log << s.str() << std::flush;
}

void Sweep::Prepare() {
  log_dir_ = o_.log_dir.empty() ? db_path_ + ".logs" : o_.log_dir;
  std::filesystem::create_directories(log_dir_);
  binary_ = o_.worker_binary.empty() ? SelfExe() : o_.worker_binary;
  const int reset = writer_.ResetInterrupted();
  if (reset > 0) Log(std::to_string(reset) + " job(s) left running by an interrupted run: pending again");

  // The study and each study it includes are registered with their cases.
  auto add = [&](const StudyDefinition& st) {
    const int64_t study_id =
        writer_.AddStudy({st.name, st.description, st.file_path, st.file_text});
    std::vector<int64_t> ids;
    for (const StudyCase& c : st.DistinctCases()) {
      ids.push_back(writer_.AddJob(c.spec));
      writer_.LinkJob(study_id, ids.back(), static_cast<int>(ids.size()) - 1);
    }
    return std::pair{study_id, ids};
  };
  const auto [study_id, job_ids] = add(study_);
  study_id_ = study_id;
  for (const StudyDefinition& inc : study_.included) add(inc);
  JobSelector sel;
  sel.where = std::string("status = '") + ToString(JobStatus::kDone) + "'";
  for (const JobRecord& j : reader_.Jobs(sel)) AddSolved(j.job_id, j.spec);
  const std::vector<StudyCase> cases = study_.DistinctCases();
  std::vector<CaseSpec> specs = {study_.base};
  for (const auto& c : cases) specs.push_back(c.spec);
  for (const auto& j : solved_) specs.push_back(j.spec);
  distance_ = std::make_unique<CaseDistance>(specs);

  StudyPlanOptions po;
  po.workers = o_.workers;
  po.retry_failed = o_.retry_failed;
  const StudyPlan plan = PlanStudy(
      study_, kinds_, [&](size_t i, const StudyCase&) { return job_ids[i]; },
      [&](int64_t id, const StudyCase&) { return std::optional(reader_.Job(id).status); },
      solved_, po);
  s_.cases = total_ = plan.cases;
  s_.already_done = plan.already_done;
  s_.failed = plan.already_failed;
  std::map<int64_t, const PlanInput*> by_id;
  for (const auto& t : plan.todo) by_id[t.job_id] = &t;
  for (const PlannedJob& pj : plan.jobs) {
    writer_.SetPlannedSeed(pj.job_id, pj.seed);
    Pending p;
    p.job_id = pj.job_id;
    p.spec = by_id[pj.job_id]->spec;
    p.cold = by_id[pj.job_id]->cold;
    p.history.job_id = pj.job_id;
    p.history.planned_seed = pj.seed;
    kinds_.For(p.spec).OnQueued(p.job_id, p.spec);
    queue_.push_back(std::move(p));
  }
  Log("study " + study_.name + ": " + std::to_string(total_) + " cases, " +
      std::to_string(s_.already_done) + " already solved, " + std::to_string(queue_.size()) +
      " to run on " + std::to_string(o_.workers) + " worker(s); logs in " + log_dir_);
}

std::optional<int64_t> Sweep::NextNeighbour(const Pending& p) const {
  for (int64_t id : NearestFirst(*distance_, p.spec, solved_))
    if (!p.history.tried.count(id) && id != p.job_id) return id;
  return std::nullopt;
}

void Sweep::AddSolved(int64_t job_id, const CaseSpec& spec) {
  solved_.push_back({job_id, spec});
  done_.insert(job_id);
  kinds_.For(spec).OnDone(job_id, spec);
}

bool Sweep::Ready(Pending& p, std::optional<int64_t>* seed) {
  *seed = std::nullopt;
  if (p.force_cold) return true;
  SeedContext context;
  context.is_done = [&](int64_t id) { return done_.count(id) > 0; };
  context.is_failed = [&](int64_t id) { return failed_.count(id) > 0; };
  context.next_neighbour = [&] { return NextNeighbour(p); };
  return kinds_.For(p.spec).ChooseSeed(p.spec, p.history, context, seed);
}

void Sweep::Start(Pending p, std::optional<int64_t> seed) {
  const int next_attempt = reader_.Job(p.job_id).attempts + 1;
  const std::string stem =
      "job-" + std::to_string(p.job_id) + "-attempt-" + std::to_string(next_attempt);
  const std::filesystem::path dir(log_dir_);
  const std::string ipopt_log = (dir / (stem + ".ipopt.log")).string();
  const std::string out_file = (dir / (stem + ".out")).string();
  const std::string rel =
      std::filesystem::relative(ipopt_log, std::filesystem::path(db_path_).parent_path()).string();
  int attempt = 0;
  try {
    attempt = writer_.BeginAttempt(p.job_id, seed, rel);
  } catch (const SqliteError& e) {
    if (!e.IsUnavailable()) throw;
    StopForStore(e.what());  // nothing was written: the job waits for the next run
    queue_.push_front(std::move(p));
    return;
  }
  std::vector<std::string> argv = {binary_, "worker", "--db", db_path_, "--job",
                                   std::to_string(p.job_id), "--attempt", std::to_string(attempt),
                                   "--ipopt-log", ipopt_log, "--busy-timeout",
                                   Fmt("%.17g", o_.busy_timeout_s)};
  if (seed) {
    argv.push_back("--seed-job");
    argv.push_back(std::to_string(*seed));
  }
  WorkerProcess proc(argv, out_file);
  ++s_.attempts;
  running_.push_back(std::make_unique<Running>(
      Running{std::move(p), std::move(proc), attempt, seed, Clock::now(), false, out_file}));
}

void Sweep::Retry(Pending p, AttemptOutcome outcome, const std::string& reason) {
  std::optional<int64_t> next;
  if (p.warm_tries < o_.max_warm_attempts && !p.cold)
    next = NextNeighbour(p);
  p.history.retry_seed = std::nullopt;
  p.force_cold = false;
  if (next) {
    p.history.retry_seed = next;
  } else if (!p.tried_cold) {
    p.force_cold = true;
  } else {
    // Out of options: the job stays failed, with the last reason.
    // A solve that ran stored its own failure; the others are recorded here.
    if (outcome != AttemptOutcome::kNotConverged) writer_.RecordFailure(p.job_id, reason);
    failed_.insert(p.job_id);
    ++s_.failed;
    return;
  }
  queue_.push_front(std::move(p));
}

void Sweep::Finish(Running& r) {
  const double wall = Since(r.started);
  AttemptOutcome outcome;
  std::string reason;
  const JobRecord stored = reader_.Job(r.job.job_id);
  // A worker that could not store its result (busy past the timeout, disk
  // full): not a try of the job's; it waits for the next run, and so do the rest.
  if (stored.status != JobStatus::kDone && !r.timed_out && r.process.Exited() &&
      r.process.ExitCode() == kWorkerStoreUnavailable) {
    const std::string last = LastLineOf(r.out_file);
    reason = last.empty() ? "the worker could not write the database (its message could not be saved)"
                          : last;
    writer_.EndAttempt(r.job.job_id, r.attempt, AttemptOutcome::kInterrupted, reason,
                       std::nullopt, wall);
    writer_.MarkPending(r.job.job_id);
    Log("job " + std::to_string(r.job.job_id) + " [" + r.job.spec.Label() + "] not stored: " + reason);
    ++pending_again_;
    StopForStore(reason);
    return;
  }
  // What the database says wins: a worker killed (timeout) just after it
  // committed a converged result has still solved its job. A worker that
  // stored a result closed its attempt in the same transaction; the run
  // closes only the attempts of workers that stored nothing.
  if (stored.status == JobStatus::kDone) {
    outcome = AttemptOutcome::kConverged;
  } else if (r.timed_out) {
    outcome = AttemptOutcome::kTimeout;
    reason = "timeout: killed after " + Fmt("%.0f", o_.job_timeout_s) + " s";
  } else if (r.process.Exited() && r.process.ExitCode() == kWorkerNotConverged) {
    outcome = AttemptOutcome::kNotConverged;
    // The worker stored why (a solve's status, or a guided flight's failure).
    reason = stored.failure_reason.value_or("not converged");
  } else {
    outcome = AttemptOutcome::kCrashed;
    const std::string last = LastLineOf(r.out_file);
    reason = "worker " + r.process.Describe() + (last.empty() ? "" : ": " + last);
  }
  if (outcome == AttemptOutcome::kTimeout || outcome == AttemptOutcome::kCrashed)
    writer_.EndAttempt(r.job.job_id, r.attempt, outcome, reason, std::nullopt, wall);
  attempt_seconds_.push_back(wall);

  std::ostringstream line;
  line << "job " << r.job.job_id << " [" << r.job.spec.Label() << "] ";
  if (outcome == AttemptOutcome::kConverged) {
    ++s_.solved;
    (r.seed ? s_.warm_converged : s_.cold_converged) += 1;
    AddSolved(r.job.job_id, r.job.spec);
    line << kinds_.For(r.job.spec).DoneLine(reader_, r.job.job_id, wall, r.seed);
    Log(line.str());
    return;
  }
  line << ToString(outcome) << " (" << reason << ") " << Fmt("%.2f", wall) << " s, attempt "
       << r.attempt
       << (r.seed ? " warm from job " + std::to_string(*r.seed) : std::string(" cold"));
  Log(line.str());
  Pending p = std::move(r.job);
  if (r.seed) {
    p.history.tried.insert(*r.seed);
    ++p.warm_tries;
  } else {
    p.tried_cold = true;
  }
  Retry(std::move(p), outcome, reason);
}

SweepRunner::Summary Sweep::Run() {
  Prepare();
  const int64_t run_id = writer_.BeginRun(study_id_, o_.workers);
  InterruptScope interrupts;
  bool announced = false;
  int aborted = 0;  // running jobs a second Ctrl-C sent back to pending
  for (;;) {
    if (g_interrupts >= 2) {
      for (auto& r : running_) {
        r->process.Kill();
        while (!r->process.Poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        writer_.EndAttempt(r->job.job_id, r->attempt, AttemptOutcome::kInterrupted,
                           "aborted by the user", std::nullopt, Since(r->started));
        writer_.MarkPending(r->job.job_id);
        ++aborted;
      }
      running_.clear();
      s_.outcome = SweepRunner::Outcome::kAborted;
      break;
    }
    if (g_interrupts == 1 && !announced) {
      announced = true;
      Log("interrupted: no new jobs; waiting for " + std::to_string(running_.size()) +
          " running (Ctrl-C again to abort them)");
    }
    // Dispatch: the first queued job whose seed is ready, in plan order.
    while (g_interrupts == 0 && !stop_ && static_cast<int>(running_.size()) < o_.workers) {
      auto it = queue_.begin();
      std::optional<int64_t> seed;
      for (; it != queue_.end(); ++it)
        if (Ready(*it, &seed)) break;
      if (it == queue_.end()) {
        // Everything waits on a seed in flight, or (a seed's own seed failed
        // and nothing is running) on nothing: start the first cold.
        if (!running_.empty() || queue_.empty()) break;
        it = queue_.begin();
        seed = std::nullopt;
      }
      Pending p = std::move(*it);
      queue_.erase(it);
      Start(std::move(p), seed);
    }
    if (running_.empty() && (queue_.empty() || g_interrupts > 0 || stop_)) break;
    for (size_t i = 0; i < running_.size();) {
      Running& r = *running_[i];
      if (!r.timed_out && Since(r.started) > o_.job_timeout_s) {
        r.timed_out = true;
        r.process.Kill();
      }
      if (r.process.Poll()) {
        std::unique_ptr<Running> done = std::move(running_[i]);
        running_.erase(running_.begin() + long(i));
        try {
          Finish(*done);
        } catch (const SqliteError& e) {
          // The run's own write failed: the attempt stays open and is closed
          // as interrupted by the next run, which solves the job again.
          if (!e.IsUnavailable()) throw;
          ++pending_again_;
          StopForStore(e.what());
        }
      } else {
        ++i;
      }
    }
    Progress();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (s_.outcome == SweepRunner::Outcome::kFinished && g_interrupts > 0)
    s_.outcome = SweepRunner::Outcome::kInterrupted;
  s_.pending = static_cast<int>(queue_.size()) + aborted + pending_again_;
  if (o_.log && o_.live_progress) *o_.log << "\r\033[K" << std::flush;
  try {
    writer_.EndRun(run_id,
                   s_.outcome == SweepRunner::Outcome::kFinished ? "finished"
                   : s_.outcome == SweepRunner::Outcome::kAborted ? "aborted"
                                                                  : "interrupted",
                   s_.solved, s_.failed);
    // Every committed result into the .db file itself: a copy of it alone
    // is the whole database.
    if (!writer_.Checkpoint())
      Log("a reader holds part of the results in " + db_path_ +
          "-wal (safe there; folded into the .db file by the next command that writes)");
  } catch (const SqliteError& e) {
    if (!e.IsUnavailable()) throw;
    s_.outcome = SweepRunner::Outcome::kStoreUnavailable;
    if (s_.stopped_because.empty()) s_.stopped_because = e.what();
    Log(std::string("the run's end could not be recorded (") + e.what() +
        "); every committed result is safe in " + db_path_ + "-wal: keep it beside " + db_path_ +
        " (a copy of the .db alone lacks them) until a command that writes folds it in");
  }
  s_.wall_seconds = Since(t0_);
  s_.log_dir = log_dir_;
  return s_;
}

}  // namespace

bool SweepRunner::Options::IsValid(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (workers < 1 || workers > 256) return fail("workers: must be in [1, 256]");
  if (!(job_timeout_s > 0)) return fail("job_timeout_s: must be > 0");
  if (max_warm_attempts < 0) return fail("max_warm_attempts: must be >= 0");
  if (!(busy_timeout_s >= 0 && busy_timeout_s <= 3600))
    return fail("busy_timeout_s: must lie in [0, 3600] seconds");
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
    << " cold) in " << attempts << " attempt(s)\n"
    << "  failed           " << failed << "\n"
    << "  still pending    " << pending << "\n"
    << "  wall time        " << Fmt("%.1f", wall_seconds) << " s\n"
    << "  logs             " << log_dir << "\n";
  return s.str();
}

SweepRunner::Summary RunSweep(const SweepRunner::Options& options, const StudyDefinition& study,
                              const std::string& db_path) {
  Sweep sweep(options, study, db_path);
  return sweep.Run();
}

}  // namespace cavopt
