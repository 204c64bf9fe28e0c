#include "core/solution_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/costate_estimate.hpp"
#include "core/jet.hpp"

namespace cavopt {

namespace {

double Relative(double residual, double scale) { return scale > 0.0 ? residual / scale : 0.0; }

}  // namespace

bool SolutionCertificate::Options::IsValid(std::string* why) const {
  auto fail = [&](const char* field) {
    if (why) *why = std::string(field) + ": must be finite and > 0";
    return false;
  };
  if (!(std::isfinite(max_hamiltonian_spread) && max_hamiltonian_spread > 0))
    return fail("max_hamiltonian_spread");
  if (!(std::isfinite(max_transversality) && max_transversality > 0))
    return fail("max_transversality");
  return true;
}

double SolutionCertificate::MaxTransversality() const {
  return std::max({transversality_sigma_f, transversality_v_f, transversality_initial});
}

SolutionCertificate CertifySolution(const SolutionCertificate::Options& options,
                                    const CavTranscription& nlp, const StartPoint& point) {
  SolutionCertificate c;
  c.options = options;
  const int m = nlp.NumNodes();
  if (!point.HasMultipliers() || point.lambda.size() != nlp.NumConstraints() ||
      point.x.size() != nlp.NumVariables()) {
    c.verdict = "fail: no multipliers to certify with";
    return c;
  }
  const Eigen::VectorXd& z = point.x;
  const CanonicalUnits& u = nlp.units();
  const CavParameters& p = nlp.params();
  const Mesh& mesh = nlp.mesh();
  std::vector<LglGrid> grids;
  for (int s = 0; s < mesh.NumSegments(); ++s) grids.push_back(nlp.Grid(s));
  const CostateEstimate est = EstimateCostates(mesh, grids, kStateDim, [&](int s, int j, int i) {
    return point.lambda(nlp.DefectRow(s, j, i));
  });
  const Eigen::MatrixXd& lam = est.lambda;  // canonical: cost per canonical state unit
  const double tf = z(nlp.TfIndex());

  // spec §7: SI per canonical unit of each state, and of each path row.
  std::array<double, kStateDim> state_unit;
  for (int i = 0; i < 3; ++i) state_unit[i] = u.length;
  for (int i = 3; i < 6; ++i) state_unit[i] = u.velocity;
  state_unit[kAlpha] = state_unit[kSigma] = 1.0;
  const std::array<double, kNumPath> row_unit = {u.length, u.velocity, kQRowPa, 1.0};

  c.costate.resize(m, kStateDim);
  c.path_multiplier.resize(m, kNumPath);
  c.hamiltonian.resize(m);
  for (int k = 0; k < m; ++k) {
    const NodeValues<double> n = EvaluateNode(nlp.NodeVars(z, k), nlp.context());
    // The heat-load row adjoins its integrand with a constant multiplier.
    const double heat = point.lambda(nlp.HeatRow()) * n.heat_rate;
    double h = n.integrand + heat, size = std::abs(n.integrand) + std::abs(heat);
    for (int i = 0; i < kStateDim; ++i) {
      h += lam(k, i) * n.f[i];
      size += std::abs(lam(k, i) * n.f[i]);
      c.costate(k, i) = lam(k, i) / state_unit[i];
    }
    c.hamiltonian(k) = h / u.time;  // spec §5 integrand and Eq. 2.21, per second
    c.hamiltonian_scale = std::max(c.hamiltonian_scale, size / u.time);
    const double density = 0.5 * tf * nlp.NodeWeight(k);
    for (int q = 0; q < kNumPath; ++q)
      c.path_multiplier(k, q) = point.lambda(nlp.PathRow(k, q)) / density / row_unit[q] / u.time;
  }

  // Free tf: H = 0, or minus the tf bound's multiplier (the quadrature mean
  // of H equals that exactly; the pointwise spread is the real test).
  const int t = nlp.TfIndex();
  if (point.z_lo.size() == z.size() && point.z_up.size() == z.size())
    c.hamiltonian_target = (point.z_lo(t) - point.z_up(t)) / u.time;
  const double hmax = c.hamiltonian.maxCoeff(), hmin = c.hamiltonian.minCoeff();
  c.hamiltonian_spread = Relative(hmax - hmin, c.hamiltonian_scale);
  c.hamiltonian_deviation =
      Relative((c.hamiltonian.array() - c.hamiltonian_target).abs().maxCoeff(), c.hamiltonian_scale);

  // Transversality (canonical throughout; the ratios carry no unit).
  const int last = m - 1;
  auto largest = [&](int i) { return lam.col(i).cwiseAbs().maxCoeff(); };
  const bool sigma_f_on_bound = std::abs(z(nlp.Var(last, kSigma))) >= p.sigma_bound - 1e-6;
  if (!sigma_f_on_bound)
    c.transversality_sigma_f = Relative(std::abs(lam(last, kSigma)), largest(kSigma));
  if (!p.alpha0) c.transversality_initial = Relative(std::abs(lam(0, kAlpha)), largest(kAlpha));
  if (!p.sigma0)
    c.transversality_initial =
        std::max(c.transversality_initial, Relative(std::abs(lam(0, kSigma)), largest(kSigma)));
  {
    using J1 = Jet1<3>;
    State<J1> x;
    for (int i = 0; i < kStateDim; ++i) x[i] = J1(z(nlp.Var(last, i)));
    for (int i = 0; i < 3; ++i) x[3 + i] = J1::Variable(z(nlp.Var(last, 3 + i)), i);
    const J1 sin_gamma = SinFlightPathAngle(x);
    using std::sqrt;
    const J1 speed = sqrt(x[kVx] * x[kVx] + x[kVy] * x[kVy] + x[kVz] * x[kVz]);
    const double nu_gamma = point.lambda(nlp.GammaRow());
    const double nu_speed = point.lambda(nlp.PathRow(last, kPathSpeed));
    double residual = 0.0, size = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double r = lam(last, 3 + i) - nu_gamma * sin_gamma.g[i] - nu_speed * speed.g[i];
      residual += r * r;
    }
    for (int k = 0; k < m; ++k) size = std::max(size, lam.row(k).segment(3, 3).norm());
    c.transversality_v_f = Relative(std::sqrt(residual), size);
  }
  c.breakpoint_jump = Relative(est.side_jump.maxCoeff(), lam.cwiseAbs().maxCoeff());

  std::ostringstream why;
  auto check = [&](const char* name, double value, double limit) {
    if (value <= limit) return;
    why << (why.tellp() > 0 ? "; " : "") << name << " " << value << " > " << limit;
  };
  why.precision(3);
  check("hamiltonian_spread", c.hamiltonian_spread, options.max_hamiltonian_spread);
  check("transversality_sigma_f", c.transversality_sigma_f, options.max_transversality);
  check("transversality_v_f", c.transversality_v_f, options.max_transversality);
  check("transversality_initial", c.transversality_initial, options.max_transversality);
  c.passed = why.tellp() == 0;
  c.verdict = c.passed ? "pass" : "fail: " + why.str();
  return c;
}

std::string SolutionCertificate::Report() const {
  char b[512];
  std::snprintf(b, sizeof b,
                "certificate          %s\n"
                "  H spread           %.3g (limit %.3g; H scale %.3g J/s, target %.3g J/s)\n"
                "  H deviation        %.3g\n"
                "  transversality     sigma(tf) %.3g, v(tf) %.3g, alpha(0)/sigma(0) %.3g (limit %.3g)\n"
                "  breakpoint jump    %.3g\n",
                verdict.c_str(), hamiltonian_spread, options.max_hamiltonian_spread,
                hamiltonian_scale, hamiltonian_target, hamiltonian_deviation,
                transversality_sigma_f, transversality_v_f, transversality_initial,
                options.max_transversality, breakpoint_jump);
  return b;
}

}  // namespace cavopt
