#include "sweep/study_plan.hpp"

#include <algorithm>
#include <map>

namespace cavopt {

bool FirstSolveToRun(std::optional<JobStatus> status, const StudyPlanOptions& o) {
  return status != JobStatus::kDone && !(status == JobStatus::kFailed && !o.retry_failed);
}

StudyPlan PlanStudy(const StudyDefinition& study, const JobKinds& kinds,
                    const std::function<int64_t(size_t, const StudyCase&)>& id_of,
                    const std::function<std::optional<JobStatus>(int64_t, const StudyCase&)>& status_of,
                    const StudyPlanOptions& o) {
  return PlanCases(study, study.DistinctCases(), kinds, id_of, status_of, o);
}

StudyPlan PlanCases(const StudyDefinition& study, const std::vector<StudyCase>& cases,
                    const JobKinds& kinds,
                    const std::function<int64_t(size_t, const StudyCase&)>& id_of,
                    const std::function<std::optional<JobStatus>(int64_t, const StudyCase&)>& status_of,
                    const StudyPlanOptions& o) {
  StudyPlan plan;
  plan.cases = static_cast<int>(cases.size());
  struct Entry {
    std::string hash;
    PlanInput input;
    bool todo;
  };
  std::vector<Entry> entries;
  for (size_t i = 0; i < cases.size(); ++i) {
    const StudyCase& c = cases[i];
    const int64_t id = id_of(i, c);
    const std::optional<JobStatus> status = status_of(id, c);
    const bool todo = FirstSolveToRun(status, o);
    plan.already_done += status == JobStatus::kDone;
    plan.already_failed += !todo && status == JobStatus::kFailed;
    entries.push_back({c.spec.Hash(), {id, c.spec, c.cold || !kinds.For(c.spec).SeedsFromNeighbours()}, todo});
  }
  // The case hash orders the cases: neither the file's order nor what is
  // stored changes the plan.
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.hash < b.hash; });
  std::vector<PlanInput> all;
  for (const Entry& e : entries) all.push_back(e.input);
  SeedPlanner::Options po;
  po.mode = SeedingMode::kNearest;  // cold-only studies mark their cases
  po.workers = study.search.plan_width;
  plan.jobs = PlanSeeds(po, study.base, all, {});
  std::map<int64_t, const Entry*> by_id;
  for (const Entry& e : entries) by_id[e.input.job_id] = &e;
  for (const PlannedJob& j : plan.jobs) {
    const Entry& e = *by_id.at(j.job_id);
    plan.cases_in_order.push_back(e.input);
    if (e.todo) plan.todo.push_back(e.input);
  }
  return plan;
}

}  // namespace cavopt
