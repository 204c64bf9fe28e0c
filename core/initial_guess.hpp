// The initial guess the program makes for itself (issue 2, item 4).
//
// Why this shape: the straight chord between the boundary conditions passes
// ~150 km below ground, where q and the load are off by 1e10, and Ipopt never
// recovers from it. A flyable trajectory is a far better start: we propagate
// the SI dynamics with alpha held at alpha-hat (max L/D) and a smooth bank
// profile with one reversal,
//   sigma(t) = s [ sigma1 S(t; t1) + (sigma2 - sigma1) S(t; t2) ],
// S a logistic step of width `ramp`, s = -1 on the thesis's negative branch,
// and let NLopt (derivative-free BOBYQA) choose (sigma1, t1, sigma2, t2) so
// that the impact lands near the target with the terminal speed and
// flight-path angle roughly right and q >= q_min along the way. The
// propagated trajectory, sampled at the LGL nodes, is the guess; its
// u_alpha, u_sigma are the profile's exact rates.
//
// The start of the BOBYQA search, (+146 deg, 20 s, -94 deg, 218 s) on the
// negative branch, was found once by a global search (NLopt ISRES, 5000
// propagations, 6 s): it lands 4.5 km from the target, and from it the
// continuation 25 -> 50 -> 100 nodes reaches J = 4.4976e-3 at M = 100, the
// lowest nominal cost we found (other starts: 4.708e-3, 4.717e-3, 4.955e-3).
// The global search is not rerun per case: it costs more than the solve.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/cav_parameters.hpp"
#include "core/trajectory.hpp"

namespace cavopt {

struct GuessOptions {
  double step = 0.5;            // RK4 step of the shaping propagations [s]
  double ramp = 15.0;           // logistic width of the bank transitions [s]
  int max_evaluations = 600;    // per NLopt start
  double miss_scale = 50e3;     // [m] weight of the impact miss
  double speed_scale = 2000.0;  // [m/s]
  double gamma_scale = 1.0;     // [rad]
  /// Variants of the search's start (multi-start, issue 13): both bank
  /// magnitudes scaled by bank_scale (kept inside the bounds), both switch
  /// times by reversal_scale. 1, 1 is the start above.
  double bank_scale = 1.0;
  double reversal_scale = 1.0;
  bool IsValid(std::string* why) const;
};

/// The named starts of the guess: "guess" (the start above), "bank_low" and
/// "bank_high" (bank magnitudes x0.75, x1.25), "reversal_early" and
/// "reversal_late" (switch times x0.6, x1.6), and "low_late" (x0.6 and
/// x1.6: at k3 = 100 it finds J = 0.03788 with alpha on its 25 deg bound,
/// where the others find 0.03923). The mirror branch is a symmetry, not a
/// variant.
const std::vector<std::string>& GuessVariantNames();
/// Sets o's bank_scale and reversal_scale for the named variant; false if
/// there is no such variant (o untouched).
bool ApplyGuessVariant(const std::string& name, GuessOptions* o);

struct BankProfile {
  double sigma1 = -M_PI / 2, t1 = 100.0;  // first bank and when it is reached
  double sigma2 = -M_PI, t2 = 500.0;      // second bank (the reversal)
  double ramp = 15.0;
  double alpha = 0.2073;                  // held angle of attack [rad]
  double Sigma(double t) const;
  double SigmaRate(double t) const;
};

struct GuessResult {
  BankProfile profile;
  double objective = 0.0;   // the shaping objective reached
  double miss_m = 0.0;      // impact distance from the target
  double impact_speed = 0.0, impact_gamma = 0.0, impact_time = 0.0;
  int evaluations = 0;
  SampledTrajectory trajectory;
};

/// Shapes the bank profile with NLopt and returns the propagated trajectory.
GuessResult GenerateInitialGuess(const CavParameters& params, const GuessOptions& options);

/// The propagated trajectory of one profile (exposed for tests and tools).
GuessResult FlyProfile(const CavParameters& params, const BankProfile& profile,
                       const GuessOptions& options);

}  // namespace cavopt
