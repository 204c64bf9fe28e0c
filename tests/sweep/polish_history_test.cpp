// What polishing tries (sweep/polish_history.hpp): a neighbour's lowest
// distinct optima, for polish_optima.
#include "sweep/polish_history.hpp"

#include <gtest/gtest.h>

namespace cavopt {
namespace {

AttemptRecord Attempt(int64_t job, int attempt, int round, std::optional<double> cost, bool converged) {
  AttemptRecord a;
  a.job_id = job;
  a.attempt = attempt;
  a.round = round;
  a.cost_J = cost;
  a.converged = converged;
  a.outcome = converged ? AttemptOutcome::kConverged : AttemptOutcome::kNotConverged;
  return a;
}

AttemptIndex Index(const std::vector<AttemptRecord>& attempts) {
  AttemptIndex index;
  for (const AttemptRecord& a : attempts) index[{a.job_id, a.attempt}] = a;
  return index;
}

TEST(DistinctOptima, TheSolutionFirstThenTheNextHigherDistinctOptimaOfEndedRounds) {
  const AttemptIndex index = Index({
      Attempt(7, 1, 1, 0.0050, true),
      Attempt(7, 2, 1, 0.0040, true),          // the solution (version 2)
      Attempt(7, 3, 2, 0.0040 * (1 + 1e-7), true),  // the same optimum again
      Attempt(7, 4, 2, 0.0045, true),
      Attempt(7, 5, 2, 0.0030, false),         // not converged: no optimum
      Attempt(7, 6, 3, 0.0042, true),          // a later round than asked
      Attempt(8, 1, 1, 0.0010, true),          // another job
  });
  EXPECT_EQ(DistinctOptima(index, 7, 2, 2, 1), (std::vector<int>{2}));
  EXPECT_EQ(DistinctOptima(index, 7, 2, 2, 2), (std::vector<int>{2, 4}));
  EXPECT_EQ(DistinctOptima(index, 7, 2, 2, 3), (std::vector<int>{2, 4, 1}));
  EXPECT_EQ(DistinctOptima(index, 7, 2, 2, 10), (std::vector<int>{2, 4, 1}));
  EXPECT_EQ(DistinctOptima(index, 7, 2, 3, 3), (std::vector<int>{2, 6, 4}));
}

}  // namespace
}  // namespace cavopt
