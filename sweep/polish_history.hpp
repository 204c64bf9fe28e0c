// What polishing (issue 13) has tried: every attempt of a run's database by
// (job, attempt), whether a case has started from a neighbour's solution,
// and the verdict written for each case at the run's end.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "results_schema/results_reader.hpp"

namespace cavopt {

/// Every attempt of the database by (job, attempt), read once where
/// polishing decides what is tried.
using AttemptIndex = std::map<std::pair<int64_t, int>, AttemptRecord>;
AttemptIndex IndexAttempts(const ResultsReader& reader);

/// The attempt has ended (neither running nor interrupted).
bool IsFinal(AttemptOutcome outcome);

/// A start that ends by accident (its worker crashed or timed out) is made
/// again, the same start from the same seed (issue 34: a cold retry from the
/// program's guess made a study's answers depend on whether a worker
/// crashed). Such an attempt settles its start only when the start has had
/// more accidents than this; any other final outcome settles it at once.
inline constexpr int kAccidentRepeats = 1;
bool ByAccident(AttemptOutcome outcome);
/// The same start of the same job: round, kind, seed job and seed attempt.
bool SameStart(const AttemptRecord& a, const AttemptRecord& b);
/// How many of `attempts` (any order) are accidents of `a`'s start, `a` included.
int AccidentsOfStart(const std::vector<AttemptRecord>& attempts, const AttemptRecord& a);
/// For a walk over one start's final attempts in order: true if this one is
/// an accident still to be made again (counted in *accidents), so it does
/// not settle the start.
bool RepeatedAfterAccident(AttemptOutcome outcome, int* accidents);

/// Whether a case has started from a neighbour's solution `version`: from
/// it, or from another of the neighbour's solutions with the same J (to
/// 1e-6, relative: the same optimum, as case_optima counts them).
bool TriedFrom(const AttemptIndex& attempts, int64_t job_id, int64_t neighbour, int version);

/// A case's lowest distinct optima by the end of round `as_of`, at most
/// `count`: its solution `version` first, then the converged attempts of
/// next higher J (distinct to 1e-6, relative, as TriedFrom counts them).
std::vector<int> DistinctOptima(const AttemptIndex& attempts, int64_t job_id, int version,
                                int as_of, int count);

}  // namespace cavopt
