// Post-optimal sensitivities dJ*/dp of a solved case to each numeric case
// parameter, by the envelope theorem (issue 15;
// ../shared/notes/costates.md): at a KKT point dJ*/dp = dL/dp at fixed primal
// and dual values, L = J + lambda' (g - b) - z_lo' (x - x_lo) + z_up' (x - x_up)
// (Ipopt's signs, b the bound that holds). The model's and the cost's
// dependence on p is differentiated by forward AD (a Jet over every
// parameter at once, through the canonical scaling); a bound's is
// -multiplier x d(bound)/dp.
//
//   std::vector<CostSensitivity> s = CostSensitivities(transcription, point);
#pragma once

#include <string>
#include <vector>

#include "core/cav_transcription.hpp"
#include "core/ipopt_solver.hpp"

namespace cavopt {

/// The numeric case parameters of CavParameters a sensitivity is given for.
enum class CaseParameter {
  kK1, kK2, kK3,                   // cost weights (spec §5)
  kQMin,                           // q_min [Pa]
  kHeatLoadMax,                    // Q_max [J/m^2]
  kLdMax,                          // (L/D)max by the spec §10 rule (C_L* fixed)
  kMass, kArea, kCd0, kKPolar, kClAlpha, kRho0, kScaleHeight,  // vehicle, atmosphere
  kAccelMax,                       // a_max [g0]
  kAlphaMax,                       // [rad]
  kUAlphaMax, kUSigmaMax,          // [rad/s]
  kSpeedF,                         // V(tf) [m/s]
  kGammaF,                         // gamma(tf) [rad]
  kTfMax,                          // [s]
  // The ends (issue 37, core/boundary_geometry.hpp): the entry's altitude
  // [m], speed [m/s], flight-path angle and heading [rad]; the target's
  // downrange and crossrange [m], held in the entry's frame.
  kEntryAltitude, kEntrySpeed, kEntryGamma, kEntryHeading,
  kTargetDownrange, kTargetCrossrange,
  kCount
};
/// "q_min", "ld_max", ... (the CavParameters field).
const char* ToString(CaseParameter p);

struct CostSensitivity {
  CaseParameter parameter = CaseParameter::kK1;
  /// dJ*/dp per SI unit of the parameter (rad for angles, g0 for a_max).
  double dj_dp = 0.0;
  /// For a bound: how many of its constraints hold (rows or variables within
  /// 1e-4 of the bound, relative), and the sum of their multipliers in SI
  /// (dJ per unit of the constraint). 0 for a model parameter.
  int active = 0;
  double multiplier_sum = 0.0;
};

/// One entry per CaseParameter, in enum order. `point`: a solution of `nlp`
/// with its multipliers; without them, every dj_dp is NaN.
std::vector<CostSensitivity> CostSensitivities(const CavTranscription& nlp, const StartPoint& point);

}  // namespace cavopt
