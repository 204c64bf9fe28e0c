#include "results_schema/job_state.hpp"

#include <array>
#include <utility>

namespace cavopt {

namespace {
constexpr std::array<std::pair<JobStatus, const char*>, 4> kJobStatus = {{
    {JobStatus::kPending, "pending"},
    {JobStatus::kRunning, "running"},
    {JobStatus::kDone, "done"},
    {JobStatus::kFailed, "failed"},
}};
constexpr std::array<std::pair<AttemptOutcome, const char*>, 6> kOutcome = {{
    {AttemptOutcome::kRunning, "running"},
    {AttemptOutcome::kConverged, "converged"},
    {AttemptOutcome::kNotConverged, "not_converged"},
    {AttemptOutcome::kCrashed, "crashed"},
    {AttemptOutcome::kTimeout, "timeout"},
    {AttemptOutcome::kInterrupted, "interrupted"},
}};
constexpr std::array<std::pair<OptimumCheck, const char*>, 3> kOptimumCheck = {{
    {OptimumCheck::kNotPolished, "not_polished"},
    {OptimumCheck::kFixedPoint, "fixed_point"},
    {OptimumCheck::kPassLimit, "pass_limit"},
}};

template <class E, size_t N>
const char* Name(const std::array<std::pair<E, const char*>, N>& table, E e) {
  for (const auto& [value, name] : table)
    if (value == e) return name;
  return "?";
}
template <class E, size_t N>
bool Parse(const std::array<std::pair<E, const char*>, N>& table, std::string_view text, E* e) {
  for (const auto& [value, name] : table)
    if (text == name) {
      *e = value;
      return true;
    }
  return false;
}
}  // namespace

const char* ToString(JobStatus s) { return Name(kJobStatus, s); }
const char* ToString(AttemptOutcome o) { return Name(kOutcome, o); }
const char* ToString(OptimumCheck c) { return Name(kOptimumCheck, c); }
bool ParseJobStatus(std::string_view text, JobStatus* s) { return Parse(kJobStatus, text, s); }
bool ParseAttemptOutcome(std::string_view text, AttemptOutcome* o) {
  return Parse(kOutcome, text, o);
}
bool ParseOptimumCheck(std::string_view text, OptimumCheck* c) { return Parse(kOptimumCheck, text, c); }

}  // namespace cavopt
