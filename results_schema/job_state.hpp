// The states of a job, the outcomes of an attempt and a case's polishing
// verdict, as stored in the `job` and `attempt` tables. One spelling each, here.
#pragma once

#include <string_view>

namespace cavopt {

enum class JobStatus { kPending, kRunning, kDone, kFailed };
enum class AttemptOutcome { kRunning, kConverged, kNotConverged, kCrashed, kTimeout, kInterrupted };
/// job.optimum_check, written after a run's last round: not polished, no
/// neighbour's final solution left untried (a fixed point), or the passes
/// ran out first.
enum class OptimumCheck { kNotPolished, kFixedPoint, kPassLimit };

const char* ToString(JobStatus status);
const char* ToString(AttemptOutcome outcome);
const char* ToString(OptimumCheck check);
/// False for a text that is no state (a foreign or damaged database).
bool ParseJobStatus(std::string_view text, JobStatus* status);
bool ParseAttemptOutcome(std::string_view text, AttemptOutcome* outcome);
bool ParseOptimumCheck(std::string_view text, OptimumCheck* check);

}  // namespace cavopt
