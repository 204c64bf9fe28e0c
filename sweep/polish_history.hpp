// What polishing (issue 13) has tried: every attempt of a run's database by
// (job, attempt), whether a case has started from a neighbour's solution,
// and the verdict written for each case at the run's end.
#pragma once

#include <cstdint>
#include <map>
#include <utility>

#include "results_schema/results_reader.hpp"

namespace cavopt {

/// Every attempt of the database by (job, attempt), read once where
/// polishing decides what is tried.
using AttemptIndex = std::map<std::pair<int64_t, int>, AttemptRecord>;
AttemptIndex IndexAttempts(const ResultsReader& reader);

/// The attempt has ended (neither running nor interrupted).
bool IsFinal(AttemptOutcome outcome);

/// Whether a case has started from a neighbour's solution `version`: from
/// it, or from another of the neighbour's solutions with the same J (to
/// 1e-6, relative: the same optimum, as case_optima counts them).
bool TriedFrom(const AttemptIndex& attempts, int64_t job_id, int64_t neighbour, int version);

}  // namespace cavopt
