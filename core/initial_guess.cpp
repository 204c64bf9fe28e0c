#include "core/initial_guess.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

#include "core/rk4_propagator.hpp"

namespace cavopt {

namespace {
double Step(double t, double c, double w) { return 0.5 * (1.0 + std::tanh((t - c) / w)); }
double StepRate(double t, double c, double w) {
  const double th = std::tanh((t - c) / w);
  return 0.5 * (1.0 - th * th) / w;
}
}  // namespace

double BankProfile::Sigma(double t) const {
  return sigma1 * Step(t, t1, ramp) + (sigma2 - sigma1) * Step(t, t2, ramp);
}
double BankProfile::SigmaRate(double t) const {
  return sigma1 * StepRate(t, t1, ramp) + (sigma2 - sigma1) * StepRate(t, t2, ramp);
}

bool GuessOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(step > 0)) return fail("step: must be > 0");
  if (!(ramp > 0)) return fail("ramp: must be > 0");
  if (max_evaluations < 1) return fail("max_evaluations: must be >= 1");
  if (!(miss_scale > 0 && speed_scale > 0 && gamma_scale > 0))
    return fail("miss_scale, speed_scale, gamma_scale: must be > 0");
  if (!(bank_scale > 0 && reversal_scale > 0)) return fail("bank_scale, reversal_scale: must be > 0");
  return true;
}

namespace {
struct Variant {
  const char* name;
  double bank, reversal;
};
constexpr Variant kVariants[] = {{"guess", 1.0, 1.0},          {"bank_low", 0.75, 1.0},
                                 {"bank_high", 1.25, 1.0},     {"reversal_early", 1.0, 0.6},
                                 {"reversal_late", 1.0, 1.6},  {"low_late", 0.6, 1.6}};
}  // namespace

const std::vector<std::string>& GuessVariantNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Variant& x : kVariants) v.emplace_back(x.name);
    return v;
  }();
  return names;
}

bool ApplyGuessVariant(const std::string& name, GuessOptions* o) {
  for (const Variant& x : kVariants)
    if (name == x.name) {
      o->bank_scale = x.bank;
      o->reversal_scale = x.reversal;
      return true;
    }
  return false;
}

GuessResult FlyProfile(const CavParameters& params, const BankProfile& profile,
                       const GuessOptions& options) {
  State<double> x0;
  for (int i = 0; i < 3; ++i) {
    x0[i] = params.r0(i);
    x0[3 + i] = params.v0(i);
  }
  x0[kAlpha] = profile.alpha;
  x0[kSigma] = profile.Sigma(0.0);
  const ControlLaw law = [&profile](double t, const State<double>&) {
    return Control<double>{0.0, profile.SigmaRate(t)};
  };
  PropagationOptions po;
  po.step = options.step;
  po.max_time = params.tf_max;
  po.sample_interval = options.step;
  PropagationResult p = PropagateToImpact(params, x0, 0.0, law, po);
  const State<double>& xf = p.final_state;
  double miss = 0.0;
  for (int i = 0; i < 3; ++i) miss += std::pow(xf[i] - params.rf(i), 2);
  GuessResult g{profile, 0.0, std::sqrt(miss), 0.0, 0.0, p.impact_time, 1, *p.samples};
  g.impact_speed = std::sqrt(xf[3] * xf[3] + xf[4] * xf[4] + xf[5] * xf[5]);
  g.impact_gamma = std::asin(std::clamp(SinFlightPathAngle(xf), -1.0, 1.0));
  return g;
}

GuessResult GenerateInitialGuess(const CavParameters& params, const GuessOptions& options) {
  const double s = params.branch == BankBranch::kNegative ? 1.0 : -1.0;
  BankProfile base;
  base.ramp = options.ramp;
  base.alpha = params.model.AlphaHat();
  auto make = [&](const std::vector<double>& p) {
    BankProfile b = base;
    b.sigma1 = s * p[0];
    b.t1 = p[1];
    b.sigma2 = s * p[2];
    b.t2 = p[3];
    return b;
  };
  struct Ctx {
    const CavParameters* params;
    const GuessOptions* options;
    decltype(make)* maker;
    int evals = 0;
  } ctx{&params, &options, &make};
  auto objective = [](const std::vector<double>& p, std::vector<double>&, void* data) {
    auto* c = static_cast<Ctx*>(data);
    ++c->evals;
    const GuessResult g = FlyProfile(*c->params, (*c->maker)(p), *c->options);
    const CavParameters& pp = *c->params;
    const GuessOptions& o = *c->options;
    const auto& tr = g.trajectory;
    double qpen = 0.0;
    for (int i = 0; i < tr.times().size(); ++i) {
      State<double> x;
      for (int j = 0; j < kStateDim; ++j) x[j] = tr.values()(i, j);
      const double q = EvaluateFlightPoint(x, pp.model).q;
      if (q < pp.q_min) qpen += std::pow((pp.q_min - q) / pp.q_min, 2) * o.step;
    }
    return std::pow(g.miss_m / o.miss_scale, 2) +
           std::pow((g.impact_speed - pp.speed_f) / o.speed_scale, 2) +
           std::pow((g.impact_gamma - pp.gamma_f) / o.gamma_scale, 2) + qpen / 10.0;
  };
  // Bounds: sigma1 in [-180, 180] deg, t1 in [0, 1000] s, sigma2 in
  // [-270, 270] deg, t2 in [0, 2000] s; the sign s mirrors the branch.
  constexpr double d = M_PI / 180;
  const std::vector<double> lo{-180 * d, 0.0, -270 * d, 0.0};
  const std::vector<double> hi{180 * d, 1000.0, 270 * d, 2000.0};
  const double b = options.bank_scale, r = options.reversal_scale;
  auto inside = [&](double v, int i) { return std::clamp(v, 0.99 * lo[i], 0.99 * hi[i]); };
  const std::vector<std::vector<double>> starts{
      {inside(146 * d * b, 0), inside(20.0 * r, 1), inside(-94 * d * b, 2), inside(218.0 * r, 3)}};
  std::vector<double> best;
  double best_f = HUGE_VAL;
  for (const auto& x0 : starts) {
    nlopt::opt opt(nlopt::LN_BOBYQA, 4);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(objective, &ctx);
    opt.set_maxeval(options.max_evaluations);
    opt.set_xtol_rel(1e-6);
    opt.set_initial_step(std::vector<double>{0.2, 20.0, 0.3, 40.0});
    std::vector<double> x = x0;
    double f = HUGE_VAL;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // NLopt throws on roundoff-limited stops; x holds the best point found.
      f = objective(x, x, &ctx);
    }
    if (f < best_f) {
      best_f = f;
      best = x;
    }
  }
  GuessResult g = FlyProfile(params, make(best), options);
  g.objective = best_f;
  g.evaluations = ctx.evals;
  return g;
}

}  // namespace cavopt
