#include <algorithm>
#include <stdexcept>

#include "sweep/polish_history.hpp"
#include "sweep/study_plan.hpp"
#include "sweep/sweep_run.hpp"

namespace cavopt::sweep_run {

void Sweep::Prepare() {
  log_dir_ = o_.log_dir.empty() ? db_path_ + ".logs" : o_.log_dir;
  std::filesystem::create_directories(log_dir_);
  binary_ = o_.worker_binary.empty() ? SelfExecutable() : o_.worker_binary;
  const int reset = writer_.ResetInterrupted();
  if (reset > 0) Log(std::to_string(reset) + " job(s) left running by an interrupted run: pending again");

  const std::vector<StudyCase> initial = source_.Initial();
  const std::vector<int64_t> job_ids = Register(initial);
  StudyPlanOptions po;
  po.retry_failed = o_.retry_failed;
  const StudyPlan plan = PlanCases(
      study_, initial, kinds_, [&](size_t i, const StudyCase&) { return job_ids[i]; },
      [&](int64_t id, const StudyCase&) { return std::optional(reader_.Job(id).status); }, po);
  s_.cases = plan.cases;
  s_.already_done = plan.already_done;
  if (o_.shard_count > 0) place_ = AssignShards(plan.jobs, o_.shard_count);
  std::map<std::string, std::vector<std::string>> extras;  // case hash -> its files' extra starts
  for (const StudyCase& c : initial) extras[c.spec.Hash()] = c.extra_starts;
  for (size_t i = 0; i < plan.cases_in_order.size(); ++i) {
    const PlanInput& in = plan.cases_in_order[i];
    AddJobState(in, plan.jobs[i].seed, extras[in.spec.Hash()]);
  }
  std::set<int64_t> todo = RestoreAdded();
  PlanNeighbours();
  {
    // Solutions of the same problems stored elsewhere (seeds_from, and other
    // meshes in this database), read before any start of this run.
    std::set<int64_t> run_jobs;
    for (const auto& [id, j] : jobs_) run_jobs.insert(id);
    std::vector<std::string> warnings;
    imports_ = std::make_unique<ImportedStarts>(study_.search.seeds_from, reader_, run_jobs,
                                                study_.seeding != SeedingMode::kCold, &warnings);
    for (const std::string& w : warnings) Warn(w);
  }

  // What this study's plan already ran (a resumed run): the round it was in,
  // and which starts of the first solves are done.
  std::map<int64_t, std::vector<AttemptRecord>> mine;
  for (const AttemptRecord& a : reader_.Attempts())
    if (a.study_id == study_id_ && a.round && jobs_.count(a.job_id)) {
      mine[a.job_id].push_back(a);
      round_ = std::max(round_, *a.round);
    }
  for (const PlanInput& t : plan.todo) todo.insert(t.job_id);
  for (int64_t id : order_) Begin(jobs_.at(id), todo.count(id) > 0, mine[id]);
  int queued = static_cast<int>(queue_.size());
  if (round_ > 1) {
    // Killed while polishing: the first solves are complete (a source adds
    // cases only before polishing starts); the round it was in is rebuilt
    // as it was planned, less the starts already made. Only a case new to
    // the study (its identity changed with the program, see Register) has
    // a first solve still to make: it is made first.
    std::deque<Task> first_solves;
    for (Task& t : queue_)
      if (t.round == 1 && mine[t.job_id].empty()) first_solves.push_back(std::move(t));
    queue_.clear();
    for (auto& [id, j] : jobs_) j.outstanding = 0;
    const int was = round_--;
    // Nothing left of it: it was complete, and the run goes on after it.
    if (!NextRound()) round_ = was;
    for (const Task& t : first_solves) ++jobs_.at(t.job_id).outstanding;
    queue_.insert(queue_.begin(), first_solves.begin(), first_solves.end());
    queued = static_cast<int>(queue_.size());
  }
  Log("study " + study_.name + ": " + std::to_string(s_.cases) + " cases, " +
      std::to_string(s_.already_done) + " already solved, " + std::to_string(queued) +
      " start(s) of round " + std::to_string(round_) + " to run on " +
      std::to_string(o_.workers) + " worker(s); logs in " + log_dir_);
}

// The study and each study it includes are registered with their cases;
// the jobs of the initial cases, in their order.
std::vector<int64_t> Sweep::Register(const std::vector<StudyCase>& initial) {
  auto add = [&](const StudyDefinition& st, const std::vector<StudyCase>& cases) {
    const int64_t study_id =
        writer_.AddStudy({st.name, st.description, st.file_path, st.file_text});
    std::vector<int64_t> ids;
    for (const StudyCase& c : cases) {
      ids.push_back(writer_.AddJob(c.spec));
      writer_.LinkJob(study_id, ids.back(), static_cast<int>(ids.size()) - 1);
    }
    // The same study file run by a program that gives some of its cases
    // another identity (a new default): the study is its cases now.
    if (const int n = writer_.UnlinkReplacedJobs(study_id, ids); n > 0)
      Log(std::to_string(n) + " case(s) of study " + st.name +
          " stored by an earlier run are other cases for this program (their identity changed):"
          " no longer the study's, kept in the database");
    return std::pair{study_id, ids};
  };
  const auto [study_id, job_ids] = add(study_, initial);
  study_id_ = study_id;
  initial_cases_ = static_cast<int>(initial.size());
  for (const StudyDefinition& inc : study_.included) add(inc, inc.DistinctCases());
  return job_ids;
}

// The cases a source added in earlier runs of the study, from the job table,
// with the seeds they were planned from then; those still to solve. A shard
// runs its study's initial cases only.
std::set<int64_t> Sweep::RestoreAdded() {
  std::set<int64_t> todo;
  if (o_.shard_count > 0) return todo;
  for (const AddedCase& a : StoredAddedCases(reader_, study_id_, initial_cases_)) {
    ++added_;
    const JobRecord rec = reader_.Job(a.job_id);
    if (jobs_.count(a.job_id)) continue;  // an initial case too
    AddJobState({a.job_id, rec.spec, IsCold(rec.spec)}, a.planned_seed, source_.ExtraStarts(rec.spec));
    ++s_.cases;
    s_.already_done += rec.status == JobStatus::kDone;
    StudyPlanOptions po;
    po.retry_failed = o_.retry_failed;
    if (FirstSolveToRun(rec.status, po)) todo.insert(a.job_id);
  }
  return todo;
}

// An added case starts from the program's guess where its study's do.
bool Sweep::IsCold(const CaseSpec& spec) const {
  return study_.seeding == SeedingMode::kCold || !kinds_.For(spec).SeedsFromNeighbours();
}

// A job of the run, in plan order, with its planned seed and extra starts.
void Sweep::AddJobState(const PlanInput& in, std::optional<int64_t> planned_seed,
                        const std::vector<std::string>& own_extra_starts) {
  const SearchPolicy& policy = study_.search;
  JobState j;
  j.input = in;
  j.planned_seed = planned_seed;
  std::vector<std::string> names;
  // The guess start of the default search: fixed meshes only (SearchPolicy::guess_start).
  if (policy.guess_start && in.spec.Text("mesh") != "adaptive")
    names.push_back(ToString(Start{StartKind::kGuess, {}}));
  for (const auto* list : {&policy.extra_starts, &own_extra_starts})
    for (const std::string& e : *list)
      if (std::find(names.begin(), names.end(), e) == names.end()) names.push_back(e);
  for (const std::string& e : names) {
    const std::optional<Start> start = StartFromString(e);
    if (!start) throw std::invalid_argument("extra start \"" + e + "\" is no start of a study");
    j.extra_starts.push_back(*start);
  }
  j.history.job_id = in.job_id;
  j.history.planned_seed = j.planned_seed;
  j.polishable = !in.cold && policy.polish_passes > 0 && source_.Polishes(in.spec);
  j.seeds_from_best = source_.SeedsFromBestStart(in.spec);
  j.starts_on_seed_mesh = source_.StartsOnSeedMesh(in.spec);
  writer_.SetPlannedSeed(in.job_id, j.planned_seed);
  kinds_.For(in.spec).OnQueued(in.job_id, in.spec);
  order_.push_back(in.job_id);
  jobs_.emplace(in.job_id, std::move(j));
}

// The polishing neighbours of every polishable case, in plan order, among
// the polishable cases and those a source adds unpolished (a search's
// evaluations): a search may have found a lower optimum between the
// study's cases than their own neighbours lead to (issue 36: J = 0.0093 at
// Q_max = 1335.9 MJ/m^2, where the grid polished among itself had 0.0105
// at 1340), and a neighbour's solution is a start like any other.
void Sweep::PlanNeighbours() {
  const SearchPolicy& policy = study_.search;
  std::vector<PlanInput> candidates;
  std::vector<bool> polished;
  for (int64_t id : order_) {
    const JobState& j = jobs_.at(id);
    if (!j.polishable && source_.Polishes(j.input.spec)) continue;
    candidates.push_back(j.input);
    polished.push_back(j.polishable);
  }
  const auto near =
      PolishNeighbours(candidates, policy.neighbour_reach, policy.max_neighbours, polished);
  neighbours_.clear();
  for (size_t i = 0; i < candidates.size(); ++i)
    if (polished[i]) neighbours_[candidates[i].job_id] = near[i];
}

// A job's first solve: ended before (solved or failed by another study's
// run, or an older cavopt), or its round-1 starts less those `made`.
void Sweep::Begin(JobState& j, bool todo, const std::vector<AttemptRecord>& made) {
  const int64_t id = j.input.job_id;
  const std::optional<SolutionRecord> at_start = reader_.Solution(id);
  j.had_solution = at_start && at_start->converged;
  if (!todo && made.empty()) {
    j.first.EndedBefore(writer_.SolutionVersion(id));
    if (j.first.Solved()) kinds_.For(j.input.spec).OnDone(id, j.input.spec);
    return;
  }
  const bool retry = o_.retry_failed && reader_.Job(id).status == JobStatus::kFailed;
  QueueRoundOne(j, made, retry);
}

// The source's next cases, once the first solves have drained and before
// polishing starts: registered as jobs of the study, planned in case-hash
// order from every solved case (PlanSeeds), and queued. False if it has none.
bool Sweep::AddFromSource() {
  if (round_ != 1) return false;
  std::vector<CaseSourceView::Case> cases;
  std::vector<PlanInput> solved;
  for (int64_t id : order_) {
    const JobState& j = jobs_.at(id);
    cases.push_back({id, j.input.spec, j.first.Solved()});
    if (j.first.Solved()) solved.push_back(j.input);
  }
  const CaseSourceView view(reader_, std::move(cases));
  std::map<std::string, PlanInput> fresh;  // by case hash: the plan's order
  for (const CaseSpec& spec : source_.More(view))
    if (!view.Has(spec)) fresh.emplace(spec.Hash(), PlanInput{0, spec, IsCold(spec)});
  source_.Record(writer_, study_id_);
  if (fresh.empty()) return false;
  std::vector<PlanInput> todo;
  for (auto& [hash, in] : fresh) {
    in.job_id = writer_.AddJob(in.spec);
    todo.push_back(in);
  }
  SeedPlanner::Options po;
  po.mode = SeedingMode::kNearest;  // cold cases are marked
  po.workers = study_.search.plan_width;
  // Those the source wants seeded from solved cases alone are planned one
  // by one after the others (CaseSource::SeedsFromSolvedOnly).
  std::vector<PlanInput> chained, alone;
  for (const PlanInput& in : todo) (source_.SeedsFromSolvedOnly(in.spec) ? alone : chained).push_back(in);
  std::vector<PlannedJob> plan = PlanSeeds(po, study_.base, chained, solved);
  for (const PlanInput& in : alone) {
    const std::vector<PlannedJob> one = PlanSeeds(po, study_.base, {in}, solved);
    plan.insert(plan.end(), one.begin(), one.end());
  }
  std::map<int64_t, const PlanInput*> by_id;
  for (const PlanInput& in : todo) by_id[in.job_id] = &in;
  for (PlannedJob& p : plan)
    if (const std::optional<int64_t> own = source_.PlannedSeed(by_id.at(p.job_id)->spec, view)) p.seed = own;
  for (const PlannedJob& p : plan) {
    // Linked in plan order, once its planned seed is stored: a resumed run
    // reads them back so (RestoreAdded); one killed before the link is
    // asked for again.
    AddJobState(*by_id.at(p.job_id), p.seed, source_.ExtraStarts(by_id.at(p.job_id)->spec));
    writer_.LinkJob(study_id_, p.job_id, initial_cases_ + added_++);
  }
  PlanNeighbours();
  StudyPlanOptions spo;
  spo.retry_failed = o_.retry_failed;
  std::string labels;
  for (const PlannedJob& p : plan) {
    JobState& j = jobs_.at(p.job_id);
    const JobStatus status = reader_.Job(p.job_id).status;
    s_.already_done += status == JobStatus::kDone;
    Begin(j, FirstSolveToRun(status, spo), {});
    labels += (labels.empty() ? "" : ", ") + j.input.spec.Label() +
              (p.seed ? " (from job " + std::to_string(*p.seed) + ")" : " (cold)");
  }
  s_.cases += static_cast<int>(plan.size());
  Log("added " + std::to_string(plan.size()) + " case(s): " + labels);
  return true;
}

// The first solve's starts: the planned one and the study's extra starts,
// less those this study's plan already made (their outcome is final).
void Sweep::QueueRoundOne(JobState& j, const std::vector<AttemptRecord>& attempts, bool retry) {
  const int64_t id = j.input.job_id;
  // The attempt that settled a start (none: it is to be made, or made
  // again after an accident: kAccidentRepeats).
  auto made = [&](const Start& start, const std::string& import = {}) -> const AttemptRecord* {
    const AttemptRecord* last = nullptr;
    int accidents = 0;
    for (const AttemptRecord& a : attempts)
      if (a.round == 1 && StartFromString(a.start) == start && a.seed_import == import &&
          IsFinal(a.outcome) && !(retry && !a.converged)) {
        if (RepeatedAfterAccident(a.outcome, &accidents)) continue;
        last = &a;
      }
    return last;
  };
  std::vector<Start> starts = {kPlanned};
  if (kinds_.For(j.input.spec).SeedsFromNeighbours() && !j.input.cold)
    for (const Start& e : j.extra_starts)
      if (e != kGuess || j.planned_seed) starts.push_back(e);  // a cold plan is the guess
  for (const Start& st : starts)
    if (st == kGuess) j.first.ExpectGuess();
  bool fallback = false;  // a warm planned start that failed before the kill: its cold one
  for (const Start& st : starts) {
    if (const AttemptRecord* a = made(st)) {
      if (st == kPlanned) fallback = EndPlanned(j, a->seed_job_id, SolutionOf(a->converged, a->attempt), a->reason);
      if (st == kGuess) j.first.GuessEnded(SolutionOf(a->converged, a->attempt));
      continue;
    }
    queue_.push_back({id, 1, st, std::nullopt, std::nullopt, st != kPlanned});
    ++j.outstanding;
  }
  if (fallback) {
    if (const AttemptRecord* a = made(kGuess)) {
      j.first.GuessEnded(SolutionOf(a->converged, a->attempt));
    } else {
      queue_.push_back({id, 1, kGuess, std::nullopt, std::nullopt, true});
      ++j.outstanding;
    }
  }
  // The imported starts: after the study's own, each once; not for a case
  // its study starts cold (the start study measures cold starts).
  if (kinds_.For(j.input.spec).SeedsFromNeighbours() && !j.input.cold) {
    for (const std::string& uid : imports_->For(j.input.spec, writer_)) {
      if (made(kImported, uid)) continue;
      Task t{id, 1, kImported, std::nullopt, std::nullopt, true};
      t.seed_import = uid;
      queue_.push_back(std::move(t));
      ++j.outstanding;
    }
  }
  AfterFirstSolve(j);
}

// Once the first solve has ended with a solution: the kind is told, and
// the run counts it if it ended now.
void Sweep::AfterFirstSolve(JobState& j) {
  if (!j.first.Settle()) return;
  kinds_.For(j.input.spec).OnDone(j.input.job_id, j.input.spec);
  if (!counting_) return;  // ended in an earlier run
  ++s_.solved;
  (j.first.Warm() ? s_.warm_converged : s_.cold_converged) += 1;
}

}  // namespace cavopt::sweep_run
