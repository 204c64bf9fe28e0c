#include "sweep/design_case_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "case/case_bounds.hpp"
#include "core/case_solver.hpp"
#include "results_schema/results_writer.hpp"

namespace cavopt {

namespace {

using design::Evaluation;

// The stored outputs of a converged solution, by SearchOutputs' names.
std::map<std::string, double> OutputsOf(const SolutionRecord& s) {
  const SolutionMetrics& m = s.metrics;
  std::map<std::string, double> o = {
      {"J", m.cost_J},
      {"tf_s", m.tf_s},
      {"heat_load_mj_m2", m.heat_load_mj_m2},
      {"max_q_kpa", m.max_q_kpa},
      {"min_q_kpa", m.min_q_kpa},
      {"alpha_max_deg", m.alpha_max_deg},
      {"max_crosstrack_km", m.max_crosstrack_km},
      {"max_accel_g", m.max_accel_g},
      {"max_heat_rate_w_m2", m.max_heat_rate_w_m2},
      {"e_pos_m", s.e_pos_m.value_or(NAN)},
      {"e_speed_mps", s.e_speed_mps.value_or(NAN)},
  };
  return o;
}

// Ended by Ipopt's infeasibility detection (the attempt's reason is the
// solve's status, results_writer.cpp: "not converged: infeasible (...)").
bool EndedInfeasible(const AttemptRecord& a) {
  return a.outcome == AttemptOutcome::kNotConverged &&
         a.reason.rfind("not converged: infeasible", 0) == 0;
}

// Ended by the reach check's converged closest approach beyond its miss
// (core/case_solver.hpp: CaseSolver::Options::ReachCheck): evidence that
// the target is out of reach, whatever the case's other starts ended with.
// The heat check's verdict (HeatCheck) is an infeasible end as Ipopt's
// detection is, one start's: every start must end so.
bool ShownUnreachable(const AttemptRecord& a) {
  return EndedInfeasible(a) && ShowsTargetUnreachable(a.reason);
}

// A start whose closest approach came within reach of its requirement, then
// solved again from there without converging: no evidence of infeasibility.
bool CameWithinReach(const AttemptRecord& a) {
  return a.reason.find("(from the closest approach, ") != std::string::npos;
}

SearchStepRecord StepRecord(const design::SearchStep& p, std::optional<int> frontier_position) {
  SearchStepRecord r;
  r.evaluation = p.evaluation;
  r.frontier_position = frontier_position;
  if (p.id) r.job_id = p.id;
  r.result = ToString(p.result);
  r.feasible = p.feasible;
  r.objective = p.objective;
  r.variables = p.x;
  r.constraint_values = p.constraints;
  r.gradient = p.gradient;
  r.active = p.active;
  return r;
}

int DistinctJobs(const std::vector<design::SearchStep>& path) {
  std::set<int64_t> ids;
  for (const design::SearchStep& p : path) ids.insert(p.id);
  return static_cast<int>(ids.size());
}

void RecordOptimize(const StudySearch& s, const design::OptimizeOutcome& o, SearchRecord* r) {
  r->algorithm = s.optimize.algorithm;
  for (const design::OutputConstraint& c : s.optimize.constraints) r->constraints.push_back(c.ToString());
  r->state = ToString(o.state);
  r->result = o.nlopt_result;
  r->reason = o.reason;
  r->evaluations = o.evaluations;
  r->solves = DistinctJobs(o.path);
  if (const design::SearchStep* b = o.Best()) {
    r->best_job_id = b->id;
    r->best_objective = b->objective;
    r->best_variables = b->x;
  }
  for (const design::SearchStep& p : o.path) r->steps.push_back(StepRecord(p, std::nullopt));
}

void RecordFrontier(const StudySearch& s, const design::FrontierOutcome& f, SearchRecord* r) {
  r->state = f.Finished() ? "finished" : "running";
  r->evaluations = static_cast<int>(f.path.size());
  r->solves = DistinctJobs(f.path);
  // Steps are walked point by point: each point's are together, in order.
  size_t at = 0;
  for (size_t i = 0; i < f.points.size(); ++i) {
    const design::FrontierPoint& p = f.points[i];
    for (int k = 0; k < p.evaluations && at < f.path.size(); ++k)
      r->steps.push_back(StepRecord(f.path[at++], static_cast<int>(i)));
    FrontierPointRecord x;
    x.position = static_cast<int>(i);
    x.swept_parameter = s.frontier.swept;
    x.swept_value = p.swept_value;
    x.searched_parameter = s.frontier.searched.name;
    x.state = ToString(p.state);
    x.feasible_value = p.feasible;
    x.other_value = p.other;
    if (p.feasible) x.feasible_job_id = p.feasible_id;
    if (p.other) {
      x.other_job_id = p.other_id;
      x.other_result = ToString(p.other_result);
    }
    if (p.feasible && p.other) x.width = p.Width();
    x.evaluations = p.evaluations;
    r->frontier.push_back(x);
  }
}

void RecordAdaptive(const StudySearch& s, const design::AdaptiveOutcome& a, SearchRecord* r) {
  const bool running = a.state == design::AdaptiveOutcome::State::kRunning;
  r->state = running ? "running" : "finished";
  if (!running) r->result = ToString(a.state);
  if (a.state == design::AdaptiveOutcome::State::kBudget) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "max_evaluations (%d) reached; the worst interval's error estimate is %.3g times its bound",
                  s.adaptive.max_evaluations, a.worst_ratio);
    r->reason = why;
  }
  r->evaluations = static_cast<int>(a.path.size());
  r->solves = DistinctJobs(a.path);
  for (const design::SearchStep& p : a.path) r->steps.push_back(StepRecord(p, std::nullopt));
  for (size_t i = 0; i < a.breakpoints.size(); ++i) {
    const design::Breakpoint& b = a.breakpoints[i];
    BreakpointRecord x;
    x.position = static_cast<int>(i);
    x.parameter = s.adaptive.parameter.name;
    x.kind = ToString(b.kind);
    x.lo = b.lo;
    x.hi = b.hi;
    x.width = b.Width();
    if (b.lo_id) x.lo_job_id = b.lo_id;
    if (b.hi_id) x.hi_job_id = b.hi_id;
    x.resolved = b.resolved;
    x.bounds_added = b.added;
    x.bounds_removed = b.removed;
    if (b.kind == design::Breakpoint::Kind::kFeasibility) {
      x.solved_end = b.solved_below ? "lo" : "hi";
      x.other_result = ToString(b.other);
    }
    r->breakpoints.push_back(std::move(x));
  }
}

}  // namespace

Evaluation::Result UnsolvedResult(const std::vector<AttemptRecord>& attempts) {
  int ended = 0, infeasible = 0, unreachable = 0;
  for (const AttemptRecord& a : attempts) {
    if (a.round && *a.round > 1) continue;  // the first solve's starts
    if (a.outcome == AttemptOutcome::kRunning || a.outcome == AttemptOutcome::kInterrupted) continue;
    ++ended;
    infeasible += EndedInfeasible(a) && !CameWithinReach(a);
    unreachable += ShownUnreachable(a);
  }
  return (ended > 0 && infeasible == ended) || unreachable > 0 ? Evaluation::Result::kInfeasible
                                                               : Evaluation::Result::kFailed;
}

// A guided flight's outputs, by GuidedFlightOutputs' names.
void AddFlightOutputs(const FlightRecord& f, std::map<std::string, double>* o) {
  (*o)["guided_miss_m"] = f.e_pos_m;
  (*o)["guided_speed_miss_mps"] = f.e_speed_mps;
  (*o)["guided_downtrack_miss_km"] = f.downtrack_miss_km;
  (*o)["guided_crosstrack_miss_km"] = f.crosstrack_miss_km;
}

Evaluation StoredEvaluations::Read(int64_t id, const std::vector<std::string>& variables) const {
  Evaluation e;
  e.id = id;
  const std::optional<SolutionRecord> s = reader_.Solution(id);
  // A guided flight (mode = "guidance"): its plan is the solution; it is
  // solved once the flight has reached the ground.
  std::optional<FlightRecord> flight;
  const bool flies = kinds_.For(reader_.Job(id).spec).Name() == "guidance";
  if (flies) flight = reader_.Flight(id);
  if (s && s->converged && flies && !(flight && flight->impacted)) {
    e.result = Evaluation::Result::kFailed;
    e.reason = flight ? "the guided flight did not reach the ground" : "no guided flight stored";
    return e;
  }
  if (s && s->converged) {
    e.result = Evaluation::Result::kSolved;
    e.outputs = OutputsOf(*s);
    if (flight) AddFlightOutputs(*flight, &e.outputs);
    // dJ/dp from the certificate, per unit of each key (solution_sensitivity).
    std::map<std::string, double> dj;
    for (const SensitivityRecord& r : reader_.Sensitivities(id)) {
      if (std::isfinite(r.dj_dp)) dj[r.parameter] = r.dj_dp;
      if (r.active > 0) e.active.push_back(r.parameter);  // a bound that holds
    }
    std::sort(e.active.begin(), e.active.end());
    std::vector<double> g;
    for (const std::string& v : variables)
      if (dj.count(v)) g.push_back(dj.at(v));
    if (g.size() == variables.size()) e.gradients["J"] = g;
    return e;
  }
  e.result = UnsolvedResult(reader_.Attempts(id));
  e.reason = reader_.Job(id).failure_reason.value_or(s ? s->status : "no solution");
  return e;
}

const Evaluation& StoredEvaluations::Of(int64_t id, const std::vector<std::string>& variables) {
  const auto key = std::make_pair(id, variables);
  auto it = cache_.find(key);
  if (it == cache_.end()) it = cache_.emplace(key, Read(id, variables)).first;
  return it->second;
}

design::Evaluation AsReached(design::Evaluation e, double max_miss_m) {
  if (e.result != Evaluation::Result::kSolved) return e;
  const auto it = e.outputs.find("e_pos_m");
  if (it == e.outputs.end() || !(it->second > max_miss_m)) return e;  // NaN: not verified
  char why[160];
  std::snprintf(why, sizeof why, "converged, but RK4 missed the target by %.1f km (> %.1f km)",
                it->second / 1000.0, max_miss_m / 1000.0);
  e.result = Evaluation::Result::kFailed;
  e.reason = why;
  return e;
}

const Evaluation& StoredEvaluations::Reached(int64_t id, const std::vector<std::string>& variables) {
  const auto key = std::make_pair(id, variables);
  auto it = reached_.find(key);
  if (it == reached_.end()) it = reached_.emplace(key, AsReached(Of(id, variables), kFootprintMaxMissM)).first;
  return it->second;
}

SearchReplay ReplaySearch(const StudySearch& s, StoredEvaluations& stored,
                          const std::map<std::string, int64_t>& job_of) {
  SearchReplay r;
  const std::vector<std::string> variables = s.Variables();
  const design::EvaluationLookup lookup = [&](const design::Point& x) -> const Evaluation* {
    const auto it = job_of.find(s.CaseAt(x).Hash());
    if (it == job_of.end()) return nullptr;
    return s.footprint.empty() ? &stored.Of(it->second, variables) : &stored.Reached(it->second, variables);
  };
  r.record.name = s.name;
  r.record.kind = ToString(s.kind);
  r.record.definition = s.Describe();
  r.record.variables = variables;
  std::vector<design::Point> missing;
  if (s.kind == StudySearch::Kind::kOptimize) {
    r.optimize = design::ReplayOptimize(s.optimize, lookup);
    RecordOptimize(s, r.optimize, &r.record);
    missing = r.optimize.missing;
  } else if (s.kind == StudySearch::Kind::kAdaptive) {
    r.adaptive = design::ReplayAdaptive(s.adaptive, lookup);
    RecordAdaptive(s, r.adaptive, &r.record);
    missing = r.adaptive.missing;
  } else {
    r.frontier = design::ReplayFrontier(s.frontier, lookup);
    RecordFrontier(s, r.frontier, &r.record);
    missing = r.frontier.missing;
  }
  for (size_t i = 0; i < r.record.steps.size(); ++i) r.record.steps[i].step = static_cast<int>(i + 1);
  for (const design::Point& x : missing) r.missing.push_back(s.CaseAt(x));
  return r;
}

DesignCaseSource::DesignCaseSource(const StudyDefinition& study) : study_(study) {
  for (const StudyCase& c : study_.DistinctCases()) initial_.insert(c.spec.Hash());
}

std::vector<CaseSpec> DesignCaseSource::More(const CaseSourceView& view) {
  std::map<std::string, int64_t> job_of;
  for (const CaseSourceView::Case& c : view.Cases()) job_of[c.spec.Hash()] = c.job_id;
  if (!stored_ || stored_reader_ != &view.Results()) {
    stored_ = std::make_unique<StoredEvaluations>(view.Results());
    stored_reader_ = &view.Results();
  }
  std::vector<CaseSpec> more;
  last_.clear();
  for (const StudySearch& s : study_.searches) {
    SearchReplay r = ReplaySearch(s, *stored_, job_of);
    more.insert(more.end(), r.missing.begin(), r.missing.end());
    last_.push_back(std::move(r.record));
  }
  return more;
}

bool DesignCaseSource::Polishes(const CaseSpec& spec) const {
  if (initial_.count(spec.Hash())) return true;
  for (const StudySearch& s : study_.searches)
    if (s.kind == StudySearch::Kind::kAdaptive && s.Owns(spec)) return true;
  return false;
}

std::vector<std::string> DesignCaseSource::ExtraStarts(const CaseSpec& spec) const {
  std::vector<std::string> starts;
  for (const StudySearch& s : study_.searches) {
    if (!s.Owns(spec)) continue;
    for (const std::string& e : s.extra_starts)
      if (std::find(starts.begin(), starts.end(), e) == starts.end()) starts.push_back(e);
  }
  return starts;
}

bool DesignCaseSource::SeedsFromSolvedOnly(const CaseSpec& spec) const {
  for (const StudySearch& s : study_.searches)
    if ((!s.footprint.empty() || s.kind == StudySearch::Kind::kAdaptive) && s.Owns(spec)) return true;
  return false;
}

bool DesignCaseSource::StartsOnSeedMesh(const CaseSpec& spec) const {
  for (const StudySearch& s : study_.searches)
    if (!s.footprint.empty() && s.start_on_seed_mesh && s.Owns(spec)) return true;
  return false;
}

bool DesignCaseSource::SeedsFromBestStart(const CaseSpec& spec) const {
  if (kinds_.For(spec).Name() != "optimize") return false;  // a flight's seed is its mission's plan
  for (const StudySearch& s : study_.searches)
    if (s.kind == StudySearch::Kind::kOptimize && s.Owns(spec)) return true;
  return false;
}

std::optional<int64_t> DesignCaseSource::PlannedSeed(const CaseSpec& spec, const CaseSourceView& view) const {
  if (!SeedsFromBestStart(spec)) return std::nullopt;
  std::optional<int64_t> best;
  double best_j = 0.0;
  for (const CaseSourceView::Case& c : view.Cases()) {
    if (!c.solved || !IsTighterOrEqual(c.spec, spec)) continue;
    const std::optional<SolutionRecord> s = view.Results().Solution(c.job_id);
    if (!s || !s->converged) continue;
    const double j = s->metrics.cost_J;
    if (!best || j < best_j || (j == best_j && c.job_id < *best)) {
      best = c.job_id;
      best_j = j;
    }
  }
  return best;
}

void DesignCaseSource::Record(ResultsWriter& writer, int64_t study_id) {
  for (SearchRecord& r : last_) {
    r.study_id = study_id;
    WriteSearchRecord(writer.db(), r);
  }
}

}  // namespace cavopt
