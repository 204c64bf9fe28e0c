#include "core/aero_scale_estimator.hpp"

#include <cmath>

namespace cavopt {
namespace {

Eigen::Vector3d ToEigen(const V3<double>& v) { return {v.x, v.y, v.z}; }

}  // namespace

Eigen::Vector3d SensedAeroAcceleration(const State<double>& x, const ModelConstants& c,
                                       const Dispersion& d) {
  const FlightPoint<double> p = EvaluateFlightPoint(x, c, d.density_scale);
  // spec §10: the true lift is lift_scale x the model's, the true mass mass_scale x.
  return (d.lift_scale * ToEigen(p.lift_vec) + ToEigen(p.drag_vec)) / (c.mass * d.mass_scale);
}

void AeroScaleFilter::Update(const State<double>& x, const Eigen::Vector3d& sensed,
                             const ModelConstants& c, double dt) {
  const FlightPoint<double> p = EvaluateFlightPoint(x, c);
  const double gain = time_constant_s_ > 0 ? 1.0 - std::exp(-dt / time_constant_s_) : 1.0;
  // Lift is normal to the velocity and drag along it, so each projection
  // measures one of them alone.
  const Eigen::Vector3d drag = ToEigen(p.drag_vec) / c.mass;
  const Eigen::Vector3d lift = ToEigen(p.lift_vec) / c.mass;
  bool sampled = false;
  if (drag.norm() >= min_accel_mps2_) {
    estimate_.drag += gain * (sensed.dot(drag) / drag.squaredNorm() - estimate_.drag);
    sampled = true;
  }
  if (lift.norm() >= min_accel_mps2_) {
    estimate_.lift += gain * (sensed.dot(lift) / lift.squaredNorm() - estimate_.lift);
    sampled = true;
  }
  samples_ += sampled;
}

CavParameters WithAeroScales(const CavParameters& params, const AeroScales& s) {
  CavParameters p = params;
  const double lift_over_drag = s.lift / s.drag;
  p.model.rho0 *= s.drag;
  p.model.cl_alpha *= lift_over_drag;
  p.model.k_polar /= lift_over_drag * lift_over_drag;
  return p;
}

}  // namespace cavopt
