#include "design/adaptive_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace cavopt::design {

double AdaptiveSweep::U(double p) const { return log_scale ? std::log10(p) : p; }
double AdaptiveSweep::P(double u) const { return log_scale ? std::pow(10.0, u) : u; }

double AdaptiveSweep::Resolution() const {
  return resolution ? *resolution : 1e-3 * (U(parameter.max) - U(parameter.min));
}

std::vector<double> AdaptiveSweep::StartPoints() const {
  std::vector<double> p;
  const double a = U(parameter.min), b = U(parameter.max);
  for (int i = 0; i < start_points; ++i) {
    // The ends exactly as given, not as P(U(end)) rounds them.
    if (i == 0) p.push_back(parameter.min);
    else if (i == start_points - 1) p.push_back(parameter.max);
    else p.push_back(P(a + (b - a) * i / (start_points - 1)));
  }
  return p;
}

bool AdaptiveSweep::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (parameter.name.empty()) return fail("parameter: an adaptive sweep needs its parameter");
  if (!std::isfinite(parameter.min) || !std::isfinite(parameter.max) || !(parameter.min < parameter.max))
    return fail("parameter." + parameter.name + ": needs min < max");
  if (log_scale && !(parameter.min > 0))
    return fail("scale: a log sweep needs min > 0 (min is " + std::to_string(parameter.min) + ")");
  if (!(start_points >= 2 && start_points <= 50))
    return fail("start_points: must be in [2, 50], is " + std::to_string(start_points));
  if (!(std::isfinite(tolerance) && tolerance > 0)) return fail("tolerance: must be > 0");
  if (!(std::isfinite(absolute_tolerance) && absolute_tolerance >= 0))
    return fail("absolute_tolerance: must be >= 0");
  const double range = U(parameter.max) - U(parameter.min);
  if (resolution && !(*resolution > 0 && *resolution < range))
    return fail(std::string("resolution: must be > 0 and below the range (") + (log_scale ? "in decades, " : "") +
                std::to_string(range) + ")");
  if (max_evaluations < 2) return fail("max_evaluations: must be at least 2, is " + std::to_string(max_evaluations));
  if (max_evaluations < start_points || max_evaluations > 1000)
    return fail("max_evaluations: must be in [start_points, 1000], is " + std::to_string(max_evaluations));
  return true;
}

std::vector<std::string> AdaptiveSweep::Active(const Evaluation& e) const {
  std::vector<std::string> a;
  for (const std::string& b : e.active)
    if (bounds.empty() || std::find(bounds.begin(), bounds.end(), b) != bounds.end()) a.push_back(b);
  std::sort(a.begin(), a.end());
  return a;
}

const char* ToString(Breakpoint::Kind k) {
  switch (k) {
    case Breakpoint::Kind::kActiveSet: return "active_set";
    case Breakpoint::Kind::kFeasibility: return "feasibility";
    case Breakpoint::Kind::kJump: return "jump";
  }
  return "unknown";
}

const char* ToString(AdaptiveOutcome::State s) {
  switch (s) {
    case AdaptiveOutcome::State::kRunning: return "running";
    case AdaptiveOutcome::State::kResolved: return "resolved";
    case AdaptiveOutcome::State::kBudget: return "budget";
  }
  return "unknown";
}

namespace {

bool Solved(const Evaluation& e) {
  return e.result == Evaluation::Result::kSolved && e.outputs.count("J") && std::isfinite(e.outputs.at("J"));
}

double JOf(const Evaluation& e) { return e.outputs.at("J"); }

// dJ/dp of a solved evaluation (the sweep's one variable), if it has one.
std::optional<double> DjDp(const Evaluation& e) {
  const auto it = e.gradients.find("J");
  if (it == e.gradients.end() || it->second.size() != 1 || !std::isfinite(it->second[0])) return std::nullopt;
  return it->second[0];
}

struct Known {
  double p = 0, u = 0;
  const Evaluation* e = nullptr;
  int order = 0;                    // 1-based, as asked
  std::vector<std::string> active;  // AdaptiveSweep::Active of e, once
};

// dJ/du at a known point (u = log10 p on a log scale).
std::optional<double> SlopeU(const AdaptiveSweep& s, const Known& k) {
  const std::optional<double> d = DjDp(*k.e);
  if (!d) return std::nullopt;
  return s.log_scale ? *d * k.p * std::log(10.0) : *d;
}

// E / bound of a solved interval with both tangents (none otherwise).
std::optional<double> ErrorRatio(const AdaptiveSweep& s, const Known& a, const Known& b) {
  const std::optional<double> da = SlopeU(s, a), db = SlopeU(s, b);
  if (!da || !db) return std::nullopt;
  const double h = b.u - a.u, fa = JOf(*a.e), fb = JOf(*b.e);
  const double secant = (fb - fa) / h;
  const double e = h * std::max(std::fabs(secant - *da), std::fabs(secant - *db)) / 4.0;
  const double bound = s.tolerance * std::max(std::fabs(fa), std::fabs(fb)) + s.absolute_tolerance;
  return bound > 0 ? e / bound : (e > 0 ? INFINITY : 0.0);
}

bool Narrow(const AdaptiveSweep& s, const Known& a, const Known& b) {
  return b.u - a.u <= s.Resolution() * (1 + 1e-9);
}

// How far interval (a, b) is from resolved (> 1: split it). A kink or an
// end of the curve scores its width in resolutions, which exceeds 1 until
// it is narrow.
double SplitScore(const AdaptiveSweep& s, const Known& a, const Known& b) {
  if (Narrow(s, a, b)) return 0.0;
  const bool sa = Solved(*a.e), sb = Solved(*b.e);
  if (sa != sb) return (b.u - a.u) / s.Resolution();  // where the curve ends
  if (!sa) return 0.0;                                 // a run of failures: nothing to draw
  double score = 0.0;
  if (a.active != b.active) score = (b.u - a.u) / s.Resolution();
  if (const std::optional<double> r = ErrorRatio(s, a, b); r && *r > 1.0) score = std::max(score, *r);
  return score;
}

std::vector<std::string> Minus(const std::vector<std::string>& x, const std::vector<std::string>& y) {
  std::vector<std::string> d;
  std::set_difference(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(d));
  return d;
}

void Conclude(const AdaptiveSweep& s, const std::vector<Known>& known, AdaptiveOutcome* out) {
  for (const Known& k : known) {
    SearchStep step;
    step.evaluation = k.order;
    step.x = {k.p};
    step.result = k.e->result;
    step.id = k.e->id;
    step.feasible = Solved(*k.e);
    if (step.feasible) step.objective = JOf(*k.e);
    if (const std::optional<double> d = DjDp(*k.e); d && step.feasible) step.gradient = {*d};
    if (step.feasible) step.active = k.active;
    out->path.push_back(std::move(step));
  }
  for (size_t i = 0; i + 1 < known.size(); ++i) {
    const Known& a = known[i];
    const Known& b = known[i + 1];
    const bool sa = Solved(*a.e), sb = Solved(*b.e);
    Breakpoint bp;
    bp.lo = a.p;
    bp.hi = b.p;
    bp.lo_id = a.e->id;
    bp.hi_id = b.e->id;
    bp.resolved = Narrow(s, a, b);
    if (sa && sb && a.active != b.active) {
      bp.kind = Breakpoint::Kind::kActiveSet;
      bp.added = Minus(b.active, a.active);
      bp.removed = Minus(a.active, b.active);
    } else if (sa != sb) {
      bp.kind = Breakpoint::Kind::kFeasibility;
      bp.solved_below = sa;
      bp.other = sa ? b.e->result : a.e->result;
    } else {
      const std::optional<double> r = sa ? ErrorRatio(s, a, b) : std::nullopt;
      if (r) out->worst_ratio = std::max(out->worst_ratio, *r);
      if (!r || *r <= 1.0 || !bp.resolved) continue;
      bp.kind = Breakpoint::Kind::kJump;
    }
    out->breakpoints.push_back(std::move(bp));
  }
}

}  // namespace

AdaptiveOutcome ReplayAdaptive(const AdaptiveSweep& s, const EvaluationLookup& lookup) {
  AdaptiveOutcome out;
  std::vector<Known> known;  // by u
  int asked = 0;
  // A round's points looked up; false (with out.missing) if any is not evaluated.
  auto round = [&](const std::vector<double>& points) {
    for (double p : points) {
      const Point x = {p};
      ++asked;
      const Evaluation* e = lookup(x);
      if (!e) {
        out.missing.push_back(x);
        continue;
      }
      const Known k{p, s.U(p), e, asked, s.Active(*e)};
      known.insert(std::upper_bound(known.begin(), known.end(), k,
                                    [](const Known& a, const Known& b) { return a.u < b.u; }),
                   k);
    }
    return out.missing.empty();
  };
  if (!round(s.StartPoints())) {
    Conclude(s, known, &out);
    return out;
  }
  for (;;) {
    std::vector<std::tuple<double, double, size_t>> split;  // (-score, u, interval)
    for (size_t i = 0; i + 1 < known.size(); ++i)
      if (const double score = SplitScore(s, known[i], known[i + 1]); score > 1.0)
        split.emplace_back(-score, known[i].u, i);
    if (split.empty()) {
      out.state = AdaptiveOutcome::State::kResolved;
      break;
    }
    const int left = s.max_evaluations - static_cast<int>(known.size());
    if (left <= 0) {
      out.state = AdaptiveOutcome::State::kBudget;
      break;
    }
    // The worst first when the budget is short; the round's points by value.
    std::sort(split.begin(), split.end());
    if (static_cast<int>(split.size()) > left) split.resize(static_cast<size_t>(left));
    std::vector<double> points;
    for (const auto& [score, u, i] : split) points.push_back(s.P(0.5 * (known[i].u + known[i + 1].u)));
    std::sort(points.begin(), points.end());
    ++out.rounds;
    if (!round(points)) break;  // running
  }
  Conclude(s, known, &out);
  return out;
}

std::optional<double> HermiteAt(const AdaptiveSweep& s, const std::vector<SearchStep>& path, double p) {
  const double u = s.U(p);
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const SearchStep& a = path[i];
    const SearchStep& b = path[i + 1];
    const double ua = s.U(a.x.at(0)), ub = s.U(b.x.at(0));
    if (!(u >= ua && u <= ub)) continue;
    if (!a.objective || !b.objective || a.gradient.size() != 1 || b.gradient.size() != 1) return std::nullopt;
    const double h = ub - ua, t = (u - ua) / h;
    const double da = s.log_scale ? a.gradient[0] * a.x[0] * std::log(10.0) : a.gradient[0];
    const double db = s.log_scale ? b.gradient[0] * b.x[0] * std::log(10.0) : b.gradient[0];
    const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
    const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
    return h00 * *a.objective + h10 * h * da + h01 * *b.objective + h11 * h * db;
  }
  return std::nullopt;
}

}  // namespace cavopt::design
