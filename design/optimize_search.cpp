#include "design/optimize_search.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

namespace cavopt::design {

namespace {

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using Opt = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

bool HasAlgorithm(const std::string& name, nlopt_algorithm* a) {
  const int code = static_cast<int>(nlopt_algorithm_from_string(name.c_str()));
  if (code < 0 || code >= NLOPT_NUM_ALGORITHMS) return false;
  *a = static_cast<nlopt_algorithm>(code);
  return true;
}

bool IsVariable(const OptimizeSearch& s, const std::string& name, size_t* index = nullptr) {
  for (size_t i = 0; i < s.variables.size(); ++i)
    if (s.variables[i].name == name) {
      if (index) *index = i;
      return true;
    }
  return false;
}

// An output's value at x: a variable's own value, or the evaluation's.
std::optional<double> ValueOf(const OptimizeSearch& s, const Evaluation& e, const Point& x,
                              const std::string& name) {
  size_t i = 0;
  if (IsVariable(s, name, &i)) return x[i];
  const auto it = e.outputs.find(name);
  if (it == e.outputs.end() || !std::isfinite(it->second)) return std::nullopt;
  return it->second;
}

// The outputs the search reads: the objective, then each constraint's.
std::vector<std::string> OutputsRead(const OptimizeSearch& s) {
  std::vector<std::string> names = {s.objective};
  for (const OutputConstraint& c : s.constraints) names.push_back(c.output);
  return names;
}

// One replay of the NLopt run against the stored evaluations.
class Replay {
 public:
  Replay(const OptimizeSearch& s, const EvaluationLookup& lookup, OptimizeOutcome* out)
      : s_(s), lookup_(lookup), out_(out) {}

  Point ToX(const double* u) const {
    Point x(s_.variables.size());
    for (size_t i = 0; i < x.size(); ++i) {
      const SearchVariable& v = s_.variables[i];
      x[i] = std::clamp(v.min + u[i] * v.Range(), v.min, v.max);
    }
    return x;
  }
  bool NeedsDifferences() const {
    if (!s_.UsesGradients()) return false;
    for (const std::string& name : OutputsRead(s_)) {
      if (IsVariable(s_, name)) continue;
      if (name != "J") return true;  // only J has a gradient of its own (the certificate's)
    }
    return false;
  }
  Point DifferencePoint(const Point& x, size_t i) const {
    const SearchVariable& v = s_.variables[i];
    const double h = s_.difference_step * v.Range();
    Point p = x;
    p[i] = x[i] + h <= v.max ? x[i] + h : x[i] - h;
    return p;
  }

  // The evaluations at x (and its difference points when gradients are
  // asked for); false after noting what is missing or what failed.
  bool Gather(const Point& x, bool with_gradient, const Evaluation** at,
              std::vector<const Evaluation*>* differences) {
    bool complete = true;
    *at = lookup_(x);
    if (!*at) complete = Missing(x);
    differences->clear();
    if (with_gradient && NeedsDifferences())
      for (size_t i = 0; i < x.size(); ++i) {
        const Point p = DifferencePoint(x, i);
        const Evaluation* e = lookup_(p);
        if (!e) complete = Missing(p);
        differences->push_back(e);
      }
    return complete;
  }

  // d(output)/dx at x: the variable's unit vector, the evaluation's own
  // gradient, or forward differences.
  bool Gradient(const std::string& name, const Point& x, const Evaluation& at,
                const std::vector<const Evaluation*>& differences, std::vector<double>* g) const {
    g->assign(x.size(), 0.0);
    size_t k = 0;
    if (IsVariable(s_, name, &k)) {
      (*g)[k] = 1.0;
      return true;
    }
    if (const auto it = at.gradients.find(name); it != at.gradients.end() && !NeedsDifferences()) {
      *g = it->second;
      return g->size() == x.size();
    }
    const std::optional<double> f0 = ValueOf(s_, at, x, name);
    for (size_t i = 0; i < x.size(); ++i) {
      const Point p = DifferencePoint(x, i);
      if (i >= differences.size() || !differences[i] ||
          differences[i]->result != Evaluation::Result::kSolved)
        return false;
      const std::optional<double> f1 = ValueOf(s_, *differences[i], p, name);
      if (!f0 || !f1) return false;
      (*g)[i] = (*f1 - *f0) / (p[i] - x[i]);
    }
    return true;
  }

  double Objective(const double* u, double* grad) {
    if (halted_) return 0.0;  // NLopt may call once more before it sees the stop
    const Point x = ToX(u);
    const Evaluation* at = nullptr;
    std::vector<const Evaluation*> diffs;
    if (!Gather(x, grad != nullptr, &at, &diffs)) return Halt();
    SearchStep step;
    step.evaluation = ++out_->evaluations;
    step.x = x;
    step.result = at->result;
    step.id = at->id;
    step.objective = ValueOf(s_, *at, x, s_.objective);
    bool feasible = at->result == Evaluation::Result::kSolved && step.objective.has_value();
    for (const OutputConstraint& c : s_.constraints) {
      const std::optional<double> v = ValueOf(s_, *at, x, c.output);
      step.constraints.push_back(v.value_or(NAN));
      feasible = feasible && v && c.Excess(*v) <= Tolerance(c);
    }
    step.feasible = feasible;
    if (grad && at->result == Evaluation::Result::kSolved &&
        !Gradient(s_.objective, x, *at, diffs, &step.gradient))
      step.gradient.clear();
    out_->path.push_back(step);
    for (size_t i = 0; i < diffs.size(); ++i) {
      SearchStep d;
      d.x = DifferencePoint(x, i);
      d.difference = true;
      d.result = diffs[i]->result;
      d.id = diffs[i]->id;
      d.objective = ValueOf(s_, *diffs[i], d.x, s_.objective);
      out_->path.push_back(d);
    }
    if (at->result != Evaluation::Result::kSolved || !step.objective)
      return Fail("evaluation " + std::to_string(step.evaluation) + " (case " + std::to_string(at->id) +
                  ") " + ToString(at->result) + (at->reason.empty() ? "" : ": " + at->reason));
    if (grad) {
      if (step.gradient.empty())
        return Fail("evaluation " + std::to_string(step.evaluation) + ": no gradient of " + s_.objective +
                    " (a difference point failed)");
      for (size_t i = 0; i < x.size(); ++i) grad[i] = step.gradient[i] * s_.variables[i].Range() / f_scale_;
    }
    return *step.objective / f_scale_;
  }

  double Constraint(size_t k, const double* u, double* grad) {
    if (halted_) return 0.0;
    const OutputConstraint& c = s_.constraints[k];
    const Point x = ToX(u);
    const Evaluation* at = nullptr;
    std::vector<const Evaluation*> diffs;
    if (!Gather(x, grad != nullptr, &at, &diffs)) return Halt();
    const std::optional<double> v = ValueOf(s_, *at, x, c.output);
    if (at->result != Evaluation::Result::kSolved || !v)
      return Fail("evaluation at case " + std::to_string(at->id) + ": no value of " + c.output);
    const double scale = ConstraintScale(c);
    if (grad) {
      std::vector<double> g;
      if (!Gradient(c.output, x, *at, diffs, &g))
        return Fail("no gradient of " + c.output + " at case " + std::to_string(at->id));
      const double sign = c.op == Comparison::kAtMost ? 1.0 : -1.0;
      for (size_t i = 0; i < x.size(); ++i) grad[i] = sign * g[i] * s_.variables[i].Range() / scale;
    }
    return c.Excess(*v) / scale;
  }

  double ConstraintScale(const OutputConstraint& c) const {
    return c.bound != 0 ? std::fabs(c.bound) : 1.0;
  }
  double Tolerance(const OutputConstraint& c) const {
    return s_.constraint_tolerance * ConstraintScale(c);
  }
  void SetScale(double f0) { f_scale_ = std::isfinite(f0) && f0 != 0 ? std::fabs(f0) : 1.0; }
  void SetOpt(nlopt_opt o) { opt_ = o; }
  bool Halted() const { return halted_; }

 private:
  bool Missing(const Point& x) {
    if (seen_.insert(x).second) out_->missing.push_back(x);
    return false;
  }
  double Halt() {
    halted_ = true;
    if (opt_) nlopt_force_stop(opt_);
    return 0.0;
  }
  double Fail(const std::string& reason) {
    if (out_->reason.empty()) out_->reason = reason;
    return Halt();
  }

  const OptimizeSearch& s_;
  const EvaluationLookup& lookup_;
  OptimizeOutcome* out_;
  nlopt_opt opt_ = nullptr;
  double f_scale_ = 1.0;
  bool halted_ = false;
  std::set<Point> seen_;
};

double ObjectiveFn(unsigned, const double* u, double* grad, void* data) {
  return static_cast<Replay*>(data)->Objective(u, grad);
}

struct ConstraintData {
  Replay* replay;
  size_t index;
};
double ConstraintFn(unsigned, const double* u, double* grad, void* data) {
  const auto* c = static_cast<ConstraintData*>(data);
  return c->replay->Constraint(c->index, u, grad);
}

// The start point's objective, for the scale (unscaled NLopt when it has none).
double StartObjective(const OptimizeSearch& s, const EvaluationLookup& lookup, const Point& x0) {
  const Evaluation* e = lookup(x0);
  if (!e || e->result != Evaluation::Result::kSolved) return NAN;
  return ValueOf(s, *e, x0, s.objective).value_or(NAN);
}

std::optional<size_t> BestFeasible(const OptimizeSearch& s, const std::vector<SearchStep>& path) {
  std::optional<size_t> best;
  for (size_t i = 0; i < path.size(); ++i) {
    const SearchStep& p = path[i];
    if (p.difference || !p.feasible) continue;
    const double v = *p.objective, b = best ? *path[*best].objective : 0.0;
    if (!best || (s.maximize ? v > b : v < b)) best = i;
  }
  return best;
}

}  // namespace

bool IsNloptAlgorithm(const std::string& name) {
  nlopt_algorithm a{};
  return HasAlgorithm(name, &a);
}

bool OptimizeSearch::UsesGradients() const {
  return algorithm.rfind("LD_", 0) == 0 || algorithm.rfind("GD_", 0) == 0;
}

namespace {

double Quadratic(unsigned n, const double* x, double* grad, void*) {
  double f = 0;
  for (unsigned i = 0; i < n; ++i) {
    f += (x[i] - 0.3) * (x[i] - 0.3);
    if (grad) grad[i] = 2 * (x[i] - 0.3);
  }
  return f;
}
double Below(unsigned n, const double* x, double* grad, void*) {
  if (grad) std::fill(grad, grad + n, 1.0);
  return x[0] - 2.0;
}

// Whether NLopt runs the algorithm on its own, with these many variables
// and (if asked) an inequality constraint: a short trial on a quadratic.
bool AlgorithmRuns(nlopt_algorithm a, size_t n, bool constrained, std::string* why) {
  Opt opt(nlopt_create(a, static_cast<unsigned>(n)));
  if (!opt) return false;
  nlopt_set_lower_bounds1(opt.get(), 0.0);
  nlopt_set_upper_bounds1(opt.get(), 1.0);
  nlopt_set_min_objective(opt.get(), Quadratic, nullptr);
  nlopt_set_maxeval(opt.get(), 3);
  if (constrained && nlopt_add_inequality_constraint(opt.get(), Below, nullptr, 0.0) < 0) {
    *why = "takes no inequality constraints (LD_SLSQP, LD_MMA, LD_CCSAQ, LN_COBYLA do)";
    return false;
  }
  std::vector<double> x(n, 0.5);
  double f = 0;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
  if (r == NLOPT_INVALID_ARGS) {
    *why = "does not run on its own with " + std::to_string(n) + " variable(s)" +
           (constrained ? " and constraints" : "") + " (it may need a local algorithm or more variables)";
    return false;
  }
  return true;
}

}  // namespace

bool OptimizeSearch::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  nlopt_algorithm a{};
  if (!HasAlgorithm(algorithm, &a))
    return fail("algorithm: NLopt has no algorithm \"" + algorithm + "\" (LD_SLSQP, LD_MMA, LD_CCSAQ, "
                "LN_COBYLA, LN_BOBYQA, ...)");
  if (variables.empty()) return fail("variables: a search needs at least one variable");
  std::set<std::string> names;
  for (const SearchVariable& v : variables) {
    if (!names.insert(v.name).second) return fail("variables: " + v.name + " is named twice");
    std::string w;
    if (!v.IsValid(&w)) return fail("variables." + w);
  }
  if (objective.empty()) return fail("minimize: a search needs an objective (minimize or maximize)");
  if (!(max_evaluations >= 1 && max_evaluations <= 1000))
    return fail("max_evaluations: must be in [1, 1000], is " + std::to_string(max_evaluations));
  if (!(f_tolerance >= 0 && f_tolerance < 1)) return fail("f_tolerance: must be in [0, 1)");
  if (!(constraint_tolerance > 0 && constraint_tolerance < 1))
    return fail("constraint_tolerance: must be in (0, 1)");
  if (!(difference_step > 0 && difference_step <= 0.1)) return fail("difference_step: must be in (0, 0.1]");
  std::string w;
  if (!AlgorithmRuns(a, variables.size(), !constraints.empty(), &w))
    return fail("algorithm: " + algorithm + " " + w);
  return true;
}

const char* ToString(OptimizeOutcome::State s) {
  switch (s) {
    case OptimizeOutcome::State::kRunning: return "running";
    case OptimizeOutcome::State::kFinished: return "finished";
    case OptimizeOutcome::State::kStopped: return "stopped";
  }
  return "unknown";
}

OptimizeOutcome ReplayOptimize(const OptimizeSearch& s, const EvaluationLookup& lookup) {
  OptimizeOutcome out;
  nlopt_algorithm a{};
  if (!HasAlgorithm(s.algorithm, &a)) {
    out.state = OptimizeOutcome::State::kStopped;
    out.reason = "no NLopt algorithm " + s.algorithm;
    return out;
  }
  const size_t n = s.variables.size();
  std::vector<double> u(n), lo(n, 0.0), hi(n, 1.0), xtol(n);
  for (size_t i = 0; i < n; ++i) {
    const SearchVariable& v = s.variables[i];
    u[i] = (v.Start() - v.min) / v.Range();
    xtol[i] = v.Tolerance() / v.Range();
  }
  Replay replay(s, lookup, &out);
  // The start point first: its objective scales NLopt's.
  const Point x0 = replay.ToX(u.data());
  {
    const Evaluation* at = nullptr;
    std::vector<const Evaluation*> diffs;
    if (!replay.Gather(x0, s.UsesGradients(), &at, &diffs)) return out;
  }
  replay.SetScale(StartObjective(s, lookup, x0));
  nlopt_srand(1);  // the stochastic algorithms too take the same path every replay
  Opt opt(nlopt_create(a, static_cast<unsigned>(n)));
  replay.SetOpt(opt.get());
  nlopt_set_lower_bounds(opt.get(), lo.data());
  nlopt_set_upper_bounds(opt.get(), hi.data());
  if (s.maximize) nlopt_set_max_objective(opt.get(), ObjectiveFn, &replay);
  else nlopt_set_min_objective(opt.get(), ObjectiveFn, &replay);
  std::vector<ConstraintData> data;
  data.reserve(s.constraints.size());
  for (size_t k = 0; k < s.constraints.size(); ++k) {
    data.push_back({&replay, k});
    nlopt_add_inequality_constraint(opt.get(), ConstraintFn, &data.back(), s.constraint_tolerance);
  }
  nlopt_set_xtol_abs(opt.get(), xtol.data());
  if (s.f_tolerance > 0) nlopt_set_ftol_rel(opt.get(), s.f_tolerance);
  nlopt_set_maxeval(opt.get(), s.max_evaluations);
  double f = 0;
  const nlopt_result r = nlopt_optimize(opt.get(), u.data(), &f);
  out.best = BestFeasible(s, out.path);
  if (!out.missing.empty()) {
    out.state = OptimizeOutcome::State::kRunning;
  } else if (replay.Halted()) {
    out.state = OptimizeOutcome::State::kStopped;
    out.nlopt_result = "FORCED_STOP";
  } else {
    out.state = OptimizeOutcome::State::kFinished;
    out.nlopt_result = nlopt_result_to_string(r);
    // NLopt's tolerances end a run on a short step, feasible or not (SLSQP
    // at 10 MJ/m^2 on the CAV: two steps 0.5 MJ/m^2 apart, J 9 times its bound).
    const SearchStep* last = nullptr;
    for (const SearchStep& p : out.path)
      if (!p.difference) last = &p;
    if (last && !last->feasible) out.reason = "NLopt ended at an infeasible point (evaluation " +
                                              std::to_string(last->evaluation) + ")";
  }
  return out;
}

}  // namespace cavopt::design
