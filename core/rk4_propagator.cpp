#include "core/rk4_propagator.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace cavopt {

namespace {
State<double> Axpy(const State<double>& x, double a, const State<double>& k) {
  State<double> r;
  for (int i = 0; i < kStateDim; ++i) r[i] = x[i] + a * k[i];
  return r;
}
double Altitude(const State<double>& x, double re) {
  return std::sqrt(x[kX] * x[kX] + x[kY] * x[kY] + x[kZ] * x[kZ]) - re;
}
}  // namespace

bool PropagationOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(step > 0)) return fail("step: must be > 0");
  if (!(max_time > 0)) return fail("max_time: must be > 0");
  if (!(sample_interval >= step)) return fail("sample_interval: must be >= step");
  return true;
}

State<double> Rk4Step(const State<double>& x, double t, double h, const ModelConstants& c,
                      const ControlLaw& law, const Dispersion& d) {
  const State<double> k1 = StateDerivative(x, law(t, x), c, d);
  const State<double> x2 = Axpy(x, 0.5 * h, k1);
  const State<double> k2 = StateDerivative(x2, law(t + 0.5 * h, x2), c, d);
  const State<double> x3 = Axpy(x, 0.5 * h, k2);
  const State<double> k3 = StateDerivative(x3, law(t + 0.5 * h, x3), c, d);
  const State<double> x4 = Axpy(x, h, k3);
  const State<double> k4 = StateDerivative(x4, law(t + h, x4), c, d);
  State<double> r;
  for (int i = 0; i < kStateDim; ++i) r[i] = x[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return r;
}

PropagationResult PropagateToImpact(const CavParameters& params, const State<double>& x0,
                                    double t0, const ControlLaw& law,
                                    const PropagationOptions& options) {
  const ModelConstants& c = params.model;
  const double h = options.step;
  std::vector<double> ts;
  std::vector<NodeVector> vs;
  auto record = [&](double t, const State<double>& x) {
    NodeVector v;
    for (int i = 0; i < kStateDim; ++i) v(i) = x[i];
    const Control<double> u = law(t, x);
    v(kStateDim + kUAlpha) = u[kUAlpha];
    v(kStateDim + kUSigma) = u[kUSigma];
    ts.push_back(t);
    vs.push_back(v);
  };

  PropagationResult out;
  State<double> x = x0;
  double t = t0;
  record(t, x);
  const long steps_per_sample = std::max(1L, std::lround(options.sample_interval / h));
  const long max_steps = static_cast<long>(std::ceil((options.max_time - t0) / h));
  for (long s = 1; s <= max_steps; ++s) {
    const State<double> xn = Rk4Step(x, t, h, c, law, options.dispersion);
    const double alt = Altitude(xn, c.re);
    if (alt <= 0.0) {
      // Secant iteration on the partial step length dt in (0, h] for alt = 0.
      double a = 0.0, fa = Altitude(x, c.re), b = h, fb = alt;
      State<double> xi = xn;
      double dt = h;
      for (int it = 0; it < 30 && std::abs(fb) > 1e-9; ++it) {
        dt = b - fb * (b - a) / (fb - fa);
        xi = Rk4Step(x, t, dt, c, law, options.dispersion);
        const double fi = Altitude(xi, c.re);
        a = b;
        fa = fb;
        b = dt;
        fb = fi;
      }
      out.impacted = true;
      out.impact_time = t + dt;
      out.final_state = xi;
      record(out.impact_time, xi);
      break;
    }
    x = xn;
    t = t0 + s * h;
    if (s % steps_per_sample == 0) record(t, x);
  }
  if (!out.impacted) {
    out.impact_time = t;
    out.final_state = x;
    if (ts.back() != t) record(t, x);
  }
  Eigen::MatrixXd m(vs.size(), kNodeDim);
  for (size_t i = 0; i < vs.size(); ++i) m.row(i) = vs[i].transpose();
  out.samples.emplace(Eigen::Map<Eigen::VectorXd>(ts.data(), ts.size()), std::move(m));
  return out;
}

ControlLaw InterpolatedControl(const LglTrajectory& solution, double alpha_min,
                               double alpha_max) {
  // Only the two control columns are interpolated (the hot loop of RK4).
  SegmentedInterpolant u(solution.mesh(), solution.values().rightCols(kControlDim));
  const double tf = solution.FinalTime();
  const Eigen::VectorXd u_final = solution.values().row(solution.NumNodes() - 1).tail(kControlDim);
  // Up to tf the control depends on t alone, and RK4 asks twice at t + h/2
  // (k2, k3): the last value is kept for the second (bit for bit the same).
  return [u = std::move(u), u_final, tf, alpha_min, alpha_max,
          last_t = std::numeric_limits<double>::quiet_NaN(),
          last = Control<double>{}](double t, const State<double>& x) mutable {
    if (t <= tf) {
      if (t != last_t) {
        u.Evaluate(2.0 * std::max(t, 0.0) / tf - 1.0, last.data());
        last_t = t;
      }
      return last;
    }
    // Past tf the rates are held at their final values (spec §8, §10), but
    // alpha stops at its bounds: a held u_alpha of ~10 deg/s would otherwise
    // wind alpha through thousands of degrees in a long open-loop flight and
    // the drag polar (C_D = C_D0 + K C_L^2) would blow the state up.
    double ua = u_final(0);
    if ((x[kAlpha] >= alpha_max && ua > 0) || (x[kAlpha] <= alpha_min && ua < 0)) ua = 0.0;
    return Control<double>{ua, u_final(1)};
  };
}

Verification VerifyByPropagation(const CavParameters& params, const LglTrajectory& solution,
                                 const PropagationOptions& options) {
  State<double> x0;
  const NodeVector n0 = solution.Node(0);
  for (int i = 0; i < kStateDim; ++i) x0[i] = n0(i);
  const ControlLaw law = InterpolatedControl(solution, params.alpha_min, params.alpha_max);
  PropagationResult p = PropagateToImpact(params, x0, 0.0, law, options);
  const NodeVector nf = solution.Node(solution.NumNodes() - 1);
  Verification v;
  v.impacted = p.impacted;
  v.impact_time_s = p.impact_time;
  double dp = 0, dv = 0;
  for (int i = 0; i < 3; ++i) {
    dp += std::pow(nf(i) - p.final_state[i], 2);
    dv += std::pow(nf(3 + i) - p.final_state[3 + i], 2);
  }
  v.e_pos_m = std::sqrt(dp);
  v.e_speed_mps = std::sqrt(dv);
  v.samples = std::move(p.samples);
  return v;
}

}  // namespace cavopt
