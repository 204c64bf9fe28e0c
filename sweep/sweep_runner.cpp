#include "sweep/sweep_runner.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <limits>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "results_schema/database_merge.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/writer_lock.hpp"
#include "sweep/job_kind.hpp"
#include "sweep/seed_planner.hpp"
#include "sweep/study_plan.hpp"
#include "sweep/study_shards.hpp"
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

// One start of one job (issue 13): round 1 is the planned start ("planned":
// warm from the planned seed, or cold where the plan starts the case cold)
// and the study's extra starts (guess variants); rounds 2... are polishing
// starts ("polish") from a neighbour's solution, named exactly (seed_attempt).
struct Task {
  int64_t job_id = 0;
  int round = 1;
  std::string start;
  std::optional<int64_t> seed;      // fixed, or for "planned" chosen when it is ready
  std::optional<int> seed_attempt;  // which of the seed's solutions
  bool seed_chosen = false;
  bool dropped = false;  // a planned start that need not run (Ready says why)
};

// A job's place in the plan and its first solve: the planned start, then,
// if it was warm and failed, the cold "guess" start. The first solve's
// solution seeds the job's dependants, whatever its other starts find.
struct JobState {
  PlanInput input;
  std::optional<int64_t> planned_seed;
  std::vector<std::string> extra_starts;  // the run's and its own study file's
  AttemptHistory history;
  bool polishable = false;     // neighbours' solutions may improve it
  bool primary_finished = false;      // the first solve has ended
  std::optional<int> primary_result;  // with this attempt's solution
  bool planned_done = false, planned_seeded = false;
  std::optional<int> planned_ok;      // the planned start converged
  bool has_guess = false, guess_finished = false;  // a cold "guess" start besides
  std::optional<int> guess_result;
  int outstanding = 0;         // its tasks queued or running
  bool touched = false;        // this run started a task of it
  std::string last_reason;
};

struct Running {
  Task task;
  WorkerProcess process;
  int attempt = 0;
  Clock::time_point started;
  bool timed_out = false;
  std::string out_file;
};

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

bool IsFinal(AttemptOutcome o) {
  return o != AttemptOutcome::kRunning && o != AttemptOutcome::kInterrupted;
}

// Every attempt of the run's database by (job, attempt), read once where
// polishing decides what is tried.
using AttemptIndex = std::map<std::pair<int64_t, int>, AttemptRecord>;
AttemptIndex IndexAttempts(const ResultsReader& reader) {
  AttemptIndex out;
  for (AttemptRecord& a : reader.Attempts()) out.emplace(std::make_pair(a.job_id, a.attempt), std::move(a));
  return out;
}

// Whether a case has started from a neighbour's solution `version`: from it,
// or from another of the neighbour's solutions with the same J to
// kSameOptimum. A solution replaced by one within Ipopt's tolerance of it
// (a later start that reconverged to the same optimum, a few ulps lower) is
// the same optimum, as case_optima counts them, and a start from it finds
// nothing new: on studies/thesis.toml 34 of 93 polishing starts (146
// worker-s) were such, and none of them lowered a J.
bool TriedFrom(const AttemptIndex& attempts, int64_t job_id, int64_t neighbour, int version) {
  constexpr double kSameOptimum = 1e-6;  // relative; 006_multistart.sql's distinct_optima
  auto cost = [&](int attempt) -> std::optional<double> {
    const auto it = attempts.find({neighbour, attempt});
    return it == attempts.end() ? std::nullopt : it->second.cost_J;
  };
  const std::optional<double> seed_j = cost(version);
  for (auto it = attempts.lower_bound({job_id, 0}); it != attempts.end() && it->first.first == job_id; ++it) {
    const AttemptRecord& a = it->second;
    if (!IsFinal(a.outcome) || a.seed_job_id != neighbour || !a.seed_attempt) continue;
    if (*a.seed_attempt == version) return true;
    const std::optional<double> other_j = cost(*a.seed_attempt);
    if (seed_j && other_j && std::abs(*other_j - *seed_j) <= kSameOptimum * std::abs(*seed_j))
      return true;
  }
  return false;
}

class Sweep {
 public:
  Sweep(const SweepRunner::Options& o, const StudyDefinition& study, const std::string& db_path)
      : o_(o), study_(study), db_path_(std::filesystem::absolute(db_path).string()),
        lock_(db_path_), writer_(db_path_, o.busy_timeout_s), reader_(db_path_, o.busy_timeout_s) {}

  SweepRunner::Summary Run();

 private:
  void Prepare();
  void SelectWave();
  int ShardOf(const Task& t, int index_in_round) const;
  void QueueRoundOne(JobState& j, const std::vector<AttemptRecord>& attempts, bool retry);
  bool NextRound();
  bool Ready(Task& t);
  void Start(Task t);
  void Finish(Running& r);
  void AfterFirstSolve(JobState& j);
  void Conclude();
  void Progress(bool force = false);
  void StopForStore(const std::string& why);
  void Log(const std::string& line);

  const SweepRunner::Options& o_;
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
  int round_ = 1;
  int pending_again_ = 0;  // tasks whose worker could not store its result
  std::vector<double> attempt_seconds_;
  SweepRunner::Summary s_;
  ShardBaseline baseline_;  // a shard: what its database held before the run
  Clock::time_point t0_ = Clock::now(), last_progress_{};
  int64_t study_id_ = 0;
  bool stop_ = false;  // the database could not be written: no new tasks
  bool counting_ = false;  // first solves that end now are this run's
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
  int done = 0;
  for (const auto& [id, j] : jobs_) done += j.primary_result.has_value();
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

void Sweep::Prepare() {
  log_dir_ = o_.log_dir.empty() ? db_path_ + ".logs" : o_.log_dir;
  std::filesystem::create_directories(log_dir_);
  binary_ = o_.worker_binary.empty() ? SelfExecutable() : o_.worker_binary;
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

  StudyPlanOptions po;
  po.retry_failed = o_.retry_failed;
  const StudyPlan plan = PlanStudy(
      study_, kinds_, [&](size_t i, const StudyCase&) { return job_ids[i]; },
      [&](int64_t id, const StudyCase&) { return std::optional(reader_.Job(id).status); }, po);
  s_.cases = plan.cases;
  s_.already_done = plan.already_done;
  if (o_.shard_count > 0) place_ = AssignShards(plan.jobs, o_.shard_count);
  const SearchPolicy& policy = study_.search;
  std::map<std::string, std::vector<std::string>> extras;  // case hash -> its files' extra starts
  for (const StudyCase& c : study_.DistinctCases()) extras[c.spec.Hash()] = c.extra_starts;
  std::vector<PlanInput> polishable;
  for (size_t i = 0; i < plan.cases_in_order.size(); ++i) {
    const PlanInput& in = plan.cases_in_order[i];
    JobState j;
    j.input = in;
    j.planned_seed = plan.jobs[i].seed;
    j.extra_starts = policy.extra_starts;
    for (const std::string& e : extras[in.spec.Hash()])
      if (std::find(j.extra_starts.begin(), j.extra_starts.end(), e) == j.extra_starts.end())
        j.extra_starts.push_back(e);
    j.history.job_id = in.job_id;
    j.history.planned_seed = j.planned_seed;
    j.polishable = !in.cold && policy.polish_passes > 0;
    if (j.polishable) polishable.push_back(in);
    writer_.SetPlannedSeed(in.job_id, j.planned_seed);
    kinds_.For(in.spec).OnQueued(in.job_id, in.spec);
    order_.push_back(in.job_id);
    jobs_.emplace(in.job_id, std::move(j));
  }
  const auto near = PolishNeighbours(polishable, policy.neighbour_reach, policy.max_neighbours);
  for (size_t i = 0; i < polishable.size(); ++i) neighbours_[polishable[i].job_id] = near[i];

  // What this study's plan already ran (a resumed run): the round it was in,
  // and which starts of the first solves are done.
  std::map<int64_t, std::vector<AttemptRecord>> mine;
  for (const AttemptRecord& a : reader_.Attempts())
    if (a.study_id == study_id_ && a.round && jobs_.count(a.job_id)) {
      mine[a.job_id].push_back(a);
      round_ = std::max(round_, *a.round);
    }
  std::set<int64_t> todo;
  for (const PlanInput& t : plan.todo) todo.insert(t.job_id);
  for (int64_t id : order_) {
    JobState& j = jobs_.at(id);
    const JobRecord rec = reader_.Job(id);
    const bool retry = o_.retry_failed && rec.status == JobStatus::kFailed;
    if (!todo.count(id) && !mine.count(id)) {
      // Solved (or failed) before, by another study's run or an older cavopt.
      j.primary_finished = j.planned_done = j.guess_finished = true;
      j.primary_result = writer_.SolutionVersion(id);
      if (j.primary_result) kinds_.For(j.input.spec).OnDone(id, j.input.spec);
      continue;
    }
    QueueRoundOne(j, mine[id], retry);
  }
  int queued = static_cast<int>(queue_.size());
  if (round_ > 1) {
    // Killed while polishing: the first solves are complete; the round it
    // was in is rebuilt as it was planned, less the starts already made.
    queue_.clear();
    for (auto& [id, j] : jobs_) j.outstanding = 0;
    const int was = round_--;
    // Nothing left of it: it was complete, and the run goes on after it.
    if (!NextRound()) round_ = was;
    queued = static_cast<int>(queue_.size());
  }
  Log("study " + study_.name + ": " + std::to_string(s_.cases) + " cases, " +
      std::to_string(s_.already_done) + " already solved, " + std::to_string(queued) +
      " start(s) of round " + std::to_string(round_) + " to run on " +
      std::to_string(o_.workers) + " worker(s); logs in " + log_dir_);
}

// The first solve's starts: the planned one and the study's extra starts,
// less those this study's plan already made (their outcome is final).
void Sweep::QueueRoundOne(JobState& j, const std::vector<AttemptRecord>& attempts, bool retry) {
  const int64_t id = j.input.job_id;
  auto made = [&](const std::string& start) -> const AttemptRecord* {
    const AttemptRecord* last = nullptr;
    for (const AttemptRecord& a : attempts)
      if (a.round == 1 && a.start == start && IsFinal(a.outcome) && !(retry && !a.converged))
        last = &a;
    return last;
  };
  std::vector<std::string> starts = {"planned"};
  if (kinds_.For(j.input.spec).SeedsFromNeighbours() && !j.input.cold)
    for (const std::string& e : j.extra_starts)
      if (e != "guess" || j.planned_seed) starts.push_back(e);  // a cold plan is the guess
  for (const std::string& st : starts) {
    if (st == "guess") j.has_guess = true;
    if (const AttemptRecord* a = made(st)) {
      if (st == "planned") {
        j.planned_done = true;
        j.planned_seeded = a->seed_job_id.has_value();
        if (a->converged) j.planned_ok = a->attempt;
        j.history.tried.insert(a->seed_job_id.value_or(0));
      } else if (st == "guess") {
        j.guess_finished = true;
        if (a->converged) j.guess_result = a->attempt;
      }
      continue;
    }
    queue_.push_back({id, 1, st, std::nullopt, std::nullopt, st != "planned"});
    ++j.outstanding;
  }
  // A warm planned start that failed before the kill: its cold fallback.
  if (j.planned_done && j.planned_seeded && !j.planned_ok && !j.has_guess) {
    j.has_guess = true;
    if (const AttemptRecord* a = made("guess")) {
      j.guess_finished = true;
      if (a->converged) j.guess_result = a->attempt;
    } else {
      queue_.push_back({id, 1, "guess", std::nullopt, std::nullopt, true});
      ++j.outstanding;
    }
  }
  AfterFirstSolve(j);
}

// Whether the first solve has ended: the planned start converged, or it
// failed (cold: no solution), or it failed warm and the cold start ended.
void Sweep::AfterFirstSolve(JobState& j) {
  if (j.primary_finished || !j.planned_done) return;
  if (j.planned_ok) {
    j.primary_finished = true;
    j.primary_result = j.planned_ok;
  } else if (!j.planned_seeded) {
    j.primary_finished = true;
  } else if (j.guess_finished) {
    j.primary_finished = true;
    j.primary_result = j.guess_result;
  }
  if (!j.primary_finished || !j.primary_result) return;
  kinds_.For(j.input.spec).OnDone(j.input.job_id, j.input.spec);
  if (!counting_) return;  // ended in an earlier run
  ++s_.solved;
  (j.primary_result == j.planned_ok && j.planned_seeded ? s_.warm_converged : s_.cold_converged) += 1;
}

// Polishing: the next round's starts, from each neighbour's solution as it
// was at the end of this round, where the case has not started from that
// solution before. False when there is none (a fixed point) or the passes
// are spent.
bool Sweep::NextRound() {
  if (round_ >= 1 + study_.search.polish_passes) return false;
  const int as_of = round_;
  std::map<int64_t, std::optional<int>> version;
  for (int64_t id : order_) version[id] = writer_.SolutionVersion(id, as_of);
  const AttemptIndex attempts = IndexAttempts(reader_);
  std::vector<Task> tasks;
  for (int64_t id : order_) {
    if (!jobs_.at(id).polishable) continue;
    for (int64_t n : neighbours_[id]) {
      const std::optional<int> v = version[n];
      if (!v || TriedFrom(attempts, id, n, *v)) continue;
      tasks.push_back({id, as_of + 1, "polish", n, *v, true});
    }
  }
  if (tasks.empty()) return false;
  round_ = as_of + 1;
  for (Task& t : tasks) {
    ++jobs_.at(t.job_id).outstanding;
    queue_.push_back(std::move(t));
  }
  Log("round " + std::to_string(round_) + " (polishing): " + std::to_string(tasks.size()) +
      " start(s) from neighbours' solutions");
  return true;
}

// A sharded run: round 1's starts belong to their case's shard (chains stay
// in one shard), a polishing round's are dealt out in turn.
int Sweep::ShardOf(const Task& t, int index_in_round) const {
  if (t.round == 1) return place_.at(t.job_id).shard;
  return index_in_round % o_.shard_count + 1;
}

// A sharded run (sweep/study_shards.hpp): the next wave's starts, and of
// them this shard's. A round whose starts are all made gives way to the next.
void Sweep::SelectWave() {
  if (queue_.empty()) NextRound();
  s_.wave_starts.assign(size_t(o_.shard_count), 0);
  s_.starts_left = static_cast<int>(queue_.size());
  // The wave of the first solves: the earliest of those still to end.
  int wave = std::numeric_limits<int>::max();
  for (const auto& [id, j] : jobs_)
    if (!j.primary_finished && place_.count(id)) wave = std::min(wave, place_.at(id).wave);
  std::deque<Task> mine;
  int index = 0;
  for (Task& t : queue_) {
    const int shard = ShardOf(t, index++);
    const bool now = t.round > 1 || place_.at(t.job_id).wave <= wave;
    if (now && Ready(t) && !t.dropped) ++s_.wave_starts[size_t(shard - 1)];
    if (now && shard == o_.shard_index) {
      mine.push_back(std::move(t));
    } else {
      --jobs_.at(t.job_id).outstanding;
    }
  }
  queue_ = std::move(mine);
  if (o_.wave_dry_run) return;
  Log("shard " + std::to_string(o_.shard_index) + "/" + std::to_string(o_.shard_count) + ": " +
      std::to_string(s_.wave_starts[size_t(o_.shard_index - 1)]) + " start(s) ready in round " +
      std::to_string(round_) + ", " + std::to_string(queue_.size()) + " of its own in all");
}

bool Sweep::Ready(Task& t) {
  if (t.seed_chosen) return true;
  JobState& j = jobs_.at(t.job_id);
  SeedContext context;
  context.is_done = [&](int64_t id) {
    const auto it = jobs_.find(id);
    return it != jobs_.end() && it->second.primary_finished && it->second.primary_result;
  };
  context.is_failed = [&](int64_t id) {
    const auto it = jobs_.find(id);
    return it == jobs_.end() || (it->second.primary_finished && !it->second.primary_result);
  };
  std::optional<int64_t> seed;
  if (!kinds_.For(j.input.spec).ChooseSeed(j.input.spec, j.history, context, &seed)) return false;
  t.seed = seed;
  t.seed_chosen = true;
  // The planned seed failed, and the job has its cold guess start anyway:
  // the first solve is that start (the same solve need not run twice).
  if (!seed && j.planned_seed && j.has_guess) t.dropped = true;
  // The solution the seed's first solve found (a plan of a guided mission).
  if (seed && jobs_.count(*seed)) t.seed_attempt = jobs_.at(*seed).primary_result;
  return true;
}

void Sweep::Start(Task t) {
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
  as.start = t.start;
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
                                   Fmt("%.17g", o_.busy_timeout_s)};
  if (t.seed) {
    argv.push_back("--seed-job");
    argv.push_back(std::to_string(*t.seed));
    if (study_.search.seed_perturbation > 0) {
      argv.push_back("--seed-perturbation");
      argv.push_back(Fmt("%.17g", study_.search.seed_perturbation));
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
  --j.outstanding;

  if (t.round == 1 && t.start == "planned") {
    j.history.tried.insert(t.seed.value_or(0));
    j.planned_done = true;
    j.planned_seeded = t.seed.has_value();
    if (converged) j.planned_ok = r.attempt;
    if (!converged && t.seed && !j.has_guess) {  // the cold start after a failed warm one
      j.has_guess = true;
      ++j.outstanding;
      queue_.push_front({t.job_id, 1, "guess", std::nullopt, std::nullopt, true});
    }
  } else if (t.round == 1 && t.start == "guess") {
    j.guess_finished = true;
    if (converged) j.guess_result = r.attempt;
  }
  AfterFirstSolve(j);
  if (j.outstanding == 0) writer_.SettleJob(t.job_id, j.primary_finished, j.last_reason);

  std::ostringstream line;
  line << "job " << t.job_id << " [" << j.input.spec.Label() << "] round " << t.round << " "
       << t.start << ": ";
  if (converged && closed->kept) {
    line << kinds_.For(j.input.spec).DoneLine(reader_, t.job_id, wall, t.seed);
  } else if (converged) {
    line << "converged J=" << Fmt("%.6g", closed->cost_J.value_or(0.0)) << " " << Fmt("%.2f", wall)
         << " s " << (t.seed ? "warm from job " + std::to_string(*t.seed) : std::string("cold"))
         << ", not kept: the solution's J is as low or lower";
  } else {
    line << ToString(outcome) << " (" << reason << ") " << Fmt("%.2f", wall) << " s, attempt "
         << r.attempt << (t.seed ? " warm from job " + std::to_string(*t.seed) : std::string(" cold"));
  }
  Log(line.str());
}

// After the last round: each case's polishing verdict, the run's figures.
void Sweep::Conclude() {
  int fixed = 0, improved = 0;
  double largest = 0.0;
  std::map<int64_t, std::optional<int>> version;  // each job's final solution
  for (int64_t id : order_) version[id] = writer_.SolutionVersion(id);
  const AttemptIndex attempts = IndexAttempts(reader_);
  for (int64_t id : order_) {
    const JobState& j = jobs_.at(id);
    if (!j.polishable) {
      writer_.SetOptimumCheck(id, "not_polished");
      continue;
    }
    bool at_fixed_point = true;
    for (int64_t n : neighbours_[id])
      if (const auto v = version.at(n); v && !TriedFrom(attempts, id, n, *v)) at_fixed_point = false;
    writer_.SetOptimumCheck(id, at_fixed_point ? "fixed_point" : "pass_limit");
    fixed += at_fixed_point;
    // What polishing bought: the best J of the first solves against the final one.
    Statement q = reader_.db().Prepare(
        "SELECT (SELECT min(cost_J) FROM attempt WHERE job_id = ? AND converged = 1 AND"
        "        coalesce(round, 0) <= 1), (SELECT cost_J FROM solution WHERE job_id = ? AND converged = 1)");
    q.Bind(1, id).Bind(2, id);
    if (q.Step() && !q.IsNull(0) && !q.IsNull(1) && q.Double(1) < q.Double(0) * (1 - 1e-9)) {
      ++improved;
      largest = std::max(largest, 1.0 - q.Double(1) / q.Double(0));
    }
  }
  s_.rounds = round_;
  s_.fixed_point_cases = fixed;
  s_.polish_improved = improved;
  s_.polish_largest_gain = largest;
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
  InterruptScope interrupts;
  bool announced = false;
  int aborted = 0;  // running starts a second Ctrl-C sent back to pending
  for (;;) {
    if (g_interrupts >= 2) {
      for (auto& r : running_) {
        r->process.Kill();
        while (!r->process.Poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        writer_.EndAttempt(r->task.job_id, r->attempt, AttemptOutcome::kInterrupted,
                           "aborted by the user", std::nullopt, Since(r->started));
        writer_.SettleJob(r->task.job_id, false, "");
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
    // Dispatch: the first queued start that is ready, in plan order.
    bool none_ready = false;
    while (g_interrupts == 0 && !stop_ && static_cast<int>(running_.size()) < o_.workers) {
      auto it = queue_.begin();
      for (; it != queue_.end(); ++it)
        if (Ready(*it)) break;
      if (it == queue_.end()) {  // everything waits on a first solve in flight
        none_ready = true;       // (a shard: or on another shard's)
        break;
      }
      Task t = std::move(*it);
      queue_.erase(it);
      if (t.dropped) {  // the first solve waits for the guess start instead
        JobState& j = jobs_.at(t.job_id);
        j.planned_done = j.planned_seeded = true;
        --j.outstanding;
        AfterFirstSolve(j);
        continue;
      }
      Start(std::move(t));
    }
    if (sharded && running_.empty() && (queue_.empty() || none_ready)) break;  // the wave's end
    if (running_.empty() && (queue_.empty() || g_interrupts > 0 || stop_)) {
      if (g_interrupts > 0 || stop_ || sharded || !NextRound()) break;
      continue;
    }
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
          // as interrupted by the next run, which makes that start again.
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
  // Failed: the cases whose first solve ended without a solution and that
  // no later start solved either.
  for (const auto& [id, j] : jobs_) {
    if (!j.primary_finished) continue;
    const std::optional<SolutionRecord> sol = reader_.Solution(id);
    s_.failed += !(sol && sol->converged);
  }
  if (o_.log && o_.live_progress) *o_.log << "\r\033[K" << std::flush;
  try {
    if (s_.outcome == SweepRunner::Outcome::kFinished && !sharded) Conclude();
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
  if (sharded && !o_.shard_publish.empty() && s_.outcome == SweepRunner::Outcome::kFinished)
    WriteShardDelta(db_path_, o_.shard_publish, baseline_);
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
    << " cold) in " << attempts << " attempt(s)\n"
    << "  failed           " << failed << "\n"
    << "  rounds           " << rounds << " (" << polish_improved
    << " case(s) improved by polishing, the most by " << Fmt("%.3g", 100 * polish_largest_gain)
    << " %; " << fixed_point_cases << " at a neighbour fixed point)\n"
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
