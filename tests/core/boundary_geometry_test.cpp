// The entry and the target as users name them (core/boundary_geometry.*,
// issue 37): the spec's vectors read back as the spec's entry and target,
// moved ends round-trip, the target's downrange and crossrange are what the
// downtrack/crosstrack of spec §9 say of it, and the AD derivatives of the
// vectors match finite differences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "core/boundary_geometry.hpp"
#include "core/derived_outputs.hpp"
#include "core/jet.hpp"

namespace cavopt {
namespace {

constexpr double kDeg = M_PI / 180;

TEST(BoundaryGeometry, TheSpecsVectorsAreTheSpecsEntryAndTarget) {
  const CavParameters p = CavParameters::Nominal();
  const EntryState e = EntryOf(p);
  EXPECT_DOUBLE_EQ(e.altitude, 37000.0);
  EXPECT_DOUBLE_EQ(e.speed, 7137.9);
  EXPECT_DOUBLE_EQ(e.flight_path_angle, 0.0);
  EXPECT_DOUBLE_EQ(e.heading, 90 * kDeg);
  const TargetPoint t = TargetOf(p);
  EXPECT_NEAR(t.downrange, 2799.689e3, 1.0);  // spec §3: "about 2800 km downrange"
  EXPECT_DOUBLE_EQ(t.crossrange, 0.0);
  // Placing the spec's entry and target again gives the spec's vectors to
  // within roundoff (a case at the defaults keeps them exactly: case_spec).
  CavParameters q = p;
  SetEntryAndTarget(e, t, &q);
  EXPECT_LT((q.r0 - p.r0).norm(), 1e-8);
  EXPECT_LT((q.v0 - p.v0).norm(), 1e-9);
  EXPECT_LT((q.rf - p.rf).norm(), 1e-8);
}

TEST(BoundaryGeometry, MovedEndsRoundTripAndAgreeWithTheTrackFrame) {
  for (const double heading : {45.0, 90.0, 200.0})
    for (const TargetPoint target : {TargetPoint{2500e3, 0}, TargetPoint{3100e3, -600e3},
                                     TargetPoint{-1000e3, 900e3}, TargetPoint{15000e3, 4000e3}}) {
      CavParameters p = CavParameters::Nominal();
      const EntryState e{52e3, 6500.0, -1.5 * kDeg, heading * kDeg};
      SetEntryAndTarget(e, target, &p);
      const EntryState back = EntryOf(p);
      EXPECT_NEAR(back.altitude, e.altitude, 1e-6);
      EXPECT_NEAR(back.speed, e.speed, 1e-9);
      EXPECT_NEAR(back.flight_path_angle, e.flight_path_angle, 1e-12);
      EXPECT_NEAR(back.heading, e.heading, 1e-12);
      const TargetPoint t = TargetOf(p);
      EXPECT_NEAR(t.downrange, target.downrange, 1e-6);
      EXPECT_NEAR(t.crossrange, target.crossrange, 1e-6);
      EXPECT_NEAR(p.rf.norm(), CavParameters::Nominal().rf.norm(), 1e-6);  // 0.256 m above Re
      // Spec §9's frame: downtrack and signed crosstrack of rf.
      const TrackFrame frame(p.r0, p.v0, p.model.re);
      EXPECT_NEAR(frame.DowntrackM(p.rf), target.downrange, 1e-3);
      EXPECT_NEAR(frame.SignedCrosstrackM(p.rf), target.crossrange, 1e-3);
      // The entry point stays where it was; the distance is the great circle's.
      EXPECT_LT((p.r0.normalized() - CavParameters::Nominal().r0.normalized()).norm(), 1e-15);
      const double arc = p.model.re * std::acos(p.r0.normalized().dot(p.rf.normalized()));
      EXPECT_NEAR(TargetDistance(t, p.model.re), arc, 1e-3);
    }
}

// Left of the heading is north for the thesis's eastward entry; heading 0
// flies north, and its left is west (-y).
TEST(BoundaryGeometry, CrossrangeIsPositiveToTheLeftOfTheHeading) {
  CavParameters p = CavParameters::Nominal();
  SetEntryAndTarget(EntryOf(p), {1000e3, 500e3}, &p);
  EXPECT_GT(p.rf.z(), 0.0);
  EntryState north = EntryOf(p);
  north.heading = 0;
  SetEntryAndTarget(north, {1000e3, 500e3}, &p);
  EXPECT_GT(p.v0.z(), 0.0);
  EXPECT_LT(p.rf.y(), 0.0);
}

// A footprint's ray: the target lies `range` from the entry point at the
// bearing asked, clockwise from the heading (so right, negative crossrange,
// for a positive bearing).
TEST(BoundaryGeometry, ATargetOnARayLiesAtItsRangeAndBearing) {
  for (const double bearing : {-60.0, -10.0, 0.0, 25.0, 90.0, 150.0})
    for (const double range : {300e3, 2800e3, 9000e3}) {
      CavParameters p = CavParameters::Nominal();
      const TargetPoint t = TargetOnRay(bearing * kDeg, range, p.model.re);
      SetEntryAndTarget(EntryOf(p), t, &p);
      const Eigen::Vector3d a = p.r0.normalized(), b = p.rf.normalized();
      EXPECT_NEAR(p.model.re * std::acos(a.dot(b)), range, 1e-3) << bearing << " " << range;
      EXPECT_NEAR(TargetDistance(t, p.model.re), range, 1e-3);
      // The initial bearing of the great circle from a to b, against the
      // heading's direction u2 and the right, -u3.
      const Eigen::Vector3d u3 = p.r0.cross(p.v0).normalized(), u2 = u3.cross(a);
      const Eigen::Vector3d along = (b - a.dot(b) * a).normalized();
      EXPECT_NEAR(std::atan2(along.dot(-u3), along.dot(u2)), bearing * kDeg, 1e-9) << bearing << " " << range;
      if (bearing > 0 && bearing < 180) {
        EXPECT_LT(t.crossrange, 0.0);
      }
    }
}

TEST(BoundaryGeometry, AdDerivativesMatchFiniteDifferences) {
  using J = Jet1<6>;
  const EntryAxes ax = EntryAxesOf(CavParameters::Nominal().r0);
  const double re = 6378145.0, radius = re + 0.256;
  const double x[6] = {41e3, 7000.0, -0.02, 1.4, 2600e3, 300e3};
  auto vectors = [&](const double* v) {
    return MakeBoundaryVectors<double>(ax.up, ax.north, ax.east, re, radius, v[0], v[1], v[2], v[3], v[4], v[5]);
  };
  const BoundaryVectors<J> ad = MakeBoundaryVectors<J>(
      ax.up, ax.north, ax.east, re, radius, J::Variable(x[0], 0), J::Variable(x[1], 1), J::Variable(x[2], 2),
      J::Variable(x[3], 3), J::Variable(x[4], 4), J::Variable(x[5], 5));
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    double lo[6], hi[6];
    std::copy(x, x + 6, lo);
    std::copy(x, x + 6, hi);
    lo[j] -= h;
    hi[j] += h;
    const BoundaryVectors<double> a = vectors(lo), b = vectors(hi);
    for (int i = 0; i < 3; ++i) {
      const double fd[3] = {(b.r0[i] - a.r0[i]) / (2 * h), (b.v0[i] - a.v0[i]) / (2 * h),
                            (b.rf[i] - a.rf[i]) / (2 * h)};
      const double an[3] = {ad.r0[i].g[j], ad.v0[i].g[j], ad.rf[i].g[j]};
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(an[k], fd[k], 1e-6 * std::max(1.0, std::abs(fd[k]))) << "param " << j << " vec " << k;
    }
  }
}

}  // namespace
}  // namespace cavopt
