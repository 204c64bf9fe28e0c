#include "core/derived_outputs.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cavopt {
namespace {

TEST(TrackFrame, TargetLiesDowntrackWithNoCrosstrack) {
  const CavParameters p;
  const TrackFrame f(p.r0, p.v0, p.model.re);
  EXPECT_NEAR(f.DowntrackM(p.r0), 0.0, 1e-6);
  const double expected = p.model.re * std::atan2(p.rf(1), p.rf(0));
  EXPECT_NEAR(f.DowntrackM(p.rf), expected, 1e-3);
  EXPECT_NEAR(f.DowntrackM(p.rf) / 1e3, 2800.0, 10.0);
  EXPECT_NEAR(f.CrosstrackM(p.rf), 0.0, 1e-6);
  // 1 degree north of the equator: crosstrack Re * 1 deg, sign kept separately.
  const Eigen::Vector3d north(p.model.re * std::cos(M_PI / 180), 0, p.model.re * std::sin(M_PI / 180));
  const Eigen::Vector3d south(north(0), 0, -north(2));
  EXPECT_NEAR(f.CrosstrackM(north), p.model.re * M_PI / 180, 1e-3);
  EXPECT_NEAR(f.CrosstrackM(south), f.CrosstrackM(north), 1e-9);
  EXPECT_NEAR(f.SignedCrosstrackM(south), -f.SignedCrosstrackM(north), 1e-9);
  // Behind the entry point the downtrack is negative.
  const Eigen::Vector3d behind(p.model.re * std::cos(0.1), -p.model.re * std::sin(0.1), 0);
  EXPECT_LT(f.DowntrackM(behind), 0.0);
}

TEST(NodeTable, ColumnsCarryUnitsAndValuesAreSi) {
  const CavParameters p;
  const int m = 12;
  const LglGrid g = MakeLglGrid(m - 1);
  Eigen::MatrixXd v(m, kNodeDim);
  for (int k = 0; k < m; ++k) {
    // A constant-altitude equatorial arc at 7 km/s and constant angles.
    const double ang = 0.01 * k;
    const double r = p.model.re + 40e3;
    v.row(k) << r * std::cos(ang), r * std::sin(ang), 0, -7000 * std::sin(ang),
        7000 * std::cos(ang), 0, 0.2, -1.0, 0.001, 0.0;
  }
  const LglTrajectory tr(Mesh::Single(g.n), 600.0, v);
  const NodeTable t = MakeNodeTable(p, tr);
  ASSERT_EQ(t.rows.rows(), m);
  ASSERT_EQ(static_cast<int>(t.columns.size()), t.rows.cols());
  for (const char* c : {"t_s", "x_m", "alpha_deg", "sigma_deg", "u_alpha_deg_s", "u_sigma_deg_s",
                        "altitude_km", "speed_mps", "gamma_deg", "q_kpa", "qdot_w_m2",
                        "heat_load_mj_m2", "accel_g", "energy_gj", "downtrack_km",
                        "crosstrack_km"})
    EXPECT_GE(t.Column(c), 0) << c;
  EXPECT_NEAR(t.rows(3, t.Column("altitude_km")), 40.0, 1e-6);
  EXPECT_NEAR(t.rows(3, t.Column("speed_mps")), 7000.0, 1e-6);
  EXPECT_NEAR(t.rows(3, t.Column("alpha_deg")), 0.2 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(t.rows(3, t.Column("gamma_deg")), 0.0, 1e-6);
  EXPECT_NEAR(t.rows(m - 1, t.Column("t_s")), 600.0, 1e-9);
  const double rho = p.model.rho0 * std::exp(-40e3 / p.model.scale_height);
  EXPECT_NEAR(t.rows(0, t.Column("q_kpa")), 0.5 * rho * 49e6 / 1e3, 1e-6);
  // Constant heating rate: the running heat load is linear in time.
  const double qdot = t.rows(0, t.Column("qdot_w_m2"));
  EXPECT_NEAR(t.rows(m - 1, t.Column("heat_load_mj_m2")), qdot * 600.0 / 1e6, 1e-6);
  EXPECT_NEAR(t.rows(0, t.Column("heat_load_mj_m2")), 0.0, 1e-9);
  EXPECT_EQ(t.Column("no_such_column"), -1);
}

}  // namespace
}  // namespace cavopt
