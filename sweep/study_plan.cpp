#include "sweep/study_plan.hpp"

namespace cavopt {

StudyPlan PlanStudy(const StudyDefinition& study, const JobKinds& kinds,
                    const std::function<int64_t(size_t, const StudyCase&)>& id_of,
                    const std::function<std::optional<JobStatus>(int64_t, const StudyCase&)>& status_of,
                    const std::vector<PlanInput>& solved, const StudyPlanOptions& o) {
  StudyPlan plan;
  const std::vector<StudyCase> cases = study.DistinctCases();
  plan.cases = static_cast<int>(cases.size());
  for (size_t i = 0; i < cases.size(); ++i) {
    const StudyCase& c = cases[i];
    const int64_t id = id_of(i, c);
    const std::optional<JobStatus> status = status_of(id, c);
    if (status == JobStatus::kDone) ++plan.already_done;
    else if (status == JobStatus::kFailed && !o.retry_failed) ++plan.already_failed;
    else plan.todo.push_back({id, c.spec, c.cold || !kinds.For(c.spec).SeedsFromNeighbours()});
  }
  SeedPlanner::Options po;
  po.mode = SeedingMode::kNearest;  // cold-only studies mark their cases
  po.workers = o.workers;
  plan.jobs = PlanSeeds(po, study.base, plan.todo, solved);
  return plan;
}

}  // namespace cavopt
