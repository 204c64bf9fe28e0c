// What the guidance computer learns of the true vehicle in flight (issue 35):
// the ratios of the sensed lift and drag accelerations to the ones its model
// predicts at the same state, filtered with a fading memory, in the manner of
// the density and L/D filters of entry guidance (Lu et al., "Verification of
// a fully numerical entry guidance algorithm", JGCD 40(2), 2017). The
// re-solves then plan with a model that flies as the vehicle does.
#pragma once

#include <Eigen/Core>

#include "core/cav_model.hpp"

namespace cavopt {

/// Measured over modelled aerodynamic acceleration, along the drag and the
/// lift directions; 1 and 1 = the model is right.
struct AeroScales {
  double drag = 1.0;
  double lift = 1.0;
};

/// The specific force an accelerometer on the true vehicle senses at state
/// x, (lift + drag) / m in the true environment `d` (spec §2; gravity and the
/// frame's terms are not sensed).
Eigen::Vector3d SensedAeroAcceleration(const State<double>& x, const ModelConstants& c,
                                       const Dispersion& d);

/// A first-order fading-memory filter of the two ratios: each sample moves the
/// estimate by 1 - exp(-dt / time_constant_s) of its distance to the sample's
/// ratio. A ratio is not sampled where its modelled acceleration is below
/// min_accel_mps2 (no lift at alpha = 0, no data in vacuum).
class AeroScaleFilter {
 public:
  explicit AeroScaleFilter(double time_constant_s, double min_accel_mps2 = 1e-3)
      : time_constant_s_(time_constant_s), min_accel_mps2_(min_accel_mps2) {}
  /// One sample, dt after the previous one: the true state x and the
  /// acceleration sensed there, against the model `c`.
  void Update(const State<double>& x, const Eigen::Vector3d& sensed, const ModelConstants& c,
              double dt);
  const AeroScales& estimate() const { return estimate_; }
  int samples() const { return samples_; }

 private:
  double time_constant_s_;
  double min_accel_mps2_;
  AeroScales estimate_;
  int samples_ = 0;
};

/// `params` with a model that reproduces the scaled accelerations at every
/// state: the drag ratio taken as density (rho0), since the dynamics see only
/// rho / m and q_min bounds rho V^2 / 2; the lift ratio over it as C_Lalpha,
/// with K scaled by its inverse square so the drag polar is unchanged. The
/// heating rate, normalized by rho0 (spec §2), stays the nominal model's.
CavParameters WithAeroScales(const CavParameters& params, const AeroScales& s);

}  // namespace cavopt
