#include "design/frontier_search.hpp"

#include <algorithm>
#include <cmath>

namespace cavopt::design {

std::vector<std::string> FrontierSearch::Names() const {
  if (swept.empty()) return {searched.name};
  return {swept, searched.name};
}

Point FrontierSearch::At(std::optional<double> swept_value, double searched_value) const {
  if (!swept_value) return {searched_value};
  return {*swept_value, searched_value};
}

bool FrontierSearch::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (searched.name.empty()) return fail("searched: a frontier needs a searched parameter");
  std::string w;
  if (!searched.IsValid(&w)) return fail("searched." + w);
  if (!swept.empty() && values.empty()) return fail("over: the swept parameter needs a list of values");
  if (swept == searched.name) return fail("over: the swept parameter cannot be the searched one");
  for (double v : values)
    if (!std::isfinite(v)) return fail("over: every value must be a finite number");
  if (!(max_evaluations >= 3 && max_evaluations <= 200))
    return fail("max_evaluations: must be in [3, 200], is " + std::to_string(max_evaluations));
  return true;
}

const char* ToString(FrontierPoint::State s) {
  switch (s) {
    case FrontierPoint::State::kRunning: return "running";
    case FrontierPoint::State::kBracketed: return "bracketed";
    case FrontierPoint::State::kUnclassified: return "unclassified";
    case FrontierPoint::State::kAllFeasible: return "all_feasible";
    case FrontierPoint::State::kNoneFeasible: return "none_feasible";
    case FrontierPoint::State::kBudget: return "budget";
  }
  return "unknown";
}

namespace {

// One frontier point's bisection walked through the stored evaluations.
class Walk {
 public:
  Walk(const FrontierSearch& s, std::optional<double> v, const EvaluationLookup& lookup,
       FrontierOutcome* out)
      : s_(s), lookup_(lookup), out_(out) {
    p_.swept_value = v;
  }

  FrontierPoint Run() {
    const double first = s_.feasible_above ? s_.searched.max : s_.searched.min;
    const double second = s_.feasible_above ? s_.searched.min : s_.searched.max;
    const Evaluation* a = Evaluate(first);
    if (!a) return p_;
    if (s_.march) {
      if (!Solved(a)) {
        p_.state = FrontierPoint::State::kNoneFeasible;
        return p_;
      }
      Feasible(first, a);
      if (!March(second > first ? 1.0 : -1.0, s_.searched.Tolerance())) return p_;
    } else if (!BothEnds(first, second, a)) {
      return p_;
    }
    for (;;) {
      if (!Bisect()) return p_;
      if (!s_.retry_failed_end || p_.other_result == Evaluation::Result::kInfeasible) break;
      // The far end failed: once more from next to the feasible end.
      const double dir = *p_.other > *p_.feasible ? 1.0 : -1.0;
      double y = Clamp(*p_.feasible + dir * s_.searched.Tolerance());
      // A far end one tolerance away (a march's first failed step) is
      // where the retry would be: the retry is its midpoint then.
      if (std::fabs(y - *p_.other) <= 1e-9 * s_.searched.Tolerance()) y = 0.5 * (*p_.feasible + *p_.other);
      if (p_.evaluations >= s_.max_evaluations) break;
      const Probed retry = Probe(y);
      if (retry == Probed::kMissing) return p_;
      if (retry == Probed::kNot) break;
      // Reachable: march on until a step is not reached.
      if (!March(dir, 2.0 * s_.searched.Tolerance())) return p_;
    }
    p_.state = p_.other_result == Evaluation::Result::kInfeasible ? FrontierPoint::State::kBracketed
                                                                  : FrontierPoint::State::kUnclassified;
    return p_;
  }

 private:
  // The evaluation at y moves the bracket's end it belongs to.
  enum class Probed { kMissing, kReached, kNot };
  Probed Probe(double y) {
    const Evaluation* e = Evaluate(y);
    if (!e) return Probed::kMissing;
    if (Solved(e)) {
      Feasible(y, e);
      return Probed::kReached;
    }
    Other(y, e);
    return Probed::kNot;
  }
  // The far end after the first (`a`): true with the bracket set; false
  // when both ends are alike (the state says which) or one is missing.
  bool BothEnds(double first, double second, const Evaluation* a) {
    const Evaluation* b = Evaluate(second);
    if (!b) return false;
    const bool fa = Solved(a), fb = Solved(b);
    if (fa == fb) {
      p_.state = fa ? FrontierPoint::State::kAllFeasible : FrontierPoint::State::kNoneFeasible;
      if (fa) Feasible(second, b);  // the frontier lies beyond the far end
      return false;
    }
    Feasible(fa ? first : second, fa ? a : b);
    Other(fa ? second : first, fa ? b : a);
    return true;
  }
  // Steps out from the feasible end towards `dir`, the step doubling from
  // `step` (at most march_max_step), each from the last reached: true once a
  // step is not reached (the bracket set); false when one is missing, the
  // budget ended it (kBudget) or the interval's end was reached (kAllFeasible).
  bool March(double dir, double step) {
    const double end = dir > 0 ? s_.searched.max : s_.searched.min;
    for (;; step *= 2.0) {
      if (s_.march_max_step > 0) step = std::min(step, s_.march_max_step);
      if (OverBudget()) return false;
      const double z = Clamp(*p_.feasible + dir * step);
      const Probed q = Probe(z);
      if (q == Probed::kMissing) return false;
      if (q == Probed::kNot) return true;
      if (z == end) {  // the frontier lies beyond
        p_.state = FrontierPoint::State::kAllFeasible;
        return false;
      }
    }
  }
  // Halves the bracket to the width; false when it must wait (an evaluation
  // missing) or the budget ended it (state kBudget).
  bool Bisect() {
    while (std::fabs(*p_.feasible - *p_.other) > s_.searched.Tolerance()) {
      if (OverBudget()) return false;
      if (Probe(0.5 * (*p_.feasible + *p_.other)) == Probed::kMissing) return false;
    }
    return true;
  }
  bool OverBudget() {
    if (p_.evaluations < s_.max_evaluations) return false;
    p_.state = FrontierPoint::State::kBudget;
    return true;
  }
  double Clamp(double y) const { return std::clamp(y, s_.searched.min, s_.searched.max); }
  static bool Solved(const Evaluation* e) { return e->result == Evaluation::Result::kSolved; }
  void Feasible(double y, const Evaluation* e) {
    p_.feasible = y;
    p_.feasible_id = e->id;
  }
  void Other(double y, const Evaluation* e) {
    p_.other = y;
    p_.other_id = e->id;
    p_.other_result = e->result;
  }
  // The stored evaluation at the searched value y (null: missing, noted).
  const Evaluation* Evaluate(double y) {
    const Point x = s_.At(p_.swept_value, y);
    const Evaluation* e = lookup_(x);
    if (!e) {
      out_->missing.push_back(x);
      return nullptr;
    }
    SearchStep step;
    step.evaluation = ++p_.evaluations;
    step.x = x;
    step.result = e->result;
    step.feasible = Solved(e);
    step.id = e->id;
    out_->path.push_back(step);
    return e;
  }

  const FrontierSearch& s_;
  const EvaluationLookup& lookup_;
  FrontierOutcome* out_;
  FrontierPoint p_;
};

}  // namespace

FrontierOutcome ReplayFrontier(const FrontierSearch& s, const EvaluationLookup& lookup) {
  FrontierOutcome out;
  std::vector<std::optional<double>> values;
  if (s.swept.empty()) values.push_back(std::nullopt);
  for (double v : s.values) values.push_back(v);
  for (const std::optional<double>& v : values) out.points.push_back(Walk(s, v, lookup, &out).Run());
  return out;
}

}  // namespace cavopt::design
