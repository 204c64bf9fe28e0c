#include "core/cost_sensitivity.hpp"

#include <cmath>
#include <limits>

#include "core/boundary_geometry.hpp"
#include "core/jet.hpp"

namespace cavopt {

namespace {

constexpr int kP = static_cast<int>(CaseParameter::kCount);
using JP = Jet1<kP>;

int Index(CaseParameter p) { return static_cast<int>(p); }

JP Seeded(double value, CaseParameter p) { return JP::Variable(value, Index(p)); }

// The case's context numbers with every AD parameter seeded (spec §10's rule
// for (L/D)max: C_D0 = C_L*/(2 L/D), K = 1/(2 C_L* L/D) at fixed C_L*).
NodeContextInputs<JP> SeededInputs(const CavParameters& p) {
  using C = CaseParameter;
  const ModelConstants& m = p.model;
  BasicModelConstants<JP> s;
  s.mass = Seeded(m.mass, C::kMass);
  s.area = Seeded(m.area, C::kArea);
  s.cd0 = Seeded(m.cd0, C::kCd0);
  s.k_polar = Seeded(m.k_polar, C::kKPolar);
  const double ld = m.LdMax();
  s.cd0.g[Index(C::kLdMax)] = -m.cd0 / ld;
  s.k_polar.g[Index(C::kLdMax)] = -m.k_polar / ld;
  s.cl_alpha = Seeded(m.cl_alpha, C::kClAlpha);
  s.rho0 = Seeded(m.rho0, C::kRho0);
  s.scale_height = Seeded(m.scale_height, C::kScaleHeight);
  s.omega = m.omega;
  s.re = m.re;
  s.mu = m.mu;
  s.kq = m.kq;
  s.g0 = m.g0;
  return {s,
          Seeded(p.alpha_max, C::kAlphaMax),
          Seeded(p.u_alpha_max, C::kUAlphaMax),
          Seeded(p.u_sigma_max, C::kUSigmaMax),
          Seeded(p.k1, C::kK1),
          Seeded(p.k2, C::kK2),
          Seeded(p.k3, C::kK3)};
}

// "Holds": within 1e-4 of the bound, relative. An interior-point solution
// keeps an active constraint a little inside (slack x multiplier ~ the final
// barrier parameter): a heat limit of 2000 MJ/m^2 was seen met at 1999.9958.
bool Near(double value, double bound) {
  return std::isfinite(bound) && std::abs(value - bound) <= 1e-4 * std::max(1.0, std::abs(bound));
}

// grad f + J' lambda at z: at a KKT point, z_lo - z_up of every variable
// (stationarity), fixed variables included.
Eigen::VectorXd LagrangianGradient(const CavTranscription& nlp, const Eigen::VectorXd& z,
                                   const Eigen::VectorXd& lam) {
  Eigen::VectorXd grad;
  nlp.CostGradient(z, &grad);
  const SparsityPattern& pattern = nlp.JacobianPattern();
  std::vector<double> values(pattern.NumNonZeros());
  nlp.JacobianValues(z, values.data());
  for (int k = 0; k < pattern.NumNonZeros(); ++k) grad(pattern.cols[k]) += values[k] * lam(pattern.rows[k]);
  return grad;
}

// The ends (issue 37): r0, v0 and rf are the fixed bounds of node 0's and
// the last node's variables, so dL/dp = sum (z_lo - z_up) db/dp over them,
// with r0, v0, rf functions of the entry and the target
// (core/boundary_geometry.hpp) differentiated by AD. The multipliers come
// from stationarity, not Ipopt's z: its default treatment of fixed
// variables (make_parameter) takes them out of the problem it solves.
void AddEndSensitivities(const CavTranscription& nlp, const StartPoint& point,
                         std::vector<CostSensitivity>* out) {
  using C = CaseParameter;
  constexpr int kE = 6;
  using JE = Jet1<kE>;
  const CavParameters& p = nlp.params();
  const CanonicalUnits& u = nlp.units();
  const EntryState e = EntryOf(p);
  const TargetPoint t = TargetOf(p);
  const EntryAxes ax = EntryAxesOf(p.r0);
  const BoundaryVectors<JE> b = MakeBoundaryVectors<JE>(
      ax.up, ax.north, ax.east, p.model.re, p.rf.norm(), JE::Variable(e.altitude, 0),
      JE::Variable(e.speed, 1), JE::Variable(e.flight_path_angle, 2), JE::Variable(e.heading, 3),
      JE::Variable(t.downrange, 4), JE::Variable(t.crossrange, 5));
  const Eigen::VectorXd grad = LagrangianGradient(nlp, point.x, point.lambda);
  const int last = nlp.NumNodes() - 1;
  for (int j = 0; j < kE; ++j) {
    CostSensitivity& s = (*out)[Index(C::kEntryAltitude) + j];
    for (int i = 0; i < 3; ++i) {
      s.dj_dp += grad(nlp.Var(0, i)) * b.r0[i].g[j] / u.length +
                 grad(nlp.Var(0, 3 + i)) * b.v0[i].g[j] / u.velocity +
                 grad(nlp.Var(last, i)) * b.rf[i].g[j] / u.length;
      s.active += (b.r0[i].g[j] != 0) + (b.v0[i].g[j] != 0) + (b.rf[i].g[j] != 0);
    }
    s.multiplier_sum = s.dj_dp;
  }
}

}  // namespace

const char* ToString(CaseParameter p) {
  switch (p) {
    case CaseParameter::kK1: return "k1";
    case CaseParameter::kK2: return "k2";
    case CaseParameter::kK3: return "k3";
    case CaseParameter::kQMin: return "q_min";
    case CaseParameter::kHeatLoadMax: return "heat_load_max";
    case CaseParameter::kLdMax: return "ld_max";
    case CaseParameter::kMass: return "mass";
    case CaseParameter::kArea: return "area";
    case CaseParameter::kCd0: return "cd0";
    case CaseParameter::kKPolar: return "k_polar";
    case CaseParameter::kClAlpha: return "cl_alpha";
    case CaseParameter::kRho0: return "rho0";
    case CaseParameter::kScaleHeight: return "scale_height";
    case CaseParameter::kAccelMax: return "accel_max_g";
    case CaseParameter::kAlphaMax: return "alpha_max";
    case CaseParameter::kUAlphaMax: return "u_alpha_max";
    case CaseParameter::kUSigmaMax: return "u_sigma_max";
    case CaseParameter::kSpeedF: return "speed_f";
    case CaseParameter::kGammaF: return "gamma_f";
    case CaseParameter::kTfMax: return "tf_max";
    case CaseParameter::kEntryAltitude: return "entry_altitude";
    case CaseParameter::kEntrySpeed: return "entry_speed";
    case CaseParameter::kEntryGamma: return "entry_gamma";
    case CaseParameter::kEntryHeading: return "entry_heading";
    case CaseParameter::kTargetDownrange: return "target_downrange";
    case CaseParameter::kTargetCrossrange: return "target_crossrange";
    case CaseParameter::kCount: break;
  }
  return "?";
}

std::vector<CostSensitivity> CostSensitivities(const CavTranscription& nlp, const StartPoint& point) {
  using C = CaseParameter;
  std::vector<CostSensitivity> out(kP);
  for (int i = 0; i < kP; ++i) out[i].parameter = static_cast<C>(i);
  const Eigen::VectorXd& z = point.x;
  const Eigen::VectorXd& lam = point.lambda;
  if (!point.HasMultipliers() || lam.size() != nlp.NumConstraints() ||
      z.size() != nlp.NumVariables() || point.z_lo.size() != z.size() ||
      point.z_up.size() != z.size()) {
    for (CostSensitivity& s : out) s.dj_dp = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  const CavParameters& p = nlp.params();
  const CanonicalUnits& u = nlp.units();
  const Mesh& mesh = nlp.mesh();
  const int m = nlp.NumNodes(), last = m - 1;
  const double tf = z(nlp.TfIndex()), h = 0.5 * tf;

  // The explicit dependence of L on the model and cost constants, by AD at
  // fixed (z, multipliers): J + lambda' g over the rows that depend on them
  // (defects, path rows, the heat load; D x and sin(gamma) do not).
  const BasicNodeContext<JP> ctx = MakeNodeContext(SeededInputs(p));
  std::vector<NodeValues<JP>> nodes(m);
  JP lagrangian(0.0), integrand(0.0), heat(0.0);
  for (int k = 0; k < m; ++k) {
    std::array<JP, kNodeDim> zk;
    const auto v = nlp.NodeVars(z, k);
    for (int j = 0; j < kNodeDim; ++j) zk[j] = JP(v[j]);
    nodes[k] = EvaluateNode(zk, ctx);
    integrand = integrand + nlp.NodeWeight(k) * nodes[k].integrand;
    heat = heat + nlp.NodeWeight(k) * nodes[k].heat_rate;
    for (int q = 0; q < kNumPath; ++q) lagrangian = lagrangian + lam(nlp.PathRow(k, q)) * nodes[k].path[q];
  }
  lagrangian = lagrangian + h * integrand + (lam(nlp.HeatRow()) * h) * heat;  // spec Eq. 4.20
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const double hs = h * mesh.Fraction(s);
    for (int j = 0; j <= mesh.Degree(s); ++j)
      for (int i = 0; i < kStateDim; ++i)
        lagrangian = lagrangian - (lam(nlp.DefectRow(s, j, i)) * hs) * nodes[mesh.Offset(s) + j].f[i];
  }
  for (int i = 0; i < kP; ++i) out[i].dj_dp = lagrangian.g[i];

  // Bounds: dL/db = -lambda for a row's bound that holds (upper if lambda >
  // 0), and -z_up dx_up/dp + z_lo dx_lo/dp for a variable's.
  Eigen::VectorXd x_lo, x_up, g_lo, g_up, g;
  nlp.Bounds(&x_lo, &x_up, &g_lo, &g_up);
  nlp.Constraints(z, &g);
  auto row = [&](C param, int r, double dlo_dp, double dup_dp) {
    const bool upper = lam(r) > 0.0;
    const double b = upper ? g_up(r) : g_lo(r);
    if (!std::isfinite(b) || (upper ? dup_dp : dlo_dp) == 0.0) return;
    const double share = -lam(r) * (upper ? dup_dp : dlo_dp);
    CostSensitivity& s = out[Index(param)];
    s.dj_dp += share;
    if (Near(g(r), b)) {
      ++s.active;
      s.multiplier_sum += share;
    }
  };
  auto variable = [&](C param, int v, double dup_dp, double dlo_dp) {
    CostSensitivity& s = out[Index(param)];
    const double share = -point.z_up(v) * dup_dp + point.z_lo(v) * dlo_dp;
    s.dj_dp += share;
    if ((dup_dp != 0.0 && Near(z(v), x_up(v))) || (dlo_dp != 0.0 && Near(z(v), x_lo(v)))) {
      ++s.active;
      s.multiplier_sum += share;
    }
  };
  for (int k = 0; k < m; ++k) {
    row(C::kQMin, nlp.PathRow(k, kPathQ), 1.0 / kQRowPa, 0.0);
    row(C::kAccelMax, nlp.PathRow(k, kPathAccel), 0.0, 1.0);
    const bool alpha_fixed = k == last || (k == 0 && p.alpha0);
    if (!alpha_fixed) variable(C::kAlphaMax, nlp.Var(k, kAlpha), 1.0, 0.0);
    variable(C::kUAlphaMax, nlp.Var(k, kStateDim + kUAlpha), u.time, -u.time);
    variable(C::kUSigmaMax, nlp.Var(k, kStateDim + kUSigma), u.time, -u.time);
  }
  row(C::kSpeedF, nlp.PathRow(last, kPathSpeed), 1.0 / u.velocity, 1.0 / u.velocity);
  row(C::kHeatLoadMax, nlp.HeatRow(), 0.0, 1.0 / kHeatRowJM2);
  row(C::kGammaF, nlp.GammaRow(), std::cos(p.gamma_f), std::cos(p.gamma_f));
  variable(C::kTfMax, nlp.TfIndex(), 1.0 / u.time, 0.0);
  AddEndSensitivities(nlp, point, &out);
  return out;
}

}  // namespace cavopt
