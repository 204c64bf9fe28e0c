// The frontier search on a toy whose boundary is known in closed form
// (issue 36): feasible iff y >= b(s) = 1 + s^2, bisected to a width.
#include "design/frontier_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace cavopt::design {
namespace {

double Boundary(double s) { return 1.0 + s * s; }

struct Toy {
  std::map<Point, Evaluation> store;
  int solves = 0;
  // Below the boundary and within this of it, a solve fails without
  // classifying the point (an iteration limit), as near-infeasible CAV cases can.
  double unclassified_band = 0.0;
  // A point farther than this from every solved point of its swept value
  // fails whatever it is (0: never), as a CAV probe seeded from a case
  // thousands of kilometres away does.
  double seed_reach = 0.0;
  int far_seeded = 0;  // solves seeded from beyond seed_reach
  EvaluationLookup Lookup() const {
    return [this](const Point& p) -> const Evaluation* {
      const auto it = store.find(p);
      return it == store.end() ? nullptr : &it->second;
    };
  }
  Evaluation Solve(const Point& p) {
    Evaluation e;
    e.id = ++solves;
    const double b = Boundary(p[0]);
    double nearest = INFINITY;
    for (const auto& [q, f] : store)
      if (q[0] == p[0] && f.result == Evaluation::Result::kSolved)
        nearest = std::min(nearest, std::fabs(q[1] - p[1]));
    // (A point's first evaluation starts from the reference case: no seed rule.)
    if (nearest < INFINITY && nearest > seed_reach) ++far_seeded;
    if (seed_reach > 0 && nearest < INFINITY && nearest > seed_reach) e.result = Evaluation::Result::kFailed;
    else if (p[1] >= b) e.result = Evaluation::Result::kSolved;
    else if (p[1] >= b - unclassified_band) e.result = Evaluation::Result::kFailed;
    else e.result = Evaluation::Result::kInfeasible;
    return e;
  }
  FrontierOutcome Run(const FrontierSearch& s, int rounds = 1000) {
    FrontierOutcome o = ReplayFrontier(s, Lookup());
    for (int r = 0; r < rounds && !o.Finished(); ++r) {
      EXPECT_LE(o.missing.size(), o.points.size());  // one point each, together
      for (const Point& p : o.missing) {
        EXPECT_EQ(store.count(p), 0u);
        store.emplace(p, Solve(p));
      }
      o = ReplayFrontier(s, Lookup());
    }
    return o;
  }
};

FrontierSearch ToyFrontier() {
  FrontierSearch f;
  f.swept.assign("swept_axis");
  f.values = {0.0, 0.5, 1.0, 1.5};
  f.searched = {"y", 0.0, 4.0, std::nullopt, 0.01};
  f.max_evaluations = 30;
  std::string why;
  EXPECT_TRUE(f.IsValid(&why)) << why;
  return f;
}

TEST(FrontierSearch, BracketsTheKnownBoundaryOfEveryPointToTheWidth) {
  Toy toy;
  const FrontierOutcome o = toy.Run(ToyFrontier());
  ASSERT_TRUE(o.Finished());
  ASSERT_EQ(o.points.size(), 4u);
  for (const FrontierPoint& p : o.points) {
    ASSERT_EQ(p.state, FrontierPoint::State::kBracketed) << *p.swept_value;
    const double b = Boundary(*p.swept_value);
    EXPECT_GE(*p.feasible, b);
    EXPECT_LT(*p.other, b);
    EXPECT_LE(p.Width(), 0.01);
    EXPECT_EQ(p.other_result, Evaluation::Result::kInfeasible);
    EXPECT_LE(p.evaluations, 2 + 9);  // both ends, then log2(4 / 0.01) < 9 halvings
  }
  EXPECT_EQ(static_cast<size_t>(toy.solves), o.path.size());
}

TEST(FrontierSearch, AFailureThatIsNotInfeasibilityLeavesTheBracketUnclassified) {
  Toy toy;
  toy.unclassified_band = 0.2;
  const FrontierOutcome o = toy.Run(ToyFrontier());
  for (const FrontierPoint& p : o.points) {
    EXPECT_EQ(p.state, FrontierPoint::State::kUnclassified);
    EXPECT_GE(*p.feasible, Boundary(*p.swept_value));  // the feasible end is still feasible
  }
}

// Issue 37: a far end that failed because it was seeded from afar (when the
// bracket was wide) is tried again from next to the feasible end, and the
// walk marches on from there: the bracket ends at the boundary, classified.
TEST(FrontierSearch, AFailedFarEndIsRetriedFromBesideTheFeasibleEnd) {
  FrontierSearch f = ToyFrontier();
  f.values = {0.0, 0.5};  // boundaries 1 and 1.25, far below the interval's top (4)
  f.max_evaluations = 80;
  Toy plain;
  plain.seed_reach = 0.5;
  for (const FrontierPoint& p : plain.Run(f).points) {
    EXPECT_EQ(p.state, FrontierPoint::State::kUnclassified) << *p.swept_value;
    EXPECT_GT(*p.feasible, Boundary(*p.swept_value) + 1.0);  // stopped by the solver, not the boundary
  }
  f.retry_failed_end = true;
  Toy retried;
  retried.seed_reach = 0.5;
  const FrontierOutcome o = retried.Run(f);
  ASSERT_TRUE(o.Finished());
  for (const FrontierPoint& p : o.points) {
    ASSERT_EQ(p.state, FrontierPoint::State::kBracketed) << *p.swept_value;
    const double b = Boundary(*p.swept_value);
    EXPECT_GE(*p.feasible, b);
    EXPECT_LT(*p.other, b);
    EXPECT_LE(p.Width(), 0.01 + 1e-12);
    EXPECT_EQ(p.other_result, Evaluation::Result::kInfeasible);
  }
  EXPECT_EQ(static_cast<size_t>(retried.solves), o.path.size());  // nothing evaluated twice
  // Resumed after a few rounds: the same brackets, no solve repeated.
  Toy part;
  part.seed_reach = 0.5;
  part.Run(f, 9);
  Toy resumed = part;
  const FrontierOutcome r = resumed.Run(f);
  EXPECT_EQ(resumed.solves, retried.solves);
  for (size_t i = 0; i < o.points.size(); ++i) {
    EXPECT_EQ(o.points[i].feasible, r.points[i].feasible);
    EXPECT_EQ(o.points[i].other, r.points[i].other);
  }
  // Marched out from the expected-feasible end instead (footprints): the
  // same classified brackets, no probe beyond the seed reach of a solved
  // one, in fewer evaluations.
  f.march = true;
  f.march_max_step = 0.4;
  Toy marched;
  marched.seed_reach = 0.5;
  const FrontierOutcome m = marched.Run(f);
  ASSERT_TRUE(m.Finished());
  for (size_t i = 0; i < m.points.size(); ++i) {
    const FrontierPoint& p = m.points[i];
    ASSERT_EQ(p.state, FrontierPoint::State::kBracketed) << *p.swept_value;
    EXPECT_GE(*p.feasible, Boundary(*p.swept_value));
    EXPECT_LT(*p.other, Boundary(*p.swept_value));
    EXPECT_LE(p.Width(), 0.01 + 1e-12);
    EXPECT_LT(p.evaluations, o.points[i].evaluations);
  }
  EXPECT_EQ(marched.far_seeded, 0);
  f.march = false;
  // Where the solver fails next to the boundary too, the retry changes
  // nothing but the far end: still unclassified, at the width.
  Toy band;
  band.unclassified_band = 0.2;
  for (const FrontierPoint& p : band.Run(f).points) {
    EXPECT_EQ(p.state, FrontierPoint::State::kUnclassified);
    EXPECT_LE(p.Width(), 0.01 + 1e-12);
    EXPECT_GE(*p.feasible, Boundary(*p.swept_value));
  }
}

TEST(FrontierSearch, IntervalsWithoutABoundarySaySoAndBudgetsEnd) {
  Toy toy;
  FrontierSearch f = ToyFrontier();
  f.values = {0.0};
  f.searched = {"y", 2.0, 4.0, std::nullopt, 0.01};  // feasible throughout
  const FrontierPoint all = toy.Run(f).points[0];
  EXPECT_EQ(all.state, FrontierPoint::State::kAllFeasible);
  EXPECT_EQ(*all.feasible, 2.0);  // feasible above: the far end is the lower, and the frontier below it
  f.values = {1.9};  // b = 4.61: infeasible throughout
  EXPECT_EQ(toy.Run(f).points[0].state, FrontierPoint::State::kNoneFeasible);
  f = ToyFrontier();
  f.max_evaluations = 4;
  const FrontierOutcome o = toy.Run(f);
  for (const FrontierPoint& p : o.points) {
    EXPECT_EQ(p.state, FrontierPoint::State::kBudget);
    EXPECT_EQ(p.evaluations, 4);
  }
}

TEST(FrontierSearch, AResumedFrontierSolvesNothingTwiceAndEndsTheSame) {
  const FrontierSearch f = ToyFrontier();
  Toy whole;
  const FrontierOutcome a = whole.Run(f);
  Toy part;
  part.Run(f, 4);
  Toy resumed;
  resumed.store = part.store;
  resumed.solves = part.solves;
  const FrontierOutcome b = resumed.Run(f);
  EXPECT_EQ(resumed.solves, whole.solves);
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].feasible, b.points[i].feasible);
    EXPECT_EQ(a.points[i].other, b.points[i].other);
  }
}

TEST(FrontierSearch, BadDefinitionsAreRefused) {
  FrontierSearch f = ToyFrontier();
  std::string why;
  f.searched.max = -1;
  EXPECT_FALSE(f.IsValid(&why));
  EXPECT_NE(why.find("searched.y.max"), std::string::npos) << why;
  f = ToyFrontier();
  f.swept = f.searched.name;
  EXPECT_FALSE(f.IsValid(&why));
  f = ToyFrontier();
  f.values.clear();
  EXPECT_FALSE(f.IsValid(&why));
  EXPECT_NE(why.find("over"), std::string::npos);
}

}  // namespace
}  // namespace cavopt::design
