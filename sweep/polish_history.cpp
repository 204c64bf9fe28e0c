#include "sweep/polish_history.hpp"

#include <algorithm>
#include <cmath>

namespace cavopt {

bool IsFinal(AttemptOutcome o) {
  return o != AttemptOutcome::kRunning && o != AttemptOutcome::kInterrupted;
}

bool ByAccident(AttemptOutcome o) {
  return o == AttemptOutcome::kCrashed || o == AttemptOutcome::kTimeout;
}

bool SameStart(const AttemptRecord& a, const AttemptRecord& b) {
  return a.job_id == b.job_id && a.round == b.round && a.start == b.start &&
         a.seed_job_id == b.seed_job_id && a.seed_attempt == b.seed_attempt;
}

int AccidentsOfStart(const std::vector<AttemptRecord>& attempts, const AttemptRecord& a) {
  int n = 0;
  for (const AttemptRecord& b : attempts) n += ByAccident(b.outcome) && SameStart(a, b);
  return n;
}

bool RepeatedAfterAccident(AttemptOutcome o, int* accidents) {
  return ByAccident(o) && ++*accidents <= kAccidentRepeats;
}

AttemptIndex IndexAttempts(const ResultsReader& reader) {
  AttemptIndex out;
  for (AttemptRecord& a : reader.Attempts()) out.emplace(std::make_pair(a.job_id, a.attempt), std::move(a));
  return out;
}

// A solution replaced by one within Ipopt's tolerance of it
// (a later start that reconverged to the same optimum, a few ulps lower) is
// the same optimum, as case_optima counts them, and a start from it finds
// nothing new: on studies/thesis.toml 34 of 93 polishing starts (146
// worker-s) were such, and none of them lowered a J.
bool TriedFrom(const AttemptIndex& attempts, int64_t job_id, int64_t neighbour, int version) {
  constexpr double kSameOptimum = 1e-6;  // relative; 006_multistart.sql's distinct_optima
  auto cost = [&](int attempt) -> std::optional<double> {
    const auto it = attempts.find({neighbour, attempt});
    return it == attempts.end() ? std::nullopt : it->second.cost_J;
  };
  const std::optional<double> seed_j = cost(version);
  std::map<int, int> accidents;  // by seed attempt: a start that crashed is made again
  for (auto it = attempts.lower_bound({job_id, 0}); it != attempts.end() && it->first.first == job_id; ++it) {
    const AttemptRecord& a = it->second;
    if (!IsFinal(a.outcome) || a.seed_job_id != neighbour || !a.seed_attempt) continue;
    const std::optional<double> other_j = cost(*a.seed_attempt);
    const bool same = *a.seed_attempt == version ||
                      (seed_j && other_j && std::abs(*other_j - *seed_j) <= kSameOptimum * std::abs(*seed_j));
    if (!same) continue;
    if (RepeatedAfterAccident(a.outcome, &accidents[*a.seed_attempt])) continue;
    return true;
  }
  return false;
}


std::vector<int> DistinctOptima(const AttemptIndex& attempts, int64_t job_id, int version,
                                int as_of, int count) {
  constexpr double kSameOptimum = 1e-6;
  std::vector<int> out = {version};
  std::vector<double> costs;
  if (const auto it = attempts.find({job_id, version}); it != attempts.end() && it->second.cost_J)
    costs.push_back(*it->second.cost_J);
  std::vector<std::pair<double, int>> others;
  for (auto it = attempts.lower_bound({job_id, 0}); it != attempts.end() && it->first.first == job_id; ++it) {
    const AttemptRecord& a = it->second;
    if (a.attempt == version || !a.converged || !a.cost_J || !a.round || *a.round > as_of) continue;
    others.push_back({*a.cost_J, a.attempt});
  }
  std::sort(others.begin(), others.end());
  for (const auto& [j, attempt] : others) {
    if (static_cast<int>(out.size()) >= count) break;
    const bool seen = std::any_of(costs.begin(), costs.end(), [&, j = j](double c) {
      return std::abs(c - j) <= kSameOptimum * std::abs(c);
    });
    if (seen) continue;
    costs.push_back(j);
    out.push_back(attempt);
  }
  return out;
}

}  // namespace cavopt
