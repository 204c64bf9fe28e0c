// Canonical units of spec §7: length Re, time sqrt(Re^3/mu), density rho0,
// mass rho0 Re^3. The NLP lives in these units; every interface is SI.
#pragma once

#include "core/cav_parameters.hpp"

namespace cavopt {

struct CanonicalUnits {
  double length;     // [m]
  double time;       // [s]
  double velocity;   // [m/s]
  double density;    // [kg/m^3]
  double mass;       // [kg]
  double accel;      // [m/s^2]
  double pressure;   // [Pa]
  double heat_flux;  // [W/m^2] = mass / time^3
  double heat_load;  // [J/m^2] = mass / time^2
  double rate;       // [rad/s] per canonical rad/time

  explicit CanonicalUnits(const ModelConstants& si);

  /// The same vehicle and environment expressed in canonical units (Re = 1,
  /// mu = 1, rho0 = 1), for the model functions inside the NLP.
  ModelConstants Scale(const ModelConstants& si) const;
};

}  // namespace cavopt
