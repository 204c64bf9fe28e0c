// The states of a job and the outcomes of an attempt, as stored in the `job`
// and `attempt` tables. One spelling each, here.
#pragma once

#include <string_view>

namespace cavopt {

enum class JobStatus { kPending, kRunning, kDone, kFailed };
enum class AttemptOutcome { kRunning, kConverged, kNotConverged, kCrashed, kTimeout, kInterrupted };

const char* ToString(JobStatus status);
const char* ToString(AttemptOutcome outcome);
/// False for a text that is no state (a foreign or damaged database).
bool ParseJobStatus(std::string_view text, JobStatus* status);
bool ParseAttemptOutcome(std::string_view text, AttemptOutcome* outcome);

}  // namespace cavopt
