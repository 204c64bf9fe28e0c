#include "core/case_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "core/case_solve_stages.hpp"

namespace cavopt {

bool MeshOptions::IsValid(std::string* why) const {
  if (segments < 1 || segments > kMaxSegments) {
    if (why) *why = "segments: must lie in [1, " + std::to_string(kMaxSegments) + "]";
    return false;
  }
  if (given && kind != Kind::kFixed) {
    if (why) *why = "given: a mesh given whole must be fixed";
    return false;
  }
  return refinement.IsValid(why);
}

Mesh StartingMesh(const MeshOptions& options, int nodes) {
  if (options.given) return *options.given;
  // The thesis's single segment has no zero mode; every other mesh has.
  const bool zero_mode = options.segments > 1 || options.kind == MeshOptions::Kind::kAdaptive;
  return Mesh::Uniform(options.segments, nodes, zero_mode);
}

double CaseResult::MaxMeshError() const {
  double e = 0.0;
  for (double x : mesh_errors) e = std::max(e, x);
  return e;
}

bool CaseSolver::Options::IsValid(std::string* why) const {
  if (!mesh.IsValid(why)) return false;
  if (!ipopt.IsValid(why)) return false;
  if (!guess.IsValid(why)) return false;
  if (!certificate.IsValid(why)) {
    if (why) *why = "certificate." + *why;
    return false;
  }
  for (const auto* l : {&ladder, &adaptive_ladder})
    for (int m : *l)
      if (m < 3) {
        if (why) *why = std::string(l == &ladder ? "ladder" : "adaptive_ladder") +
                        ": node counts must be >= 3";
        return false;
      }
  if (!refinement_rule) {
    if (why) *why = "refinement_rule: must be set";
    return false;
  }
  if (!(ladder_tolerance > 0)) {
    if (why) *why = "ladder_tolerance: must be > 0";
    return false;
  }
  if (watchdog_iterations < 0) {
    if (why) *why = "watchdog_iterations: must be >= 0 (0 = none)";
    return false;
  }
  if (!limit_path.IsValid(why)) {
    if (why) *why = "limit_path." + *why;
    return false;
  }
  if (!reach.IsValid(why)) {
    if (why) *why = "reach." + *why;
    return false;
  }
  if (!heat.IsValid(why)) {
    if (why) *why = "heat." + *why;
    return false;
  }
  if (!(verify_max_miss_m >= 0) || verify_refine_rounds < 0) {
    if (why) *why = "verify_max_miss_m, verify_refine_rounds: must be >= 0";
    return false;
  }
  return verification.IsValid(why);
}

namespace {
// What follows the miss of the reach check's verdict (TargetApproach).
constexpr const char* kTargetVerdictTail = " km from the target (r(tf) free on |rf|";
}  // namespace

bool ShowsOutOfReach(std::string_view reason) {
  return reason.rfind(kClosestApproachVerdict, 0) == 0 ||
         reason.find(std::string("infeasible (") + kClosestApproachVerdict) != std::string_view::npos;
}

bool ShowsTargetUnreachable(std::string_view reason) {
  return ShowsOutOfReach(reason) && reason.find(kTargetVerdictTail) != std::string_view::npos;
}

bool CaseSolver::Options::ReachCheck::IsValid(std::string* why) const {
  if (!(miss_weight > 0) || !std::isfinite(miss_weight)) {
    if (why) *why = "miss_weight: must be finite and > 0";
    return false;
  }
  if (!(infeasible_miss_m > 0) || !std::isfinite(infeasible_miss_m)) {
    if (why) *why = "infeasible_miss_m: must be finite and > 0";
    return false;
  }
  return true;
}

bool CaseSolver::Options::HeatCheck::IsValid(std::string* why) const {
  if (!(weight > 0) || !std::isfinite(weight)) {
    if (why) *why = "weight: must be finite and > 0";
    return false;
  }
  if (!(infeasible_excess_mj_m2 > 0) || !std::isfinite(infeasible_excess_mj_m2)) {
    if (why) *why = "infeasible_excess_mj_m2: must be finite and > 0";
    return false;
  }
  return true;
}

namespace {
// A stage figure summed over a solve's stages.
template <class T>
T SumOverStages(const std::vector<StageRecord>& stages, T StageRecord::*member) {
  T sum{};
  for (const StageRecord& s : stages) sum += s.*member;
  return sum;
}
}  // namespace

int CaseResult::TotalIterations() const { return SumOverStages(stages, &StageRecord::iterations); }

int CaseResult::Fallbacks() const {
  return static_cast<int>(std::count_if(stages.begin(), stages.end(), [](const StageRecord& s) {
    return !s.fallback_reason.empty();
  }));
}

std::string CaseResult::FirstFallbackReason() const {
  for (const StageRecord& s : stages)
    if (!s.fallback_reason.empty()) return s.fallback_reason;
  return "";
}

int CaseResult::TotalFactorizations() const {
  return SumOverStages(stages, &StageRecord::factorizations);
}

int CaseResult::TotalAnalyses() const {
  return SumOverStages(stages, &StageRecord::analyses);
}

double CaseResult::TotalFactorizationSeconds() const {
  return SumOverStages(stages, &StageRecord::factorization_seconds);
}

std::string CaseResult::WatchdogReason() const {
  for (const StageRecord& s : stages)
    if (s.status == SolveStatus::kWatchdog)
      return "watchdog: " + std::to_string(TotalIterations()) + " iterations in all, at " + s.stage +
             " M=" + std::to_string(s.nodes) + " (" + std::to_string(s.iterations) + " there)";
  return "";
}

CaseSeed CaseResult::AsSeed(const CavParameters& params) const {
  return CaseSeed{params, mesh, PointOf(summary)};
}

namespace {
CaseResult AdoptUnguarded(const CavParameters& params, const Mesh& mesh,
                          const StartPoint& solution, const std::string& source,
                          const std::optional<ReportedFigures>& reported) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.nodes = mesh.NumNodes();
  r.mesh = mesh;
  r.seed_source = source;
  const CavTranscription to(params, mesh);
  if (solution.x.size() != to.NumVariables() || !solution.x.allFinite()) {
    r.summary.status = SolveStatus::kInvalidInput;
    r.summary.message = "adopted solution: wrong size or non-finite";
    return r;
  }
  IpoptSolver::Summary& s = r.summary;
  s.status = SolveStatus::kConverged;
  s.message = "adopted (" + source + ")";
  s.x = solution.x;
  s.lambda = solution.lambda;
  s.z_lo = solution.z_lo;
  s.z_up = solution.z_up;
  s.objective = to.Cost(s.x);
  s.max_violation = MaxViolation(to, s.x);
  if (reported) {  // as Ipopt reported them when it found the solution
    s.objective = reported->objective;
    s.scaled_violation = reported->scaled_violation;
    s.dual_infeasibility = reported->dual_infeasibility;
  }
  FinishStage({}, CavProblem(params), to, std::nullopt, &r);
  r.stages.push_back({r.nodes, mesh.NumSegments(), s.status, 0, 0.0, s.objective, "adopted", {}, "", 0, 0.0, 0, 0, std::nullopt});
  r.total_seconds = SecondsSince(t0);
  return r;
}

// The stages of one solve into r: seed, ladder, (the limit path), refine.
// With `via_path` the limit path tightens the heat-load limit before the
// refine stage: from a guess, after a ladder climbed without the limit;
// from a seed, from the seed's own heat load.
CaseResult SolveStages(const CaseSolver::Options& options, const CavParameters& params, int nodes,
                       const CaseSeed* seed, bool via_path, CaseResult r) {
  CaseStart start = SeedStage(options, params, nodes, seed, &r);
  CavParameters ladder = params;
  if (via_path && !seed) ladder.heat_load_max.reset();
  if (!LadderStage(options, CavProblem(ladder), &start, &r)) return r;
  if (via_path && !(seed ? SeedLimitPathStage(options, params, &start, &r)
                         : LimitPathStage(options, params, &start, &r)))
    return r;
  RefineStage(options, CavProblem(params), start, &r);
  return r;
}

// How far a converged result's r(tf) lies from rf [m] (its decoded
// trajectory's last node).
double TargetMiss(const CavParameters& params, const CaseResult& r) {
  return (r.trajectory->Node(r.trajectory->NumNodes() - 1).head<3>() - params.rf).norm();
}

// A closest-approach problem after the direct solve failed: the case with
// one requirement moved into the cost (`relaxed`), and how far its answer
// ends from that requirement (`excess`, in the unit of `infeasible_above`).
struct Approach {
  CavParameters relaxed;
  std::function<double(const CaseResult&)> excess;
  double infeasible_above = 0.0;
  // From the excess: the verdict (after kClosestApproachVerdict) and the
  // note on a solve from the approach; each is followed by how the direct
  // solve ended.
  std::function<std::string(double)> verdict, from;
  // Solved on the seed's own mesh (an adaptive seed's, where its solution
  // is feasible) rather than interpolated onto the starting mesh.
  bool on_seed_mesh = false;
};

std::string Printf(const char* format, double value) {
  char text[200];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The closest approach is solved unrefined: it only has to say how far the
// requirement is, and refining it (measured on a 200 km target: 13 passes
// to 1250 nodes) costs more than the classification is worth; the case's
// own solve from it refines as any solve does. Its start is the direct
// solve's, which is feasible for it when it is a neighbour's solution. The
// heat check solves it on that neighbour's mesh: a heat-limited solution
// refines to hundreds of nodes, and interpolated onto the 81-node starting
// mesh it no longer keeps its heat load (measured at q_min = 47.88 kPa from
// the 1325 MJ/m^2 case: 1336.2 there, 1258.8 on its own 431 nodes).
CaseResult ClosestApproachStage(const CaseSolver::Options& options, const CavParameters& params,
                                int nodes, const CaseSeed* seed, const Approach& a,
                                CaseResult direct) {
  const std::string ended = ToString(direct.summary.status);
  CaseSolver::Options unrefined = options;
  unrefined.mesh.refinement.max_passes = 0;
  if (a.on_seed_mesh) unrefined.start_on_seed_mesh = true;
  CaseResult near;
  near.nodes = nodes;
  near.given = direct.given;
  near = SolveStages(unrefined, a.relaxed, nodes, seed, false, std::move(near));
  if (!near.Converged()) {  // no evidence either way: the direct result stands
    direct.summary.message += std::string(" (closest approach: ") + ToString(near.summary.status) + ")";
    direct.stages.insert(direct.stages.end(), near.stages.begin(), near.stages.end());
    return direct;
  }
  std::vector<StageRecord> stages = std::move(direct.stages);
  stages.insert(stages.end(), near.stages.begin(), near.stages.end());
  const double excess = a.excess(near);
  if (excess > a.infeasible_above) {
    near.summary.status = SolveStatus::kInfeasible;
    near.summary.message = kClosestApproachVerdict + a.verdict(excess) + ended + ")";
    near.stages = std::move(stages);
    near.certificate.reset();  // of the relaxed problem, not of the case
    near.sensitivities.clear();
    return near;
  }
  CaseSolver::Options o = options;
  o.start_on_seed_mesh = true;  // where the closest approach lives
  const CaseSeed from{a.relaxed, near.mesh, PointOf(near.summary)};
  CaseResult at;
  at.nodes = nodes;
  at.given = near.given;
  at.stages = std::move(stages);
  at = SolveStages(o, params, nodes, &from, false, std::move(at));
  at.summary.message += " (from the closest approach, " + a.from(excess) + ended + ")";
  at.seed_source = direct.seed_source;
  if (!at.guess) at.guess = std::move(direct.guess);
  return at;
}

// The reach check (CaseSolver::Options::ReachCheck): r(tf) free on |rf|,
// the miss squared in the cost.
Approach TargetApproach(const CaseSolver::Options& options, const CavParameters& params) {
  Approach a{params, [params](const CaseResult& r) { return TargetMiss(params, r); },
             options.reach.infeasible_miss_m,
             [](double m) {
               return Printf("%.3f", m / 1000.0) + kTargetVerdictTail +
                      ": converged; the solve at the target ended ";
             },
             [](double m) {
               return Printf("%.3f m from the target, after the solve at the target ended ", m);
             }};
  a.relaxed.target_miss_weight = options.reach.miss_weight;
  return a;
}

// The heat check (CaseSolver::Options::HeatCheck): the heat-load limit
// dropped, the heat load in the cost; the excess in MJ/m^2.
Approach HeatApproach(const CaseSolver::Options& options, const CavParameters& params) {
  const double limit = *params.heat_load_max;
  Approach a{params,
             [limit](const CaseResult& r) { return r.metrics.heat_load_mj_m2 - limit / 1e6; },
             options.heat.infeasible_excess_mj_m2,
             [](double q) {
               return Printf("%.3f MJ/m^2 of heat load above Q_max (Q in the cost, its limit"
                             " dropped: converged; the solve at the limit ended ", q);
             },
             [](double q) {
               return Printf(q < 0 ? "%.3f MJ/m^2 of heat load below Q_max, after the solve at the"
                                     " limit ended "
                                   : "%.3f MJ/m^2 of heat load above Q_max, after the solve at the"
                                     " limit ended ",
                             std::abs(q));
             }};
  a.relaxed.heat_load_weight = options.heat.weight;
  a.on_seed_mesh = true;
  return a;
}

CaseResult SolveUnguarded(const CaseSolver::Options& options, const CavParameters& params,
                          int nodes, const CaseSeed* seed) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.nodes = nodes;
  r.given = StageSettings::Of(options.ipopt);
  std::string why;
  if (!options.IsValid(&why) || !params.IsValid(&why) || nodes < 3) {
    if (nodes < 3) why = "nodes: must be >= 3";
    r.summary.status = SolveStatus::kInvalidInput;
    r.summary.message = why;
    return r;
  }
  // A seed over the case's heat-load limit is tightened to it along the
  // limit path, from the seed's own load (LimitPath::Options::from_seeds).
  // A guess start of a heat-limited case that fails at its limit is solved
  // again by the limit path (issue 34; limit_path.hpp), the failed stages
  // kept in the record before the path's.
  const bool seed_path = TakesSeedLimitPath(options, params, seed);
  r = SolveStages(options, params, nodes, seed, seed_path, std::move(r));
  if (TakesLimitPath(options, params, seed) && !r.Converged() &&
      r.summary.status != SolveStatus::kWatchdog) {
    const SolveStatus direct = r.summary.status;
    CaseResult path;
    path.nodes = nodes;
    path.given = r.given;
    path.stages = std::move(r.stages);
    r = SolveStages(options, params, nodes, seed, true, std::move(path));
    r.summary.message +=
        " (limit path, after the solve at the limit ended " + std::string(ToString(direct)) + ")";
  }
  if (options.reach.enabled && !r.Converged() && r.summary.status != SolveStatus::kWatchdog)
    r = ClosestApproachStage(options, params, nodes, seed, TargetApproach(options, params),
                             std::move(r));
  if (options.heat.enabled && params.heat_load_max && !r.Converged() &&
      r.summary.status != SolveStatus::kWatchdog && !ShowsOutOfReach(r.summary.message))
    r = ClosestApproachStage(options, params, nodes, seed, HeatApproach(options, params),
                             std::move(r));
  r.total_seconds = SecondsSince(t0);
  if (options.verify) VerifyAndRefine(options, params, &r);
  return r;
}

// An exception from below (a transcription of an unusable case, a bad seed
// grid) becomes the result's status and message: outcomes are data.
CaseResult Failed(int nodes, SolveStatus status, const std::string& what) {
  CaseResult r;
  r.nodes = nodes;
  r.summary.status = status;
  r.summary.message = what;
  return r;
}
}  // namespace

void VerifyCase(const CavParameters& params, const PropagationOptions& options, CaseResult* r) {
  if (!r->trajectory) return;
  const auto t0 = std::chrono::steady_clock::now();
  r->verification = VerifyByPropagation(params, *r->trajectory, options);
  r->total_seconds += SecondsSince(t0);
}

void VerifyAndRefine(const CaseSolver::Options& options, const CavParameters& params, CaseResult* r) {
  VerifyCase(params, options.verification, r);
  if (options.mesh.kind != MeshOptions::Kind::kAdaptive || !(options.verify_max_miss_m > 0)) return;
  CaseSolver::Options o = options;
  o.verify = false;
  o.start_on_seed_mesh = true;
  for (int round = 0; round < options.verify_refine_rounds; ++round) {
    if (!r->Converged() || !r->verification || !(r->verification->e_pos_m > options.verify_max_miss_m))
      return;
    o.mesh.refinement.tolerance /= 3.0;
    const CaseSeed seed = r->AsSeed(params);
    CaseResult t = SolveCase(o, params, r->nodes, &seed);
    VerifyCase(params, options.verification, &t);
    char text[96];
    std::snprintf(text, sizeof text, " (RK4 missed by %.1f m: refined at mesh tolerance %.1e, ",
                  r->verification->e_pos_m, o.mesh.refinement.tolerance);
    std::string note = text;
    if (t.verification) {
      std::snprintf(text, sizeof text, "%.1f m", t.verification->e_pos_m);
      note += text;
    } else {
      note += "not verified";
    }
    if (!t.Converged()) note += std::string(", ") + ToString(t.summary.status);
    if (!t.Converged() || !t.verification || !(t.verification->e_pos_m < r->verification->e_pos_m)) {
      r->summary.message += note + "; the first answer is kept)";
      r->total_seconds += t.total_seconds;
      return;
    }
    note += ")";
    AppendPasses(std::move(t.passes), &r->passes);
    t.passes = std::move(r->passes);
    t.stages.insert(t.stages.begin(), r->stages.begin(), r->stages.end());
    t.total_seconds += r->total_seconds;
    t.summary.message += note;
    t.seed_source = r->seed_source;
    t.guess = std::move(r->guess);
    t.given = r->given;
    t.mesh_tolerance_met = t.Converged() && t.MaxMeshError() <= options.mesh.refinement.tolerance;
    *r = std::move(t);
  }
}

CaseResult AdoptSolution(const CavParameters& params, const Mesh& mesh, const StartPoint& solution,
                         const std::string& source, const std::optional<ReportedFigures>& reported) {
  try {
    return AdoptUnguarded(params, mesh, solution, source, reported);
  } catch (const std::invalid_argument& e) {
    return Failed(mesh.NumNodes(), SolveStatus::kInvalidInput, e.what());
  } catch (const std::exception& e) {
    return Failed(mesh.NumNodes(), SolveStatus::kInternalError, e.what());
  }
}

CaseResult SolveCase(const CaseSolver::Options& options, const CavParameters& params, int nodes,
                     const CaseSeed* seed) {
  try {
    if (!options.ipopt.kkt_analysis_cache) {
      // The case's calls share their analyses: rungs, passes and retries on
      // one mesh are analyzed once.
      CaseSolver::Options with_cache = options;
      with_cache.ipopt.kkt_analysis_cache = std::make_shared<kkt::AnalysisCache>();
      return SolveUnguarded(with_cache, params, nodes, seed);
    }
    return SolveUnguarded(options, params, nodes, seed);
  } catch (const std::invalid_argument& e) {
    return Failed(nodes, SolveStatus::kInvalidInput, e.what());
  } catch (const std::exception& e) {
    return Failed(nodes, SolveStatus::kInternalError, e.what());
  }
}

namespace {
std::string Describe(const StageSettings& st) {
  char b[160];
  std::snprintf(b, sizeof b, "%s (ordering %d), max %d it, tol %.0e", st.linear_solver.c_str(),
                st.mumps_pivot_order, st.max_iterations, st.tolerance);
  return b;
}
}  // namespace

bool CaseResult::IsSolutionUsable() const { return decoded.has_value(); }

std::string CaseResult::Report() const {
  std::ostringstream s;
  char line[200];
  s << summary.Report();
  std::snprintf(line, sizeof line, "%-22s %d (%s)\n", "Nodes", nodes, seed_source.c_str());
  s << line;
  if (mesh.NumSegments() > 1 || passes.size() > 1) {
    std::snprintf(line, sizeof line, "%-22s %d segments, max error %.2e%s\n", "Mesh",
                  mesh.NumSegments(), MaxMeshError(),
                  mesh_tolerance_met ? "" : " (tolerance not met)");
    s << line;
  }
  if (!given.linear_solver.empty()) {
    std::snprintf(line, sizeof line, "%-22s %s\n", "Ipopt settings given", Describe(given).c_str());
    s << line;
  }
  for (const StageRecord& st : stages) {
    std::snprintf(line, sizeof line, "  stage M=%-4d K=%-3d %-18s %4d it %8.3f s  J=%.6e",
                  st.nodes, st.segments, ToString(st.status), st.iterations, st.seconds, st.cost);
    s << line;
    if (st.stage == "limit")
      s << (st.heat_load_max ? "  heat-load limit " + FormatHeatLoadLimit(*st.heat_load_max)
                             : std::string("  without the heat-load limit"));
    // What the stage changed of the settings asked for (its own rule).
    if (!given.linear_solver.empty() && !st.used.linear_solver.empty() && !(st.used == given))
      s << "  used: " << Describe(st.used);
    s << "\n";
    if (!st.fallback_reason.empty()) s << "    fell back to MUMPS: " << st.fallback_reason << "\n";
  }
  if (const std::string w = WatchdogReason(); !w.empty())
    s << std::left << std::setw(23) << "Watchdog" << w << "\n";
  if (passes.size() > 1)
    for (const MeshPass& p : passes) {
      std::snprintf(line, sizeof line, "  mesh pass %d: M=%-4d K=%-3d %4d it %7.3f s  error %.2e  %s",
                    p.pass, p.mesh.NumNodes(), p.mesh.NumSegments(), p.iterations, p.seconds,
                    p.max_error, ToString(p.status));
      s << line << (p.start.empty() ? "" : ", " + p.start) << "\n";
    }
  const SolutionMetrics& m = metrics;
  std::snprintf(line, sizeof line, "%-22s %.6e (T1 %.4e, T2 %.4e, T3 %.4e)\n", "Cost J", m.cost_J,
                m.term1, m.term2, m.term3);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.2f s\n", "tf", m.tf_s);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.3f deg\n", "alpha max", m.alpha_max_deg);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.1f MJ/m^2\n", "Heat load", m.heat_load_mj_m2);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.2f / %.2f kPa\n", "q min / max", m.min_q_kpa,
                m.max_q_kpa);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.2f g\n", "Max load", m.max_accel_g);
  s << line;
  std::snprintf(line, sizeof line, "%-22s %.1f km\n", "Max crosstrack", m.max_crosstrack_km);
  s << line;
  if (certificate) {
    std::snprintf(line, sizeof line, "%-22s %s (H spread %.2e, transversality %.2e)\n",
                  "Certificate", certificate->passed ? "pass" : "fail",
                  certificate->hamiltonian_spread, certificate->MaxTransversality());
    s << line;
    if (!certificate->passed) s << "  " << certificate->verdict << "\n";
  }
  if (verification) {
    std::snprintf(line, sizeof line, "%-22s e_pos %.3f m, e_speed %.3f m/s (impact %.2f s)\n",
                  "RK4 verification", verification->e_pos_m, verification->e_speed_mps,
                  verification->impact_time_s);
    s << line;
  }
  std::snprintf(line, sizeof line, "%-22s %.3f s\n", "Total time", total_seconds);
  s << line;
  return s.str();
}

}  // namespace cavopt
