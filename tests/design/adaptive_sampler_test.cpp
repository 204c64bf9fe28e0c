// The adaptive curve sampler (issue 38) on toys whose kinks, bends and ends
// are known: the points it inserts cluster where they must, the Hermite
// interpolant through them meets the tolerance, and the sweep is a function
// of its evaluations (the same points whatever order they are solved in).
#include "design/adaptive_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>

namespace cavopt::design {
namespace {

// A toy curve: J(x), dJ/dx, the bounds that hold, or no solution.
struct Toy {
  std::function<double(double)> f, df;
  std::function<std::vector<std::string>(double)> active = [](double) { return std::vector<std::string>{}; };
  std::function<bool(double)> solves = [](double) { return true; };
};

Evaluation Evaluate(const Toy& t, double x, int64_t id) {
  Evaluation e;
  e.id = id;
  if (!t.solves(x)) {
    e.result = Evaluation::Result::kInfeasible;
    return e;
  }
  e.result = Evaluation::Result::kSolved;
  e.outputs["J"] = t.f(x);
  e.gradients["J"] = {t.df(x)};
  e.active = t.active(x);
  return e;
}

// Runs the sweep to its end, solving each round's missing points; `batch`
// of them per call at most (1: one at a time, as a resumed run might).
AdaptiveOutcome RunToEnd(const AdaptiveSweep& s, const Toy& t, size_t batch = 1000, int* calls = nullptr) {
  std::map<double, Evaluation> solved;
  const EvaluationLookup lookup = [&](const Point& x) -> const Evaluation* {
    const auto it = solved.find(x.at(0));
    return it == solved.end() ? nullptr : &it->second;
  };
  for (int call = 1;; ++call) {
    AdaptiveOutcome o = ReplayAdaptive(s, lookup);
    if (calls) *calls = call;
    if (o.Finished()) return o;
    for (size_t i = 0; i < o.missing.size() && i < batch; ++i) {
      const double x = o.missing[o.missing.size() - 1 - i].at(0);  // from the top: order must not matter
      solved.emplace(x, Evaluate(t, x, static_cast<int64_t>(solved.size() + 1)));
    }
  }
}

// A smooth bend at x = 3 (a tanh step 0.4 wide) and a kink at x = 7.3,
// where a bound starts to hold and the slope jumps by 0.8.
constexpr double kKink = 7.3;
Toy BendAndKink() {
  Toy t;
  t.f = [](double x) { return 2.0 + std::tanh((x - 3.0) / 0.4) + 0.8 * std::max(0.0, x - kKink); };
  t.df = [](double x) {
    const double c = std::cosh((x - 3.0) / 0.4);
    return 1.0 / (0.4 * c * c) + (x > kKink ? 0.8 : 0.0);
  };
  t.active = [](double x) { return x > kKink ? std::vector<std::string>{"bound"} : std::vector<std::string>{}; };
  return t;
}

AdaptiveSweep Sweep010() {
  AdaptiveSweep s;
  s.parameter.name = "x";
  s.parameter.min = 0;
  s.parameter.max = 10;
  s.start_points = 5;
  s.tolerance = 1e-3;
  s.resolution = 0.01;
  s.max_evaluations = 200;
  return s;
}

int CountIn(const AdaptiveOutcome& o, double lo, double hi) {
  int n = 0;
  for (const SearchStep& p : o.path) n += p.x[0] >= lo && p.x[0] <= hi;
  return n;
}

// The largest |H - J| / (tolerance |J|) over a fine grid, outside [skip_lo, skip_hi].
double WorstError(const AdaptiveSweep& s, const std::vector<SearchStep>& path, const Toy& t, double skip_lo,
                  double skip_hi) {
  double worst = 0;
  for (int i = 0; i <= 4000; ++i) {
    const double x = s.parameter.min + (s.parameter.max - s.parameter.min) * i / 4000.0;
    if (x >= skip_lo && x <= skip_hi) continue;
    const std::optional<double> h = HermiteAt(s, path, x);
    EXPECT_TRUE(h.has_value()) << x;
    if (h) worst = std::max(worst, std::fabs(*h - t.f(x)) / (s.tolerance * std::fabs(t.f(x))));
  }
  return worst;
}

TEST(AdaptiveSampler, InsertedPointsClusterAtTheBendAndTheKinkAndMeetTheTolerance) {
  const AdaptiveSweep s = Sweep010();
  const Toy t = BendAndKink();
  const AdaptiveOutcome o = RunToEnd(s, t);
  ASSERT_EQ(o.state, AdaptiveOutcome::State::kResolved);
  const int n = static_cast<int>(o.path.size());
  EXPECT_LT(n, 120);
  EXPECT_GT(o.rounds, 3);
  // The kink: one breakpoint, bracketing 7.3 to the resolution.
  ASSERT_EQ(o.breakpoints.size(), 1u);
  const Breakpoint& b = o.breakpoints[0];
  EXPECT_EQ(b.kind, Breakpoint::Kind::kActiveSet);
  EXPECT_LE(b.lo, kKink);
  EXPECT_GE(b.hi, kKink);
  EXPECT_LE(b.Width(), 0.01 * (1 + 1e-9));
  EXPECT_TRUE(b.resolved);
  EXPECT_EQ(b.added, std::vector<std::string>{"bound"});
  EXPECT_TRUE(b.removed.empty());
  // Dense where the curve bends or kinks, sparse where it is flat or straight.
  const int bend = CountIn(o, 2.2, 3.8), flat = CountIn(o, 4.5, 6.1), kink = CountIn(o, 7.0, 7.6),
            straight = CountIn(o, 8.0, 9.6);
  EXPECT_GT(bend, 3 * flat) << bend << " " << flat;
  EXPECT_GT(kink, 2 * straight) << kink << " " << straight;
  EXPECT_LE(straight, 2);  // the kink's straight continuation needs no points
  // The Hermite interpolant meets the tolerance everywhere but inside the
  // kink's bracket (where no smooth interpolant can).
  EXPECT_LE(WorstError(s, o.path, t, b.lo, b.hi), 1.0);
  EXPECT_LE(o.worst_ratio, 1.0);

  // A uniform grid of as many points does not.
  std::vector<SearchStep> uniform;
  for (int i = 0; i < n; ++i) {
    const double x = 10.0 * i / (n - 1);
    SearchStep p;
    p.x = {x};
    p.objective = t.f(x);
    p.gradient = {t.df(x)};
    uniform.push_back(p);
  }
  EXPECT_GT(WorstError(s, uniform, t, 0, -1), 1.0);
}

TEST(AdaptiveSampler, TheSamePointsWhateverOrderTheyAreSolvedIn) {
  const AdaptiveSweep s = Sweep010();
  const Toy t = BendAndKink();
  int all_calls = 0, one_calls = 0;
  const AdaptiveOutcome all = RunToEnd(s, t, 1000, &all_calls);
  const AdaptiveOutcome one = RunToEnd(s, t, 1, &one_calls);
  ASSERT_EQ(all.path.size(), one.path.size());
  for (size_t i = 0; i < all.path.size(); ++i) {
    EXPECT_EQ(all.path[i].x, one.path[i].x);
    EXPECT_EQ(all.path[i].evaluation, one.path[i].evaluation);  // the order asked is the replay's
  }
  EXPECT_EQ(all_calls, all.rounds + 2);  // one call per round and the last that finds nothing
  EXPECT_GT(one_calls, all_calls);
}

TEST(AdaptiveSampler, TheEndOfTheFeasibleRangeIsBracketedToTheResolution) {
  AdaptiveSweep s = Sweep010();
  s.resolution = 0.05;
  Toy t;
  t.f = [](double x) { return 1.0 + 0.1 * x * x; };
  t.df = [](double x) { return 0.2 * x; };
  t.solves = [](double x) { return x > 1.7; };
  const AdaptiveOutcome o = RunToEnd(s, t);
  ASSERT_EQ(o.state, AdaptiveOutcome::State::kResolved);
  ASSERT_EQ(o.breakpoints.size(), 1u);
  const Breakpoint& b = o.breakpoints[0];
  EXPECT_EQ(b.kind, Breakpoint::Kind::kFeasibility);
  EXPECT_FALSE(b.solved_below);
  EXPECT_EQ(b.other, Evaluation::Result::kInfeasible);
  EXPECT_LE(b.lo, 1.7);
  EXPECT_GT(b.hi, 1.7);
  EXPECT_LE(b.Width(), 0.05 * (1 + 1e-9));
  // Nothing is spent between two failures: below the bisection's first
  // point (1.25, the middle of the first interval) only the start at 0.
  EXPECT_EQ(CountIn(o, 0, 1.2), 1);
}

// Two optima: beyond 4.2 the cases land on a family 0.3 lower, with the
// same tangents. No interpolant bridges the step; it is bisected to the
// resolution and kept as a jump.
TEST(AdaptiveSampler, AJumpBetweenOptimaIsBracketedAndKept) {
  AdaptiveSweep s = Sweep010();
  s.resolution = 0.02;
  Toy t;
  t.f = [](double x) { return 1.0 + 0.05 * x * x - (x > 4.2 ? 0.3 : 0.0); };
  t.df = [](double x) { return 0.1 * x; };
  const AdaptiveOutcome o = RunToEnd(s, t);
  ASSERT_EQ(o.state, AdaptiveOutcome::State::kResolved);
  ASSERT_EQ(o.breakpoints.size(), 1u);
  const Breakpoint& b = o.breakpoints[0];
  EXPECT_EQ(b.kind, Breakpoint::Kind::kJump);
  EXPECT_LE(b.lo, 4.2);
  EXPECT_GT(b.hi, 4.2);
  EXPECT_TRUE(b.resolved);
  EXPECT_GT(o.worst_ratio, 1.0);  // the jump's interval is never resolved
}

TEST(AdaptiveSampler, AShortBudgetStopsAtItWithTheWorstIntervalsSplitFirst) {
  AdaptiveSweep s = Sweep010();
  s.max_evaluations = 12;
  const AdaptiveOutcome o = RunToEnd(s, BendAndKink());
  EXPECT_EQ(o.state, AdaptiveOutcome::State::kBudget);
  EXPECT_EQ(o.path.size(), 12u);
  EXPECT_TRUE(o.missing.empty());
  EXPECT_GE(CountIn(o, 2.0, 4.0), 3);  // the bend was served first
}

TEST(AdaptiveSampler, ALogSweepSplitsGeometricallyAndMeetsTheTolerance) {
  AdaptiveSweep s;
  s.parameter.name = "k";
  s.parameter.min = 1e-3;
  s.parameter.max = 10;
  s.log_scale = true;
  s.tolerance = 1e-3;
  s.max_evaluations = 200;
  // J = sqrt(1 + k): flat over the low decades, bending near k = 1.
  Toy t;
  t.f = [](double k) { return std::sqrt(1 + k); };
  t.df = [](double k) { return 0.5 / std::sqrt(1 + k); };
  const AdaptiveOutcome o = RunToEnd(s, t);
  ASSERT_EQ(o.state, AdaptiveOutcome::State::kResolved);
  EXPECT_DOUBLE_EQ(o.path.front().x[0], 1e-3);
  EXPECT_DOUBLE_EQ(o.path.back().x[0], 10.0);
  EXPECT_GT(CountIn(o, 0.1, 10), 2 * CountIn(o, 1e-3, 0.01));
  double worst = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double k = std::pow(10.0, -3 + 4.0 * i / 2000);
    worst = std::max(worst, std::fabs(*HermiteAt(s, o.path, k) - t.f(k)) / (1e-3 * t.f(k)));
  }
  EXPECT_LE(worst, 1.0);
}

TEST(AdaptiveSampler, AMalformedSweepSaysWhichField) {
  auto why = [](AdaptiveSweep s) {
    std::string w;
    EXPECT_FALSE(s.IsValid(&w));
    return w.substr(0, w.find(':'));
  };
  AdaptiveSweep s = Sweep010();
  std::string w;
  EXPECT_TRUE(s.IsValid(&w)) << w;
  AdaptiveSweep bad = s;
  bad.parameter.max = 0;
  EXPECT_EQ(why(bad), "parameter.x");
  bad = s;
  bad.tolerance = 0;
  EXPECT_EQ(why(bad), "tolerance");
  bad = s;
  bad.max_evaluations = 1;
  EXPECT_EQ(why(bad), "max_evaluations");
  bad = s;
  bad.start_points = 1;
  EXPECT_EQ(why(bad), "start_points");
  bad = s;
  bad.resolution = 20;
  EXPECT_EQ(why(bad), "resolution");
  bad = s;
  bad.log_scale = true;  // min 0
  EXPECT_EQ(why(bad), "scale");
}

}  // namespace
}  // namespace cavopt::design
