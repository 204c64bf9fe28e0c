#include "core/boundary_geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace cavopt {

namespace {
Eigen::Vector3d Vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> Arr(const Eigen::Vector3d& v) { return {v(0), v(1), v(2)}; }
}  // namespace

EntryAxes EntryAxesOf(const Eigen::Vector3d& r0) {
  const Eigen::Vector3d up = r0.normalized();
  const Eigen::Vector3d north = (Eigen::Vector3d::UnitZ() - up.z() * up).normalized();
  const Eigen::Vector3d east = north.cross(up);
  return {Arr(up), Arr(north), Arr(east)};
}

EntryState EntryOf(const CavParameters& p) {
  const EntryAxes ax = EntryAxesOf(p.r0);
  EntryState e;
  e.altitude = p.r0.norm() - p.model.re;
  e.speed = p.v0.norm();
  e.flight_path_angle = std::asin(std::clamp(p.r0.dot(p.v0) / (p.r0.norm() * e.speed), -1.0, 1.0));
  e.heading = std::atan2(p.v0.dot(Vec(ax.east)), p.v0.dot(Vec(ax.north)));
  if (e.heading < 0) e.heading += 2 * M_PI;
  return e;
}

TargetPoint TargetOf(const CavParameters& p) {
  const Eigen::Vector3d u1 = p.r0.normalized();
  const Eigen::Vector3d u3 = p.r0.cross(p.v0).normalized();
  const Eigen::Vector3d u2 = u3.cross(u1);
  const double r3 = p.rf.dot(u3);
  const Eigen::Vector3d r12 = p.rf - r3 * u3;
  return {p.model.re * std::atan2(r12.dot(u2), r12.dot(u1)), p.model.re * std::atan2(r3, r12.norm())};
}

void SetEntryAndTarget(const EntryState& e, const TargetPoint& t, CavParameters* p) {
  const EntryAxes ax = EntryAxesOf(p->r0);
  const BoundaryVectors<double> b =
      MakeBoundaryVectors(ax.up, ax.north, ax.east, p->model.re, p->rf.norm(), e.altitude, e.speed,
                          e.flight_path_angle, e.heading, t.downrange, t.crossrange);
  p->r0 = Vec(b.r0);
  p->v0 = Vec(b.v0);
  p->rf = Vec(b.rf);
}

TargetPoint TargetOnRay(double bearing, double range, double re) {
  // The point's unit vector: cos(r) u1 + sin(r) (cos(b) u2 - sin(b) u3),
  // r = range/Re; its downtrack and crosstrack angles in spec §9's frame.
  const double r = range / re;
  return {re * std::atan2(std::sin(r) * std::cos(bearing), std::cos(r)),
          re * std::asin(std::clamp(-std::sin(r) * std::sin(bearing), -1.0, 1.0))};
}

double TargetDistance(const TargetPoint& t, double re) {
  // cos(distance) = cos(c) cos(d): the target's unit vector dotted with u1.
  return re * std::acos(std::clamp(std::cos(t.crossrange / re) * std::cos(t.downrange / re), -1.0, 1.0));
}

}  // namespace cavopt
