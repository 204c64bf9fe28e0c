// Post-optimal sensitivities (core/cost_sensitivity.*): the AD derivative of
// the Lagrangian against finite differences at the fixed KKT point, for every
// parameter; and dJ*/dp against central differences of two solves on the
// same optimum, for a bound and for a model parameter (issue 15: 1 %).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/boundary_geometry.hpp"
#include "core/case_solver.hpp"
#include "core/cost_sensitivity.hpp"

namespace cavopt {
namespace {

using Setter = std::function<void(CavParameters*, double)>;

// The entry and the target of p, changed by `change`, set back (the target
// held in the entry's frame, as a case key holds it).
void MoveEnds(CavParameters* p, const std::function<void(EntryState*, TargetPoint*)>& change) {
  EntryState e = EntryOf(*p);
  TargetPoint t = TargetOf(*p);
  change(&e, &t);
  SetEntryAndTarget(e, t, p);
}

// Each parameter's SI setter, in CaseParameter order.
std::vector<Setter> Setters() {
  return {
      [](CavParameters* p, double d) { p->k1 += d; },
      [](CavParameters* p, double d) { p->k2 += d; },
      [](CavParameters* p, double d) { p->k3 += d; },
      [](CavParameters* p, double d) { p->q_min += d; },
      [](CavParameters* p, double d) { *p->heat_load_max += d; },
      [](CavParameters* p, double d) { p->SetLdMax(p->model.LdMax() + d); },
      [](CavParameters* p, double d) { p->model.mass += d; },
      [](CavParameters* p, double d) { p->model.area += d; },
      [](CavParameters* p, double d) { p->model.cd0 += d; },
      [](CavParameters* p, double d) { p->model.k_polar += d; },
      [](CavParameters* p, double d) { p->model.cl_alpha += d; },
      [](CavParameters* p, double d) { p->model.rho0 += d; },
      [](CavParameters* p, double d) { p->model.scale_height += d; },
      [](CavParameters* p, double d) { p->accel_max_g += d; },
      [](CavParameters* p, double d) { p->alpha_max += d; },
      [](CavParameters* p, double d) { p->u_alpha_max += d; },
      [](CavParameters* p, double d) { p->u_sigma_max += d; },
      [](CavParameters* p, double d) { p->speed_f += d; },
      [](CavParameters* p, double d) { p->gamma_f += d; },
      [](CavParameters* p, double d) { p->tf_max += d; },
      [](CavParameters* p, double d) { MoveEnds(p, [d](EntryState* e, TargetPoint*) { e->altitude += d; }); },
      [](CavParameters* p, double d) { MoveEnds(p, [d](EntryState* e, TargetPoint*) { e->speed += d; }); },
      [](CavParameters* p, double d) {
        MoveEnds(p, [d](EntryState* e, TargetPoint*) { e->flight_path_angle += d; });
      },
      [](CavParameters* p, double d) { MoveEnds(p, [d](EntryState* e, TargetPoint*) { e->heading += d; }); },
      [](CavParameters* p, double d) { MoveEnds(p, [d](EntryState*, TargetPoint* t) { t->downrange += d; }); },
      [](CavParameters* p, double d) { MoveEnds(p, [d](EntryState*, TargetPoint* t) { t->crossrange += d; }); },
  };
}

double Value(const CavParameters& p, CaseParameter c) {
  switch (c) {
    case CaseParameter::kK1: return p.k1;
    case CaseParameter::kK2: return p.k2;
    case CaseParameter::kK3: return p.k3;
    case CaseParameter::kQMin: return p.q_min;
    case CaseParameter::kHeatLoadMax: return *p.heat_load_max;
    case CaseParameter::kLdMax: return p.model.LdMax();
    case CaseParameter::kMass: return p.model.mass;
    case CaseParameter::kArea: return p.model.area;
    case CaseParameter::kCd0: return p.model.cd0;
    case CaseParameter::kKPolar: return p.model.k_polar;
    case CaseParameter::kClAlpha: return p.model.cl_alpha;
    case CaseParameter::kRho0: return p.model.rho0;
    case CaseParameter::kScaleHeight: return p.model.scale_height;
    case CaseParameter::kAccelMax: return p.accel_max_g;
    case CaseParameter::kAlphaMax: return p.alpha_max;
    case CaseParameter::kUAlphaMax: return p.u_alpha_max;
    case CaseParameter::kUSigmaMax: return p.u_sigma_max;
    case CaseParameter::kSpeedF: return p.speed_f;
    case CaseParameter::kGammaF: return std::abs(p.gamma_f);
    case CaseParameter::kTfMax: return p.tf_max;
    case CaseParameter::kEntryAltitude: return EntryOf(p).altitude;
    case CaseParameter::kEntrySpeed: return EntryOf(p).speed;
    case CaseParameter::kEntryGamma: return 1.0;  // 0 at the spec's entry: an absolute step
    case CaseParameter::kEntryHeading: return EntryOf(p).heading;
    case CaseParameter::kTargetDownrange: return TargetOf(p).downrange;
    case CaseParameter::kTargetCrossrange: return p.model.re;  // 0 at the spec's target
    case CaseParameter::kCount: break;
  }
  return 1.0;
}

// z_lo - z_up of a fixed variable v. Ipopt returns none (its make_parameter
// treatment takes fixed variables out of the problem); stationarity gives
// it, d(f + lambda' g)/dx_v, here by a five-point difference in x_v: the
// atmosphere's scale (H/Re ~ 1e-3 canonical) makes a central difference's
// truncation error 2e-5 at h = 1e-5, and roundoff wins below.
double FixedMultiplier(const CavTranscription& nlp, const StartPoint& pt, int v) {
  const double h = 1e-5 * std::max(1.0, std::abs(pt.x(v)));
  auto at = [&](double dx) {
    Eigen::VectorXd x = pt.x, g;
    x(v) += dx;
    nlp.Constraints(x, &g);
    return nlp.Cost(x) + pt.lambda.dot(g);
  };
  return (at(-2 * h) - 8 * at(-h) + 8 * at(h) - at(2 * h)) / (12 * h);
}

// L = J + sum_r lambda_r (g_r - b_r) + sum_v [z_up (x - x_up) - z_lo (x - x_lo)],
// b_r the bound on lambda_r's side, from the NLP's public interface alone.
double Lagrangian(const CavParameters& params, const Mesh& mesh, const StartPoint& pt) {
  const CavTranscription nlp(params, mesh);
  Eigen::VectorXd xl, xu, gl, gu, g;
  nlp.Bounds(&xl, &xu, &gl, &gu);
  nlp.Constraints(pt.x, &g);
  double l = nlp.Cost(pt.x);
  for (int r = 0; r < g.size(); ++r) {
    const double b = pt.lambda(r) > 0 ? gu(r) : gl(r);
    if (std::isfinite(b)) l += pt.lambda(r) * (g(r) - b);
  }
  for (int v = 0; v < pt.x.size(); ++v) {
    if (xl(v) == xu(v)) {
      l -= FixedMultiplier(nlp, pt, v) * (pt.x(v) - xl(v));
      continue;
    }
    if (std::isfinite(xu(v))) l += pt.z_up(v) * (pt.x(v) - xu(v));
    if (std::isfinite(xl(v))) l -= pt.z_lo(v) * (pt.x(v) - xl(v));
  }
  return l;
}

StartPoint PointOf(const IpoptSolver::Summary& s) { return {s.x, s.lambda, s.z_lo, s.z_up}; }

CavParameters HeatLimited() {
  CavParameters p = CavParameters::Nominal();
  p.heat_load_max = 2000e6;  // active: the free optimum needs ~2300 MJ/m^2
  return p;
}

TEST(CostSensitivity, AdAndBoundTermsMatchFiniteDifferencesOfTheLagrangian) {
  const CavParameters params = HeatLimited();
  const CaseResult r = SolveCase({}, params, 25);
  ASSERT_TRUE(r.Converged()) << r.summary.message;
  const StartPoint pt = PointOf(r.summary);
  const std::vector<CostSensitivity> s = CostSensitivities(CavTranscription(params, r.mesh), pt);
  ASSERT_EQ(s.size(), size_t(CaseParameter::kCount));
  const std::vector<Setter> set = Setters();
  for (int i = 0; i < int(CaseParameter::kCount); ++i) {
    const CaseParameter c = static_cast<CaseParameter>(i);
    const double d = 1e-6 * Value(params, c);
    CavParameters lo = params, hi = params;
    set[i](&lo, -d);
    set[i](&hi, d);
    const double fd = (Lagrangian(hi, r.mesh, pt) - Lagrangian(lo, r.mesh, pt)) / (2 * d);
    // Against |dJ/dp| or J per relative unit of p, whichever is larger.
    const double scale = std::max(std::abs(fd), 1e-3 * r.summary.objective / Value(params, c));
    EXPECT_NEAR(s[i].dj_dp, fd, 1e-5 * scale) << ToString(c);
  }
  // The heat limit holds, and its multiplier is its sensitivity: a tighter
  // limit costs (dJ/dQ_max < 0).
  const CostSensitivity& q = s[int(CaseParameter::kHeatLoadMax)];
  EXPECT_EQ(q.active, 1);
  EXPECT_LT(q.dj_dp, 0.0);
  EXPECT_DOUBLE_EQ(q.multiplier_sum, q.dj_dp);
  // Weights enter J linearly: dJ/dk_i is the term itself, and sum k_i dJ/dk_i = J.
  double sum = 0.0;
  for (CaseParameter c : {CaseParameter::kK1, CaseParameter::kK2, CaseParameter::kK3})
    sum += Value(params, c) * s[int(c)].dj_dp;
  const double j = CavTranscription(params, r.mesh).Cost(pt.x);
  EXPECT_NEAR(sum, j, 1e-12 * j);
}

// Two solves a small step either side, warm from the centre's solution (so on
// the same optimum: the check below), against the envelope theorem's value.
double CentralDifference(const CavParameters& params, const CaseResult& centre, CaseParameter c,
                         double step) {
  const Setter set = Setters()[int(c)];
  double j[2];
  for (int side = 0; side < 2; ++side) {
    CavParameters p = params;
    set(&p, side ? step : -step);
    const CaseSeed seed{params, centre.mesh, PointOf(centre.summary)};
    const CaseResult r = SolveCase({}, p, centre.nodes, &seed);
    EXPECT_TRUE(r.Converged()) << ToString(c) << " " << r.summary.message;
    // The same optimum: tf within 1 % of the centre's.
    EXPECT_NEAR(r.trajectory->FinalTime(), centre.trajectory->FinalTime(),
                0.01 * centre.trajectory->FinalTime()) << ToString(c);
    j[side] = r.summary.objective;
  }
  return (j[1] - j[0]) / (2 * step);
}

TEST(CostSensitivity, AgreesWithCentralDifferencesOfTwoSolves) {
  const CavParameters params = HeatLimited();
  const CaseResult centre = SolveCase({}, params, 30);
  ASSERT_TRUE(centre.Converged()) << centre.summary.message;
  const std::vector<CostSensitivity> s =
      CostSensitivities(CavTranscription(params, centre.mesh), PointOf(centre.summary));
  // A bound (Q_max), a model parameter (mass) and the ends (issue 37: the
  // target's downrange, the entry's speed, heading and altitude), steps of
  // 0.1 %: measured agreement 2.8e-4, 5e-6, 7.1e-5, 4.9e-4, 3.9e-7 and
  // 3.6e-6 (with 0.5 % steps the difference's own curvature error is 7e-3
  // for Q_max).
  for (CaseParameter c : {CaseParameter::kHeatLoadMax, CaseParameter::kMass, CaseParameter::kTargetDownrange,
                          CaseParameter::kEntrySpeed, CaseParameter::kEntryHeading,
                          CaseParameter::kEntryAltitude}) {
    const double fd = CentralDifference(params, centre, c, 0.001 * Value(params, c));
    EXPECT_NEAR(s[int(c)].dj_dp, fd, 0.01 * std::abs(fd)) << ToString(c);
    EXPECT_GT(std::abs(fd), 1e-3 * centre.summary.objective / Value(params, c)) << ToString(c);
  }
}

TEST(CostSensitivity, WithoutMultipliersEveryValueIsNan) {
  const CavParameters params = CavParameters::Nominal();
  const CavTranscription nlp(params, 10);
  StartPoint pt;
  pt.x = Eigen::VectorXd::Zero(nlp.NumVariables());
  for (const CostSensitivity& s : CostSensitivities(nlp, pt)) EXPECT_TRUE(std::isnan(s.dj_dp));
}

// An iterate that is not a KKT point gets neither (they would certify nothing).
TEST(CostSensitivity, AnUnconvergedSolveHasNoCertificateAndNoSensitivities) {
  CaseSolver::Options o;
  o.ipopt.max_iterations = 3;
  o.ladder = {};
  const CaseResult r = SolveCase(o, CavParameters::Nominal(), 20);
  ASSERT_FALSE(r.Converged());
  ASSERT_TRUE(r.IsSolutionUsable());
  EXPECT_FALSE(r.certificate);
  EXPECT_TRUE(r.sensitivities.empty());
}

}  // namespace
}  // namespace cavopt
