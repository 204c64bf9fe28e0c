// The optimizing search on problems with known answers (issue 36): the same
// replay code the CAV's searches run, with analytic evaluations in place of
// solves, so the answers, the solve counts and the resumption are exact.
#include "design/optimize_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace cavopt::design {
namespace {

// min J = (x - 1)^2 + (y - 2)^2 subject to g = x + y <= 2 over [-3, 3]^2:
// the optimum is (0.5, 1.5) with J = 0.5. J carries its gradient (as the
// certificate's dJ/dp does), g does not (finite differences).
struct Toy {
  std::map<Point, Evaluation> store;
  int solves = 0;
  // Points whose evaluation fails (a solve that did not converge).
  std::function<bool(const Point&)> fails = [](const Point&) { return false; };

  Evaluation Solve(const Point& p) {
    ++solves;
    Evaluation e;
    e.id = solves;
    if (fails(p)) {
      e.result = Evaluation::Result::kFailed;
      e.reason = "max_iterations";
      return e;
    }
    e.result = Evaluation::Result::kSolved;
    const double x = p[0], y = p[1];
    e.outputs["J"] = (x - 1) * (x - 1) + (y - 2) * (y - 2);
    e.outputs["g"] = x + y;
    e.gradients["J"] = {2 * (x - 1), 2 * (y - 2)};
    return e;
  }
  EvaluationLookup Lookup() const {
    return [this](const Point& p) -> const Evaluation* {
      const auto it = store.find(p);
      return it == store.end() ? nullptr : &it->second;
    };
  }
  // Replays and solves what is missing until the search ends, or for at
  // most `rounds` rounds; every point is solved once.
  OptimizeOutcome Run(const OptimizeSearch& s, int rounds = 1000) {
    OptimizeOutcome o = ReplayOptimize(s, Lookup());
    for (int r = 0; r < rounds && o.state == OptimizeOutcome::State::kRunning; ++r) {
      for (const Point& p : o.missing) {
        EXPECT_EQ(store.count(p), 0u) << "asked twice for a point it has";
        store.emplace(p, Solve(p));
      }
      o = ReplayOptimize(s, Lookup());
    }
    return o;
  }
};

OptimizeSearch ToySearch(const std::string& algorithm) {
  OptimizeSearch s;
  s.algorithm = algorithm;
  s.variables = {{"x", -3, 3, 2.0, 1e-6}, {"y", -3, 3, -1.0, 1e-6}};
  s.objective = "J";
  s.constraints = {{"g", Comparison::kAtMost, 2.0}};
  s.constraint_tolerance = 1e-6;
  s.max_evaluations = 300;
  std::string why;
  EXPECT_TRUE(s.IsValid(&why)) << why;
  return s;
}

void ExpectTheToysOptimum(const OptimizeOutcome& o, double tolerance) {
  ASSERT_EQ(o.state, OptimizeOutcome::State::kFinished) << o.reason;
  const SearchStep* best = o.Best();
  ASSERT_NE(best, nullptr);
  EXPECT_NEAR(best->x[0], 0.5, tolerance);
  EXPECT_NEAR(best->x[1], 1.5, tolerance);
  EXPECT_NEAR(*best->objective, 0.5, 10 * tolerance);
  EXPECT_LE(best->constraints[0], 2.0 + 2e-6);
}

TEST(OptimizeSearch, SlsqpFindsTheConstrainedOptimumWithDifferencesForTheConstraint) {
  Toy toy;
  const OptimizeOutcome o = toy.Run(ToySearch("LD_SLSQP"));
  ExpectTheToysOptimum(o, 1e-4);
  // Each evaluation solves its point and one difference point per variable.
  int differences = 0;
  for (const SearchStep& s : o.path) differences += s.difference;
  EXPECT_GT(differences, 0);
  EXPECT_EQ(static_cast<size_t>(toy.solves), toy.store.size());
}

TEST(OptimizeSearch, CobylaAndMmaFindTheSameOptimum) {
  Toy cobyla, mma;
  const OptimizeOutcome a = cobyla.Run(ToySearch("LN_COBYLA"));
  ExpectTheToysOptimum(a, 1e-3);
  const OptimizeOutcome b = mma.Run(ToySearch("LD_MMA"));
  ExpectTheToysOptimum(b, 1e-3);
}

TEST(OptimizeSearch, AnObjectiveThatIsAVariableNeedsNoSolveForItsGradient) {
  // The smallest x with J(x) = (x - 3)^2 <= 1 over [0, 5]: x = 2.
  Toy toy;
  OptimizeSearch s;
  s.variables = {{"x", 0, 5, 4.5, 1e-7}};
  s.objective = "x";
  s.constraints = {{"J", Comparison::kAtMost, 1.0}};
  s.constraint_tolerance = 1e-8;
  std::string why;
  ASSERT_TRUE(s.IsValid(&why)) << why;
  toy.store.clear();
  struct OneD {
    static Evaluation At(double x, int id) {
      Evaluation e;
      e.id = id;
      e.result = Evaluation::Result::kSolved;
      e.outputs["J"] = (x - 3) * (x - 3);
      e.gradients["J"] = {2 * (x - 3)};
      return e;
    }
  };
  OptimizeOutcome o = ReplayOptimize(s, toy.Lookup());
  while (o.state == OptimizeOutcome::State::kRunning) {
    for (const Point& p : o.missing) toy.store.emplace(p, OneD::At(p[0], ++toy.solves));
    o = ReplayOptimize(s, toy.Lookup());
  }
  ASSERT_EQ(o.state, OptimizeOutcome::State::kFinished);
  ASSERT_NE(o.Best(), nullptr);
  EXPECT_NEAR(o.Best()->x[0], 2.0, 1e-6);
  for (const SearchStep& p : o.path) EXPECT_FALSE(p.difference);  // J's gradient is its own
  EXPECT_LE(toy.solves, o.evaluations);  // SLSQP may ask for a point twice; it is solved once
}

TEST(OptimizeSearch, AnInterruptedSearchResumesOnTheSamePathSolvingNothingTwice) {
  const OptimizeSearch s = ToySearch("LD_SLSQP");
  Toy whole;
  const OptimizeOutcome uninterrupted = whole.Run(s);
  // Stopped after 3 rounds, then resumed from what was stored alone.
  Toy part;
  ASSERT_EQ(part.Run(s, 3).state, OptimizeOutcome::State::kRunning);
  Toy resumed;
  resumed.store = part.store;
  resumed.solves = part.solves;
  const OptimizeOutcome o = resumed.Run(s);
  EXPECT_EQ(resumed.solves, whole.solves);
  ASSERT_EQ(o.path.size(), uninterrupted.path.size());
  for (size_t i = 0; i < o.path.size(); ++i) EXPECT_EQ(o.path[i].x, uninterrupted.path[i].x) << i;
  EXPECT_EQ(o.Best()->x, uninterrupted.Best()->x);
}

TEST(OptimizeSearch, AFailedEvaluationStopsTheSearchAndSaysWhich) {
  Toy toy;
  toy.fails = [](const Point& p) { return p[0] < 1.0 && p[1] > 0.0; };
  const OptimizeOutcome o = toy.Run(ToySearch("LD_SLSQP"));
  EXPECT_EQ(o.state, OptimizeOutcome::State::kStopped);
  EXPECT_EQ(o.nlopt_result, "FORCED_STOP");
  EXPECT_NE(o.reason.find("failed: max_iterations"), std::string::npos) << o.reason;
  // The best so far is still a feasible evaluation, outside the failing region.
  if (const SearchStep* b = o.Best()) {
    EXPECT_FALSE(b->x[0] < 1.0 && b->x[1] > 0.0);
  }
}

TEST(OptimizeSearch, BadDefinitionsAreRefusedNamingTheField) {
  auto why_of = [](OptimizeSearch s) {
    std::string why;
    EXPECT_FALSE(s.IsValid(&why));
    return why;
  };
  OptimizeSearch s = ToySearch("LD_SLSQP");
  s.algorithm = "LD_NOSUCH";
  EXPECT_NE(why_of(s).find("algorithm: NLopt has no algorithm \"LD_NOSUCH\""), std::string::npos);
  s = ToySearch("LD_SLSQP");
  s.algorithm = "LN_BOBYQA";  // no constraints
  EXPECT_NE(why_of(s).find("takes no inequality constraints"), std::string::npos);
  s = ToySearch("LD_SLSQP");
  s.variables[1].start = 7.0;
  EXPECT_NE(why_of(s).find("variables.y.start: must lie in [min, max]"), std::string::npos);
  s = ToySearch("LD_SLSQP");
  s.variables[0].max = -4;
  EXPECT_NE(why_of(s).find("variables.x.max: must be above min"), std::string::npos);
  s = ToySearch("LD_SLSQP");
  s.max_evaluations = 0;
  EXPECT_NE(why_of(s).find("max_evaluations"), std::string::npos);
}

TEST(OutputConstraint, ParsesBothComparisonsAndRefusesOtherText) {
  OutputConstraint c;
  std::string why;
  ASSERT_TRUE(OutputConstraint::Parse("J <= 0.01", &c, &why));
  EXPECT_EQ(c.output, "J");
  EXPECT_EQ(c.op, Comparison::kAtMost);
  EXPECT_DOUBLE_EQ(c.bound, 0.01);
  ASSERT_TRUE(OutputConstraint::Parse("alpha_max_deg>=20", &c, &why));
  EXPECT_EQ(c.output, "alpha_max_deg");
  EXPECT_EQ(c.op, Comparison::kAtLeast);
  EXPECT_DOUBLE_EQ(c.Excess(19.0), 1.0);
  EXPECT_FALSE(OutputConstraint::Parse("J < 0.01", &c, &why));
  EXPECT_FALSE(OutputConstraint::Parse("J <= small", &c, &why));
  EXPECT_NE(why.find("output <= number"), std::string::npos);
}

}  // namespace
}  // namespace cavopt::design
