// Canonical units of spec §7: length Re, time sqrt(Re^3/mu), density rho0,
// mass rho0 Re^3. The NLP lives in these units; every interface is SI.
// Templated over the scalar like BasicModelConstants: the sensitivities
// differentiate through the scaling (the density unit is rho0).
#pragma once

#include <cmath>

#include "core/cav_parameters.hpp"

namespace cavopt {

template <class S>
struct BasicCanonicalUnits {
  S length;     // [m]
  S time;       // [s]
  S velocity;   // [m/s]
  S density;    // [kg/m^3]
  S mass;       // [kg]
  S accel;      // [m/s^2]
  S pressure;   // [Pa]
  S heat_flux;  // [W/m^2] = mass / time^3
  S heat_load;  // [J/m^2] = mass / time^2
  S rate;       // [rad/s] per canonical rad/time

  explicit BasicCanonicalUnits(const BasicModelConstants<S>& si) {
    using std::sqrt;
    length = si.re;
    time = sqrt(si.re * si.re * si.re / si.mu);
    velocity = length / time;
    density = si.rho0;
    mass = si.rho0 * si.re * si.re * si.re;
    accel = velocity / time;
    pressure = density * velocity * velocity;
    heat_flux = mass / (time * time * time);
    heat_load = mass / (time * time);
    rate = 1.0 / time;
  }

  /// The same vehicle and environment expressed in canonical units (Re = 1,
  /// mu = 1, rho0 = 1), for the model functions inside the NLP.
  BasicModelConstants<S> Scale(const BasicModelConstants<S>& si) const {
    BasicModelConstants<S> c = si;  // dimensionless coefficients carry over unchanged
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
};
using CanonicalUnits = BasicCanonicalUnits<double>;

}  // namespace cavopt
