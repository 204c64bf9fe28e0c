// The first solve's transitions (sweep/first_solve.hpp) and the start kinds'
// stored text (sweep/start_kind.hpp).
#include "sweep/first_solve.hpp"

#include <gtest/gtest.h>

#include "core/initial_guess.hpp"
#include "sweep/start_kind.hpp"

namespace cavopt {
namespace {

TEST(FirstSolve, AConvergedPlannedStartEndsIt) {
  FirstSolve f;
  EXPECT_FALSE(f.Settle());  // nothing has ended
  EXPECT_FALSE(f.PlannedEnded(true, 3));
  EXPECT_TRUE(f.Settle());
  EXPECT_FALSE(f.Settle());  // once
  EXPECT_TRUE(f.Solved());
  EXPECT_EQ(f.Solution(), 3);
  EXPECT_TRUE(f.Warm());
}

TEST(FirstSolve, AFailedWarmStartWaitsForItsColdFallback) {
  FirstSolve f;
  EXPECT_TRUE(f.PlannedEnded(true, std::nullopt));  // the guess start must follow
  EXPECT_TRUE(f.ExpectsGuess());
  EXPECT_FALSE(f.Settle());
  EXPECT_FALSE(f.Ended());
  f.GuessEnded(5);
  EXPECT_TRUE(f.Settle());
  EXPECT_EQ(f.Solution(), 5);
  EXPECT_FALSE(f.Warm());
}

TEST(FirstSolve, AGuessStartAlreadyExpectedIsNotAskedForTwice) {
  FirstSolve f;
  f.ExpectGuess();
  EXPECT_FALSE(f.PlannedEnded(true, std::nullopt));
  f.GuessEnded(std::nullopt);
  EXPECT_FALSE(f.Settle());  // ended, without a solution
  EXPECT_TRUE(f.Ended());
  EXPECT_FALSE(f.Solved());
}

TEST(FirstSolve, AFailedColdStartEndsItWithoutASolution) {
  FirstSolve f;
  EXPECT_FALSE(f.PlannedEnded(false, std::nullopt));
  EXPECT_FALSE(f.Settle());
  EXPECT_TRUE(f.Ended());
  EXPECT_FALSE(f.Solution());
}

TEST(FirstSolve, ADroppedPlannedStartLeavesItToTheGuess) {
  FirstSolve f;
  f.ExpectGuess();
  f.PlannedDropped();
  EXPECT_FALSE(f.Settle());
  f.GuessEnded(2);
  EXPECT_TRUE(f.Settle());
  EXPECT_EQ(f.Solution(), 2);
  EXPECT_FALSE(f.Warm());
}

TEST(FirstSolve, EndedBeforeTheRunIsNotSettledAgain) {
  FirstSolve f;
  f.EndedBefore(4);
  EXPECT_TRUE(f.Solved());
  EXPECT_FALSE(f.Settle());
}

TEST(StartKind, EveryStartRoundTripsThroughItsStoredText) {
  std::vector<std::string> texts = {"planned", "polish"};
  for (const std::string& v : GuessVariantNames()) texts.push_back(v);
  for (const std::string& t : texts) {
    const std::optional<Start> s = StartFromString(t);
    ASSERT_TRUE(s) << t;
    EXPECT_EQ(ToString(*s), t);
  }
  EXPECT_EQ(StartFromString("guess")->kind, StartKind::kGuess);
  EXPECT_EQ(StartFromString("bank_low")->kind, StartKind::kVariant);
  EXPECT_FALSE(StartFromString("neighbour"));  // a single solve's, no study's
  EXPECT_FALSE(StartFromString(""));
}

}  // namespace
}  // namespace cavopt

#include "sweep/sweep_run.hpp"

namespace cavopt {
namespace {

// The planned start's end as the run takes it (sweep/sweep_run.hpp): a
// failed warm start is followed by the cold one from the guess, unless the
// reach check's closest approach showed its target out of reach (the cold
// guess at such a target is what that check replaces).
TEST(FirstSolve, AWarmStartShownOutOfReachIsNotFollowedByTheGuess) {
  using sweep_run::EndPlanned;
  using sweep_run::JobState;
  const std::string unreachable =
      "not converged: infeasible (closest approach 22.443 km from the target (r(tf) free on |rf|:"
      " converged; the solve at the target ended infeasible))";
  JobState shown;
  EXPECT_FALSE(EndPlanned(shown, int64_t{7}, std::nullopt, unreachable));
  EXPECT_TRUE(shown.history.tried.count(7));
  EXPECT_FALSE(shown.first.Settle());  // ended, without a solution
  EXPECT_TRUE(shown.first.Ended());
  EXPECT_FALSE(shown.first.Solved());
  // Any other failure, and a closest approach that did not converge, are
  // no such evidence: the guess follows.
  for (const std::string& other :
       {std::string("not converged: max_iterations (Maximum_Iterations_Exceeded)"),
        std::string("not converged: infeasible (Infeasible_Problem_Detected (closest approach: max_iterations))"),
        // The heat check's verdict is local to its start: the guess may reach lower.
        std::string("not converged: infeasible (closest approach 2.963 MJ/m^2 of heat load above Q_max (Q in"
                    " the cost, its limit dropped: converged; the solve at the limit ended infeasible))")}) {
    JobState failed;
    EXPECT_TRUE(EndPlanned(failed, int64_t{7}, std::nullopt, other)) << other;
    EXPECT_FALSE(failed.first.Ended());
  }
  // A cold planned start has no fallback either way; a converged one ends.
  JobState cold;
  EXPECT_FALSE(EndPlanned(cold, std::nullopt, std::nullopt, unreachable));
  JobState solved;
  EXPECT_FALSE(EndPlanned(solved, int64_t{7}, 1, ""));
  EXPECT_TRUE(solved.first.Settle());
  EXPECT_TRUE(solved.first.Solved());
}

}  // namespace
}  // namespace cavopt
