// The plan of a study: who seeds whom, and which of its distinct cases still
// need their first solve against what a database already holds. The one
// function behind both `cavopt plan` (which solves nothing) and `cavopt run`.
//
// The plan is a function of the study's cases alone: they are planned in the
// order of their case hashes, all of them (solved before or not), for a pool
// of the study's plan_width workers whatever the run's own worker count. So the same
// study file gives the same seeds with 1, 2 or 4 workers, in any case order,
// and after a kill and resume (issue 13).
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
  std::vector<PlanInput> cases_in_order;  // every distinct case, in plan order
  std::vector<PlannedJob> jobs;           // the seed of each, in the same order
  std::vector<PlanInput> todo;            // those whose first solve is still to run
  int cases = 0;                          // distinct cases of the study
  int already_done = 0;                   // solved before (by any study)
  int already_failed = 0;                 // failed before, and not retried
};

struct StudyPlanOptions {
  bool retry_failed = false;
};

/// Whether a case of `status` (none: not stored) still needs its first solve.
bool FirstSolveToRun(std::optional<JobStatus> status, const StudyPlanOptions& options);

/// `id_of(i, c)` names the study's i-th distinct case (a job id, or a plan-
/// local number); `status_of(id, c)` is its stored status, if it is stored.
StudyPlan PlanStudy(const StudyDefinition& study, const JobKinds& kinds,
                    const std::function<int64_t(size_t, const StudyCase&)>& id_of,
                    const std::function<std::optional<JobStatus>(int64_t, const StudyCase&)>& status_of,
                    const StudyPlanOptions& options);
/// The same for `cases` (the distinct cases of a case source's initial
/// list, sweep/case_source.hpp) in place of the study's own.
StudyPlan PlanCases(const StudyDefinition& study, const std::vector<StudyCase>& cases,
                    const JobKinds& kinds,
                    const std::function<int64_t(size_t, const StudyCase&)>& id_of,
                    const std::function<std::optional<JobStatus>(int64_t, const StudyCase&)>& status_of,
                    const StudyPlanOptions& options);

}  // namespace cavopt
