#include "core/derived_outputs.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cavopt {

namespace {
constexpr double kDeg = 180.0 / M_PI;

State<double> StateOf(const NodeVector& v) {
  State<double> x;
  for (int i = 0; i < kStateDim; ++i) x[i] = v(i);
  return x;
}

// Running integral of node values f on the LGL grid: solves D F = f with
// F(0) = 0 (first row of D replaced), exact for polynomials of degree <= N.
Eigen::VectorXd CumulativeIntegral(const LglGrid& g, const Eigen::VectorXd& f, double half_tf) {
  Eigen::MatrixXd a = g.d;
  a.row(0).setZero();
  a(0, 0) = 1.0;
  Eigen::VectorXd rhs = half_tf * f;
  rhs(0) = 0.0;
  return a.partialPivLu().solve(rhs);
}
}  // namespace

TrackFrame::TrackFrame(const Eigen::Vector3d& r0, const Eigen::Vector3d& v0, double re_)
    : re(re_) {
  u1 = r0.normalized();
  u3 = r0.cross(v0).normalized();
  u2 = u3.cross(u1);
}

double TrackFrame::DowntrackM(const Eigen::Vector3d& r) const {
  const Eigen::Vector3d r12 = r - r.dot(u3) * u3;
  const double a = std::acos(std::clamp(r12.dot(u1) / r12.norm(), -1.0, 1.0));
  return re * (r12.dot(u2) >= 0 ? a : -a);
}
double TrackFrame::CrosstrackM(const Eigen::Vector3d& r) const {
  return std::abs(SignedCrosstrackM(r));
}
double TrackFrame::SignedCrosstrackM(const Eigen::Vector3d& r) const {
  const double r3 = r.dot(u3);
  const Eigen::Vector3d r12 = r - r3 * u3;
  return re * std::atan2(r3, r12.norm());
}

int NodeTable::Column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

std::vector<std::string> NodeTableColumns() {
  return {"t_s",          "x_m",           "y_m",           "z_m",
          "vx_mps",       "vy_mps",        "vz_mps",        "alpha_deg",
          "sigma_deg",    "u_alpha_deg_s", "u_sigma_deg_s", "altitude_km",
          "speed_mps",    "gamma_deg",     "q_kpa",         "qdot_w_m2",
          "heat_load_mj_m2", "accel_g",    "energy_gj",     "downtrack_km",
          "crosstrack_km", "crosstrack_signed_km", "segment",
          "lambda_x_per_m", "lambda_y_per_m", "lambda_z_per_m",
          "lambda_vx_per_mps", "lambda_vy_per_mps", "lambda_vz_per_mps",
          "lambda_alpha_per_rad", "lambda_sigma_per_rad",
          "mu_radius_per_m_s", "mu_speed_per_mps_s", "mu_q_per_pa_s", "mu_accel_per_g_s",
          "hamiltonian_per_s"};
}

namespace {
constexpr int kHeatLoadColumn = 16;
constexpr int kSegmentColumn = 22;
constexpr int kCostateColumn = 23;  // 8 costates, 4 path multipliers, H

void FillCertificateColumns(const SolutionCertificate* c, NodeTable* t) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int m = static_cast<int>(t->rows.rows());
  t->rows.rightCols(kStateDim + kNumPath + 1).setConstant(nan);
  if (!c || c->costate.rows() != m) return;
  t->rows.middleCols(kCostateColumn, kStateDim) = c->costate;
  t->rows.middleCols(kCostateColumn + kStateDim, kNumPath) = c->path_multiplier;
  t->rows.col(kCostateColumn + kStateDim + kNumPath) = c->hamiltonian;
}

// Every column but the heat load (an integral, filled by the caller).
template <typename Row>
void FillPointColumns(Row row, double t, const NodeVector& v, const ModelConstants& c,
                      const TrackFrame& frame) {
  const State<double> x = StateOf(v);
  const FlightPoint<double> p = EvaluateFlightPoint(x, c);
  const Eigen::Vector3d r = v.head<3>();
  row(0) = t;
  for (int i = 0; i < 6; ++i) row(1 + i) = v(i);
  row(7) = v(kAlpha) * kDeg;
  row(8) = v(kSigma) * kDeg;
  row(9) = v(kStateDim + kUAlpha) * kDeg;
  row(10) = v(kStateDim + kUSigma) * kDeg;
  row(11) = (p.radius - c.re) / 1e3;
  row(12) = p.speed;
  row(13) = std::asin(std::clamp(SinFlightPathAngle(x), -1.0, 1.0)) * kDeg;
  row(14) = p.q / 1e3;
  row(15) = HeatRate(p, c);
  row(17) = SensedAcceleration(p, c) / c.g0;
  row(18) = c.mass * (0.5 * p.speed * p.speed - c.mu / p.radius + c.mu / c.re) / 1e9;
  row(19) = frame.DowntrackM(r) / 1e3;
  row(20) = frame.CrosstrackM(r) / 1e3;
  row(21) = frame.SignedCrosstrackM(r) / 1e3;
}
}  // namespace

NodeTable MakeNodeTable(const CavParameters& params, const LglTrajectory& tr,
                        const SolutionCertificate* certificate) {
  NodeTable t;
  t.columns = NodeTableColumns();
  const int m = tr.NumNodes();
  const Eigen::VectorXd times = tr.Times();
  const TrackFrame frame(params.r0, params.v0, params.model.re);
  t.rows.resize(m, static_cast<int>(t.columns.size()));
  for (int k = 0; k < m; ++k) {
    FillPointColumns(t.rows.row(k), times(k), tr.Node(k), params.model, frame);
    t.rows(k, kSegmentColumn) = tr.mesh().SegmentOfNode(k);
  }
  // The heat load, segment by segment, each from where the last one ended.
  const Mesh& mesh = tr.mesh();
  double start = 0.0;
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const int o = mesh.Offset(s), n = mesh.Degree(s);
    const Eigen::VectorXd q =
        CumulativeIntegral(MakeLglGrid(n), t.rows.col(15).segment(o, n + 1),
                           0.5 * tr.FinalTime() * mesh.Fraction(s));
    t.rows.col(kHeatLoadColumn).segment(o, n + 1) = (q.array() + start) / 1e6;
    start += q(n);
  }
  FillCertificateColumns(certificate, &t);
  return t;
}

NodeTable MakeSampleTable(const CavParameters& params, const LglTrajectory& tr,
                          const Eigen::VectorXd& times) {
  const NodeTable nodes = MakeNodeTable(params, tr);
  // The heat load is the polynomial through its node values, like the state.
  const SegmentedInterpolant heat(tr.mesh(), nodes.rows.col(kHeatLoadColumn));
  NodeTable t;
  t.columns = nodes.columns;
  const TrackFrame frame(params.r0, params.v0, params.model.re);
  t.rows.resize(times.size(), static_cast<int>(t.columns.size()));
  for (Eigen::Index i = 0; i < times.size(); ++i) {
    const double ti = std::clamp(times(i), 0.0, tr.FinalTime());
    FillPointColumns(t.rows.row(i), ti, tr.At(ti), params.model, frame);
    const double tau = 2.0 * ti / tr.FinalTime() - 1.0;
    t.rows(i, kHeatLoadColumn) = heat.Component(tau, 0);
    t.rows(i, kSegmentColumn) = tr.mesh().SegmentAt(std::clamp(tau, -1.0, 1.0));
  }
  FillCertificateColumns(nullptr, &t);
  return t;
}

double AltitudeM(const State<double>& x, const ModelConstants& model) {
  return Eigen::Vector3d(x[kX], x[kY], x[kZ]).norm() - model.re;
}

std::vector<std::string> PropagatedTableColumns() {
  return {"t_s",       "x_m",       "y_m",       "z_m",         "vx_mps",    "vy_mps",      "vz_mps",
          "alpha_deg", "sigma_deg", "altitude_km", "speed_mps", "downtrack_km", "crosstrack_km"};
}

NodeTable MakePropagatedTable(const CavParameters& p, const SampledTrajectory& samples) {
  const TrackFrame frame(p.r0, p.v0, p.model.re);
  NodeTable t;
  t.columns = PropagatedTableColumns();
  const Eigen::Index n = samples.times().size();
  t.rows.resize(n, static_cast<Eigen::Index>(t.columns.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto v = samples.values().row(i);
    const Eigen::Vector3d r = v.head<3>().transpose();
    t.rows(i, 0) = samples.times()(i);
    for (int c = 0; c < 6; ++c) t.rows(i, 1 + c) = v(c);
    t.rows(i, 7) = v(kAlpha) * kDeg;
    t.rows(i, 8) = v(kSigma) * kDeg;
    t.rows(i, 9) = (r.norm() - p.model.re) / 1e3;
    t.rows(i, 10) = v.segment<3>(3).norm();
    t.rows(i, 11) = frame.DowntrackM(r) / 1e3;
    t.rows(i, 12) = frame.CrosstrackM(r) / 1e3;
  }
  return t;
}

Eigen::VectorXd UniformTimes(double tf, double dt) {
  const auto n = static_cast<Eigen::Index>(std::floor(tf / dt + 1e-9));
  const bool tail = tf - double(n) * dt > 1e-9 * std::max(1.0, tf);
  Eigen::VectorXd t(n + 1 + (tail ? 1 : 0));
  for (Eigen::Index i = 0; i <= n; ++i) t(i) = double(i) * dt;
  if (tail) t(n + 1) = tf;
  return t;
}

SolutionMetrics SolutionMetrics::Unknown() {
  static_assert(sizeof(SolutionMetrics) == 13 * sizeof(double), "every metric listed below");
  const double none = std::numeric_limits<double>::quiet_NaN();
  return SolutionMetrics{none, none, none, none, none, none, none,
                         none, none, none, none, none, none};
}

SolutionMetrics ComputeMetrics(const CavTranscription& tr, const Eigen::VectorXd& z) {
  SolutionMetrics s;
  const NodeContext& ctx = tr.context();
  const CanonicalUnits& u = tr.units();
  const double h = 0.5 * z(tr.TfIndex());
  const LglTrajectory traj = tr.Decode(z);
  const TrackFrame frame(traj.Node(0).head<3>(), traj.Node(0).segment<3>(3), u.length);
  s.min_q_kpa = HUGE_VAL;
  double heat = 0.0;
  for (int k = 0; k < tr.NumNodes(); ++k) {
    const double w = tr.NodeWeight(k);
    const auto v = tr.NodeVars(z, k);
    const auto terms = CostTerms(v, ctx);
    s.term1 += h * w * terms[0];
    s.term2 += h * w * terms[1];
    s.term3 += h * w * terms[2];
    const NodeValues<double> n = EvaluateNode(v, ctx);
    heat += w * n.heat_rate;
    const double q_kpa = n.path[kPathQ] * kQRowKpa;
    s.max_q_kpa = std::max(s.max_q_kpa, q_kpa);
    s.min_q_kpa = std::min(s.min_q_kpa, q_kpa);
    s.max_accel_g = std::max(s.max_accel_g, n.path[kPathAccel]);
    s.max_heat_rate_w_m2 =
        std::max(s.max_heat_rate_w_m2, n.heat_rate / ctx.heat_load_scale * u.heat_flux);
    s.alpha_max_deg = std::max(s.alpha_max_deg, v[kAlpha] * kDeg);
    s.max_crosstrack_km =
        std::max(s.max_crosstrack_km, frame.CrosstrackM(traj.Node(k).head<3>()) / 1e3);
  }
  s.cost_J = ctx.k1 * s.term1 + ctx.k2 * s.term2 + ctx.k3 * s.term3;
  s.heat_load_mj_m2 = h * heat * kHeatRowMjM2;
  s.tf_s = traj.FinalTime();
  s.total = s.term1 + s.term2 + s.term3 + s.alpha_max_deg;
  return s;
}

}  // namespace cavopt
