#include "core/case_solve_stages.hpp"

#include <algorithm>
#include <chrono>

#include "core/continuation.hpp"
#include "core/mesh_error.hpp"

namespace cavopt {

StartPoint PointOf(const IpoptSolver::Summary& s) {
  return StartPoint{s.x, s.lambda, s.z_lo, s.z_up};
}

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

std::string SeedName(const Mesh& mesh) {
  std::string name = "seed(M=" + std::to_string(mesh.NumNodes());
  if (mesh.NumSegments() > 1) name += ",K=" + std::to_string(mesh.NumSegments());
  return name + ")";
}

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

StageRecord RecordOf(const Mesh& mesh, const IpoptSolver::Summary& s, const char* stage,
                     const IpoptSolver::Options& used) {
  return {mesh.NumNodes(), mesh.NumSegments(), s.status, s.iterations, s.solve_seconds,
          s.objective, stage, StageSettings::Of(used)};
}

// What ends refinement after a converged pass with this estimate: "" = go on
// to *next.
std::string WhyStop(const CaseSolver::Options& options, const Mesh& mesh, const MeshPass& mp,
                    std::optional<Mesh>* next) {
  const MeshRefinement::Options& ro = options.mesh.refinement;
  if (mp.max_error <= ro.tolerance) return "";
  if (mp.pass >= ro.max_passes)
    return "mesh tolerance not met after " + std::to_string(mp.pass) + " refinement passes";
  *next = options.refinement_rule(mesh, mp.errors, ro, &mp.peaks);
  if ((*next)->NumNodes() > ro.max_nodes)
    return "mesh tolerance not met: the next mesh would have " +
           std::to_string((*next)->NumNodes()) + " nodes (mesh_max_nodes " +
           std::to_string(ro.max_nodes) + ")";
  return "";
}

// One pass: the solve on `to` and its error estimate.
MeshPass SolvePass(const CaseSolver::Options& options, const CavTranscription& to, int pass,
                   const StartPoint& start, IpoptSolver::Summary* s, CaseResult* r) {
  const auto t_pass = std::chrono::steady_clock::now();
  const IpoptSolver::Options io = PassSettings(options, to.mesh(), pass);
  IpoptSolver::Solve(io, to, start, s);
  r->stages.push_back(RecordOf(to.mesh(), *s, "pass", io));
  MeshPass mp{pass, to.mesh(), s->status, s->iterations, 0.0, s->objective, 0.0, {}, {}};
  if (s->x.size() == to.NumVariables() && s->x.allFinite()) {
    mp.errors = EstimateMeshError(to, s->x, &mp.peaks);
    for (double e : mp.errors) mp.max_error = std::max(mp.max_error, e);
  }
  mp.seconds = SecondsSince(t_pass);
  return mp;
}

}  // namespace

StageSettings StageSettings::Of(const IpoptSolver::Options& o) {
  return {o.linear_solver, o.mumps_pivot_order, o.max_iterations, o.tolerance};
}

IpoptSolver::Options RungSettings(const CaseSolver::Options& options) {
  IpoptSolver::Options io = options.ipopt;
  io.append_output = true;  // every rung and pass in the log
  io.tolerance = std::max(io.tolerance, options.ladder_tolerance);
  return io;
}

IpoptSolver::Options PassSettings(const CaseSolver::Options& options, const Mesh& mesh, int pass) {
  IpoptSolver::Options io = options.ipopt;
  io.append_output = true;
  if (mesh.NumSegments() > 1) io.mumps_pivot_order = options.segmented_mumps_pivot_order;
  if (pass > 0)
    io.max_iterations = std::min(io.max_iterations, options.mesh.refinement.pass_max_iterations);
  return io;
}

CaseStart SeedStage(const CaseSolver::Options& options, const CavParameters& params, int nodes,
                    const CaseSeed* seed, CaseResult* r) {
  CaseStart start;
  // A case starts on its own starting mesh unless asked to start on its
  // seed's (start_on_seed_mesh): that was measured no faster over the
  // adaptive thesis study's first solves and moved six of its cases to worse
  // optima (1100 MJ/m^2 failed).
  const bool adaptive = options.mesh.kind == MeshOptions::Kind::kAdaptive;
  const bool on_seed = seed && options.start_on_seed_mesh && adaptive;
  start.target = on_seed ? seed->mesh : StartingMesh(options.mesh, nodes);
  if (seed) {
    start.from.emplace(seed->params, seed->mesh);
    start.point = seed->point;
    r->seed_source = SeedName(seed->mesh);
  } else {
    r->guess = GenerateInitialGuess(params, options.guess);
    r->seed_source = "guess";
    for (int m : adaptive ? options.adaptive_ladder : options.ladder)
      if (m < nodes) start.rungs.push_back(m);
  }
  return start;
}

bool LadderStage(const CaseSolver::Options& options, const CavParameters& params,
                 CaseStart* start, CaseResult* r) {
  const IpoptSolver::Options io = RungSettings(options);
  for (int m : start->rungs) {
    CavTranscription to(params, m - 1);
    const StartPoint from = start->from ? TransferSolution(*start->from, start->point, to)
                                        : StartPoint{to.Sample(r->guess->trajectory), {}, {}, {}};
    IpoptSolver::Summary s;
    IpoptSolver::Solve(io, to, from, &s);
    r->stages.push_back(RecordOf(to.mesh(), s, "rung", io));
    if (!s.Converged()) {  // a failed rung: the case fails with that reason
      r->summary = std::move(s);
      r->summary.message += " (at continuation rung M=" + std::to_string(m) + ")";
      return false;
    }
    start->point = PointOf(s);
    start->from.emplace(std::move(to));
  }
  return true;
}

void RefineStage(const CaseSolver::Options& options, const CavParameters& params,
                 const CaseStart& start, CaseResult* r) {
  const bool adaptive = options.mesh.kind == MeshOptions::Kind::kAdaptive;
  std::optional<CavTranscription> to(std::in_place, params, start.target);
  StartPoint point = start.from ? TransferSolution(*start.from, start.point, *to)
                                : StartPoint{to->Sample(r->guess->trajectory), {}, {}, {}};
  std::optional<CavTranscription> kept;  // the last converged pass
  IpoptSolver::Summary kept_summary;
  std::vector<double> kept_errors;
  std::string note;
  for (int pass = 0;; ++pass) {
    IpoptSolver::Summary s;
    const MeshPass mp = SolvePass(options, *to, pass, point, &s, r);
    r->passes.push_back(mp);
    if (!s.Converged() && kept) {  // a refined mesh failed: keep the last good one
      note = "refinement pass " + std::to_string(pass) + " ended " + ToString(s.status) +
             "; the solution of pass " + std::to_string(pass - 1) + " is kept";
      break;
    }
    kept = std::move(to);
    kept_summary = std::move(s);
    kept_errors = mp.errors;
    if (!adaptive || !kept_summary.Converged()) break;
    std::optional<Mesh> next;
    note = WhyStop(options, kept->mesh(), mp, &next);
    if (!next || !note.empty()) break;
    to.emplace(params, *next);
    point = TransferSolution(*kept, PointOf(kept_summary), *to);
  }
  r->summary = std::move(kept_summary);
  if (!note.empty()) r->summary.message += " (" + note + ")";
  FinishStage(options.certificate, *kept, std::move(kept_errors), r);
  r->mesh_tolerance_met =
      !adaptive || (r->summary.Converged() && r->MaxMeshError() <= options.mesh.refinement.tolerance);
}

void FinishStage(const SolutionCertificate::Options& certificate,
                 const CavTranscription& to, std::optional<std::vector<double>> errors,
                 CaseResult* r) {
  r->mesh = to.mesh();
  r->nodes = r->mesh.NumNodes();
  r->scheme = to.Scheme();
  r->layout = to.LayoutVersion();
  const Eigen::VectorXd& x = r->summary.x;
  if (x.size() != to.NumVariables()) return;
  r->trajectory = to.Decode(x);
  r->metrics = ComputeMetrics(to, x);
  Certify(certificate, to, r);
  r->mesh_errors = errors ? std::move(*errors) : EstimateMeshError(to, x);
}

}  // namespace cavopt
