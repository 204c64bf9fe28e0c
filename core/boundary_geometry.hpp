// The entry state and the target as a user names them (issue 37), and the
// ECEF vectors r0, v0, rf of spec §3 they stand for.
//
// Conventions (docs/problem.md, "The entry state and the target"):
// * The entry point stays where r0 points (the spec's: on the equator at
//   longitude 0). Its altitude is |r0| - Re; its speed |v0| (Earth-relative);
//   its flight-path angle gamma0 = asin(r0.v0 / (|r0| V)), up positive; its
//   heading psi0 the azimuth of v0's horizontal part, clockwise from local
//   north (90 deg = due east, the thesis's).
// * The target is placed in the frame of spec §9 (Appendix E) built on r0
//   and v0: downrange d and crossrange c (great-circle metres on Re) are the
//   downtrack and signed crosstrack that frame gives the target, so
//     rf = |rf| [cos(c/Re) (cos(d/Re) u1 + sin(d/Re) u2) + sin(c/Re) u3],
//   u1 = r0/|r0|, u3 = r0 x v0 normalized (left of the heading: north for
//   the thesis's eastward entry), u2 = u3 x u1. |rf| stays the spec's
//   (0.256 m above Re, spec §11).
// A case at the spec's values keeps the spec's vectors to the bit
// (case/case_spec.cpp): these functions are for moved ends.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "core/cav_parameters.hpp"

namespace cavopt {

/// The entry state in SI: altitude [m], speed [m/s], angles [rad].
struct EntryState {
  double altitude = 0, speed = 0, flight_path_angle = 0, heading = 0;
};

/// The target relative to the entry: great-circle metres on Re.
struct TargetPoint {
  double downrange = 0, crossrange = 0;
};

/// What r0, v0 and rf of `p` say the entry and the target are.
EntryState EntryOf(const CavParameters& p);
TargetPoint TargetOf(const CavParameters& p);

/// Moves the entry (r0, v0) and then places the target (rf) relative to it.
void SetEntryAndTarget(const EntryState& entry, const TargetPoint& target, CavParameters* p);

/// The target `range` [m] along the great circle from the entry's ground
/// point at `bearing` [rad] from the entry heading, clockwise (to the right)
/// positive: a footprint's ray (issue 37).
TargetPoint TargetOnRay(double bearing, double range, double re);

/// Great-circle distance [m] on Re from the entry's ground point to the
/// target's.
double TargetDistance(const TargetPoint& t, double re);

/// r0, v0 and rf as functions of the entry and the target, for any scalar
/// (a Jet gives their derivatives: core/cost_sensitivity.cpp). `up`,
/// `north`, `east` are the unit vectors at the entry's ground point.
template <class S>
struct BoundaryVectors {
  std::array<S, 3> r0, v0, rf;
};
template <class S>
BoundaryVectors<S> MakeBoundaryVectors(const std::array<double, 3>& up, const std::array<double, 3>& north,
                                       const std::array<double, 3>& east, double re, double target_radius,
                                       const S& altitude, const S& speed, const S& gamma, const S& heading,
                                       const S& downrange, const S& crossrange) {
  using std::cos;
  using std::sin;
  BoundaryVectors<S> b;
  const S cg = cos(gamma), sg = sin(gamma), cp = cos(heading), sp = sin(heading);
  // u3 = unit(r0 x v0) = sin(psi) north - cos(psi) east (the horizontal
  // normal: r0 x v0 = |r0| V cos(gamma) (cos(psi) up x north + sin(psi) up x east),
  // up x north = -east, up x east = north); u2 = u3 x up.
  const S a = downrange / re, c = crossrange / re;
  const S ca = cos(a), sa = sin(a), cc = cos(c), sc = sin(c);
  for (int i = 0; i < 3; ++i) {
    const S horizontal = cp * north[i] + sp * east[i];  // = u2
    b.r0[i] = (re + altitude) * up[i];
    b.v0[i] = speed * (cg * horizontal + sg * up[i]);
    const S u3 = sp * north[i] - cp * east[i];
    b.rf[i] = target_radius * (cc * (ca * up[i] + sa * horizontal) + sc * u3);
  }
  return b;
}

/// The unit vectors up, north and east at r0's ground point (north is +z
/// projected; r0 must not lie on the z axis).
struct EntryAxes {
  std::array<double, 3> up, north, east;
};
EntryAxes EntryAxesOf(const Eigen::Vector3d& r0);

}  // namespace cavopt
