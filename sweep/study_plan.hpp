// The plan of a study against what a database already holds: which of its
// distinct cases still need solving, and who seeds whom. The one function
// behind both `cavopt plan` (which solves nothing) and `cavopt run`.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "results_schema/job_state.hpp"
#include "sweep/job_kind.hpp"
#include "sweep/seed_planner.hpp"
#include "sweep/study_file.hpp"

namespace cavopt {

struct StudyPlan {
  std::vector<PlanInput> todo;      // the cases to solve, in study order
  std::vector<PlannedJob> jobs;     // their seeds and estimated schedule
  int cases = 0;                    // distinct cases of the study
  int already_done = 0;             // solved before (by any study)
  int already_failed = 0;           // failed before, and not retried
};

struct StudyPlanOptions {
  int workers = 2;
  bool retry_failed = false;
};

/// `id_of(i, c)` names the study's i-th distinct case (a job id, or a plan-
/// local number); `status_of(id, c)` is its stored status, if it is stored;
/// `solved` are the done jobs available as seeds from the start.
StudyPlan PlanStudy(const StudyDefinition& study, const JobKinds& kinds,
                    const std::function<int64_t(size_t, const StudyCase&)>& id_of,
                    const std::function<std::optional<JobStatus>(int64_t, const StudyCase&)>& status_of,
                    const std::vector<PlanInput>& solved, const StudyPlanOptions& options);

}  // namespace cavopt
