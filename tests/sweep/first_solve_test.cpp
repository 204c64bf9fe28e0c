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
