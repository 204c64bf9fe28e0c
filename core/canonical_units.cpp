#include "core/canonical_units.hpp"

#include <cmath>

namespace cavopt {

CanonicalUnits::CanonicalUnits(const ModelConstants& si)
    : length(si.re),
      time(std::sqrt(si.re * si.re * si.re / si.mu)),
      velocity(length / time),
      density(si.rho0),
      mass(si.rho0 * si.re * si.re * si.re),
      accel(velocity / time),
      pressure(density * velocity * velocity),
      heat_flux(mass / (time * time * time)),
      heat_load(mass / (time * time)),
      rate(1.0 / time) {}

ModelConstants CanonicalUnits::Scale(const ModelConstants& si) const {
  ModelConstants c = si;  // dimensionless coefficients carry over unchanged
  c.mass = si.mass / mass;
  c.area = si.area / (length * length);
  c.rho0 = si.rho0 / density;
  c.scale_height = si.scale_height / length;
  c.omega = si.omega * time;
  c.re = si.re / length;
  c.mu = si.mu * time * time / (length * length * length);
  c.kq = si.kq / heat_flux;
  c.g0 = si.g0 / accel;
  return c;
}

}  // namespace cavopt
