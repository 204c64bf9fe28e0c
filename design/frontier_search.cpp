#include "design/frontier_search.hpp"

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
    const Evaluation* b = Evaluate(second);
    if (!b) return p_;
    const bool fa = Solved(a), fb = Solved(b);
    if (fa == fb) {
      p_.state = fa ? FrontierPoint::State::kAllFeasible : FrontierPoint::State::kNoneFeasible;
      if (fa) Feasible(second, b);  // the frontier lies beyond the far end
      return p_;
    }
    Feasible(fa ? first : second, fa ? a : b);
    Other(fa ? second : first, fa ? b : a);
    while (std::fabs(*p_.feasible - *p_.other) > s_.searched.Tolerance()) {
      if (p_.evaluations >= s_.max_evaluations) {
        p_.state = FrontierPoint::State::kBudget;
        return p_;
      }
      const double m = 0.5 * (*p_.feasible + *p_.other);
      const Evaluation* e = Evaluate(m);
      if (!e) return p_;
      if (Solved(e)) Feasible(m, e);
      else Other(m, e);
    }
    p_.state = p_.other_result == Evaluation::Result::kInfeasible ? FrontierPoint::State::kBracketed
                                                                  : FrontierPoint::State::kUnclassified;
    return p_;
  }

 private:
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
