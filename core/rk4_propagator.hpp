// Fixed-step classical RK4 propagation of the SI dynamics to impact (spec §8),
// and the verification of a pseudospectral solution against it.
#pragma once

#include <functional>
#include <optional>

#include "core/cav_model.hpp"
#include "core/cav_parameters.hpp"
#include "core/trajectory.hpp"

namespace cavopt {

/// u(t, x): the control rates flown, SI.
using ControlLaw = std::function<Control<double>(double t, const State<double>& x)>;

struct PropagationOptions {
  double step = 0.001;          // h [s], spec §8
  double max_time = 5000.0;     // give up if no impact by then [s]
  double sample_interval = 1.0; // keep a sample every this many seconds (>= step)
  Dispersion dispersion;        // true-environment perturbation (guidance)
  bool IsValid(std::string* why) const;
};

struct PropagationResult {
  bool impacted = false;       // reached altitude 0 before max_time
  double impact_time = 0.0;    // [s]
  State<double> final_state{}; // at impact (or at max_time)
  std::optional<SampledTrajectory> samples;  // state + control along the way
};

/// Integrates from x0 at t0 until |r| = Re (found within the step by secant
/// iteration on a partial RK4 step), or until max_time.
PropagationResult PropagateToImpact(const CavParameters& params, const State<double>& x0,
                                    double t0, const ControlLaw& law,
                                    const PropagationOptions& options);

/// The control law of a pseudospectral solution: u(t) interpolated; past tf
/// the final rates are held, except that alpha stops at [alpha_min, alpha_max].
ControlLaw InterpolatedControl(const LglTrajectory& solution, double alpha_min,
                               double alpha_max);

/// One RK4 step of the SI dynamics under a time-only control.
State<double> Rk4Step(const State<double>& x, double t, double h,
                      const ModelConstants& c, const ControlLaw& law,
                      const Dispersion& d);

/// Terminal errors of spec §8.
struct Verification {
  double e_pos_m = 0.0, e_speed_mps = 0.0;
  double impact_time_s = 0.0;
  bool impacted = false;
  std::optional<SampledTrajectory> samples;
};

Verification VerifyByPropagation(const CavParameters& params, const LglTrajectory& solution,
                                 const PropagationOptions& options);

}  // namespace cavopt
