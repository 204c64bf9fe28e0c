#include "core/case_solver.hpp"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "core/continuation.hpp"
#include "core/mesh_error.hpp"

namespace cavopt {

namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
StartPoint PointOf(const IpoptSolver::Summary& s) {
  return StartPoint{s.x, s.lambda, s.z_lo, s.z_up};
}
}  // namespace

bool MeshOptions::IsValid(std::string* why) const {
  if (segments < 1 || segments > kMaxSegments) {
    if (why) *why = "segments: must lie in [1, " + std::to_string(kMaxSegments) + "]";
    return false;
  }
  return refinement.IsValid(why);
}

Mesh StartingMesh(const MeshOptions& options, int nodes) {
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
  if (!(ladder_tolerance > 0)) {
    if (why) *why = "ladder_tolerance: must be > 0";
    return false;
  }
  return verification.IsValid(why);
}

int CaseResult::TotalIterations() const {
  int n = 0;
  for (const StageRecord& s : stages) n += s.iterations;
  return n;
}

CaseSeed CaseResult::AsSeed(const CavParameters& params) const {
  return CaseSeed{params, mesh, PointOf(summary)};
}

namespace {
// The certificate and sensitivities of the solution in r->summary (issue 15).
void Certify(const SolutionCertificate::Options& options, const CavTranscription& to,
             CaseResult* r) {
  const IpoptSolver::Summary& s = r->summary;
  // Only a KKT point has them: at an unconverged iterate the multipliers
  // certify nothing and the envelope theorem does not hold.
  if (!s.Converged() || s.lambda.size() != to.NumConstraints()) return;
  const StartPoint point{s.x, s.lambda, s.z_lo, s.z_up};
  r->certificate = CertifySolution(options, to, point);
  r->sensitivities = CostSensitivities(to, point);
}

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
  r.trajectory = to.Decode(s.x);
  r.metrics = ComputeMetrics(to, s.x);
  Certify({}, to, &r);
  r.mesh_errors = EstimateMeshError(to, s.x);
  r.stages.push_back({r.nodes, mesh.NumSegments(), s.status, 0, 0.0, s.objective});
  r.total_seconds = Since(t0);
  return r;
}

std::string SeedName(const Mesh& mesh) {
  std::string name = "seed(M=" + std::to_string(mesh.NumNodes());
  if (mesh.NumSegments() > 1) name += ",K=" + std::to_string(mesh.NumSegments());
  return name + ")";
}

// The final rung: one solve on a fixed mesh, or the refinement loop.
void SolveOnMesh(const CaseSolver::Options& options, const CavParameters& params,
                 const Mesh& start_mesh, StartPoint start, CaseResult* r) {
  const MeshOptions& mo = options.mesh;
  const bool adaptive = mo.kind == MeshOptions::Kind::kAdaptive;
  Mesh mesh = start_mesh;
  std::optional<CavTranscription> kept;  // the last converged pass
  IpoptSolver::Summary kept_summary;
  std::vector<double> kept_errors;
  std::string note;
  for (int pass = 0;; ++pass) {
    const auto t_pass = std::chrono::steady_clock::now();
    CavTranscription to(params, mesh);
    IpoptSolver::Options io = options.ipopt;
    io.append_output = true;  // every rung and pass in the log
    if (mesh.NumSegments() > 1) io.mumps_pivot_order = options.segmented_mumps_pivot_order;
    if (pass > 0)
      io.max_iterations = std::min(io.max_iterations, mo.refinement.pass_max_iterations);
    IpoptSolver::Summary s;
    IpoptSolver::Solve(io, to, start, &s);
    r->stages.push_back(
        {mesh.NumNodes(), mesh.NumSegments(), s.status, s.iterations, s.solve_seconds, s.objective});
    MeshPass mp{pass, mesh, s.status, s.iterations, 0.0, s.objective, 0.0, {}, {}};
    if (s.x.size() == to.NumVariables() && s.x.allFinite()) {
      mp.errors = EstimateMeshError(to, s.x, &mp.peaks);
      for (double e : mp.errors) mp.max_error = std::max(mp.max_error, e);
    }
    mp.seconds = Since(t_pass);
    r->passes.push_back(mp);
    const double tol = mo.refinement.tolerance;
    if (!s.Converged() && kept) {  // a refined mesh failed: keep the last good one
      note = "refinement pass " + std::to_string(pass) + " ended " + ToString(s.status) +
             "; the solution of pass " + std::to_string(pass - 1) + " is kept";
      break;
    }
    kept.emplace(std::move(to));
    kept_summary = std::move(s);
    kept_errors = mp.errors;
    if (!adaptive || !kept_summary.Converged()) break;
    // Stop here: met, out of passes, or the next mesh too large.
    std::string why_stop;
    std::optional<Mesh> next;
    if (mp.max_error > tol) {
      if (pass >= mo.refinement.max_passes) {
        why_stop = "mesh tolerance not met after " + std::to_string(pass) + " refinement passes";
      } else {
        next = RefineMesh(mesh, mp.errors, mo.refinement, &mp.peaks);
        if (next->NumNodes() > mo.refinement.max_nodes)
          why_stop = "mesh tolerance not met: the next mesh would have " +
                     std::to_string(next->NumNodes()) + " nodes (mesh_max_nodes " +
                     std::to_string(mo.refinement.max_nodes) + ")";
      }
    }
    if (mp.max_error <= tol || !why_stop.empty()) {
      note = why_stop;
      break;
    }
    const CavTranscription next_to(params, *next);
    start = TransferSolution(*kept, PointOf(kept_summary), next_to);
    mesh = *next;
  }
  const CavTranscription& to = *kept;
  r->summary = std::move(kept_summary);
  r->mesh = to.mesh();
  r->nodes = r->mesh.NumNodes();
  if (!note.empty()) r->summary.message += " (" + note + ")";
  if (r->summary.x.size() == to.NumVariables()) {
    r->trajectory = to.Decode(r->summary.x);
    r->metrics = ComputeMetrics(to, r->summary.x);
    Certify(options.certificate, to, r);
    r->mesh_errors = std::move(kept_errors);  // the kept pass's estimate
  }
  r->mesh_tolerance_met =
      !adaptive || (r->summary.Converged() && r->MaxMeshError() <= mo.refinement.tolerance);
}

CaseResult SolveUnguarded(const CaseSolver::Options& options, const CavParameters& params,
                          int nodes, const CaseSeed* seed) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.nodes = nodes;
  std::string why;
  if (!options.IsValid(&why) || !params.IsValid(&why) || nodes < 3) {
    if (nodes < 3) why = "nodes: must be >= 3";
    r.summary.status = SolveStatus::kInvalidInput;
    r.summary.message = why;
    return r;
  }
  // A case starts on its own starting mesh unless asked to start on its
  // seed's (start_on_seed_mesh): that was measured no faster over the
  // adaptive thesis study's first solves and moved six of its cases to worse
  // optima (1100 MJ/m^2 failed).
  const bool on_seed = seed && options.start_on_seed_mesh &&
                       options.mesh.kind == MeshOptions::Kind::kAdaptive;
  const Mesh target = on_seed ? seed->mesh : StartingMesh(options.mesh, nodes);

  // The starting rung: a seed's mesh, or the guess sampled on the first rung.
  std::optional<CavTranscription> from;
  StartPoint point;
  std::vector<int> rungs;
  if (seed) {
    from.emplace(seed->params, seed->mesh);
    point = seed->point;
    r.seed_source = SeedName(seed->mesh);
  } else {
    r.guess = GenerateInitialGuess(params, options.guess);
    r.seed_source = "guess";
    const bool adaptive = options.mesh.kind == MeshOptions::Kind::kAdaptive;
    for (int m : adaptive ? options.adaptive_ladder : options.ladder)
      if (m < nodes) rungs.push_back(m);
  }

  // Continuation rungs: single segments that only make a seed.
  for (int m : rungs) {
    CavTranscription to(params, m - 1);
    StartPoint start = from ? TransferSolution(*from, point, to)
                            : StartPoint{to.Sample(r.guess->trajectory), {}, {}, {}};
    IpoptSolver::Options io = options.ipopt;
    io.append_output = true;  // every rung and pass in the log
    io.tolerance = std::max(io.tolerance, options.ladder_tolerance);
    IpoptSolver::Summary s;
    IpoptSolver::Solve(io, to, start, &s);
    r.stages.push_back({m, 1, s.status, s.iterations, s.solve_seconds, s.objective});
    if (!s.Converged()) {  // a failed rung: the case fails with that reason
      r.summary = std::move(s);
      r.summary.message += " (at continuation rung M=" + std::to_string(m) + ")";
      r.total_seconds = Since(t0);
      return r;
    }
    point = PointOf(s);
    from.emplace(to);
  }
  const CavTranscription first(params, target);
  StartPoint start = from ? TransferSolution(*from, point, first)
                          : StartPoint{first.Sample(r.guess->trajectory), {}, {}, {}};
  SolveOnMesh(options, params, target, std::move(start), &r);
  r.total_seconds = Since(t0);
  if (options.verify) VerifyCase(params, options.verification, &r);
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
  r->total_seconds += Since(t0);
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
    return SolveUnguarded(options, params, nodes, seed);
  } catch (const std::invalid_argument& e) {
    return Failed(nodes, SolveStatus::kInvalidInput, e.what());
  } catch (const std::exception& e) {
    return Failed(nodes, SolveStatus::kInternalError, e.what());
  }
}

bool CaseResult::IsSolutionUsable() const { return trajectory.has_value(); }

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
  for (const StageRecord& st : stages) {
    std::snprintf(line, sizeof line, "  stage M=%-4d K=%-3d %-18s %4d it %8.3f s  J=%.6e\n",
                  st.nodes, st.segments, ToString(st.status), st.iterations, st.seconds, st.cost);
    s << line;
  }
  if (passes.size() > 1)
    for (const MeshPass& p : passes) {
      std::snprintf(line, sizeof line, "  mesh pass %d: M=%-4d K=%-3d %4d it %7.3f s  error %.2e\n",
                    p.pass, p.mesh.NumNodes(), p.mesh.NumSegments(), p.iterations, p.seconds,
                    p.max_error);
      s << line;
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
