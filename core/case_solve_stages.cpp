#include "core/case_solve_stages.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace cavopt {

StartPoint PointOf(const IpoptSolver::Summary& s) {
  return StartPoint{s.x, s.lambda, s.z_lo, s.z_up};
}

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

StageRecord RecordOf(const Mesh& mesh, const IpoptSolver::Summary& s, const char* stage,
                     const IpoptSolver::Options& used) {
  return {mesh.NumNodes(), mesh.NumSegments(), s.status, s.iterations, s.solve_seconds,
          s.objective, stage, StageSettings::Of(used), s.fallback_reason, s.factorizations,
          s.factorization_seconds, s.analyses, s.reused_analyses, std::nullopt};
}

// The watchdog's budget left for the next call: what the calls so far have
// not used of options.watchdog_iterations (at least one, so that the call
// that would pass it ends with kWatchdog), or 0 = none.
int WatchdogLeft(const CaseSolver::Options& options, const std::vector<StageRecord>& stages) {
  if (options.watchdog_iterations <= 0) return 0;
  int used = 0;
  for (const StageRecord& s : stages) used += s.iterations;
  return std::max(1, options.watchdog_iterations - used);
}

namespace {

std::string SeedName(const Mesh& mesh) {
  std::string name = "seed(M=" + std::to_string(mesh.NumNodes());
  if (mesh.NumSegments() > 1) name += ",K=" + std::to_string(mesh.NumSegments());
  return name + ")";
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

// After a refined mesh failed: the mesh the refinement rule makes from the
// last converged one at the tolerance sqrt(estimate x target), a smaller
// step toward the same target; none if that is the converged or the failed
// mesh again.
std::optional<Mesh> DampedStep(const CaseSolver::Options& options, const Mesh& converged,
                               const std::vector<double>& errors, const std::vector<double>& peaks,
                               const Mesh& failed) {
  MeshRefinement::Options damped = options.mesh.refinement;
  double worst = 0.0;
  for (double e : errors) worst = std::max(worst, e);
  if (!(worst > damped.tolerance) || !std::isfinite(worst)) return std::nullopt;
  damped.tolerance = std::sqrt(worst * damped.tolerance);
  Mesh m = options.refinement_rule(converged, errors, damped, &peaks);
  if (m == converged || m == failed) return std::nullopt;
  return m;
}

// One pass: the solve on `to` and its error estimate.
MeshPass SolvePass(const CaseSolver::Options& options, const TranscribedProblem& problem,
                   const Transcription& to, int pass, const StartPoint& start,
                   IpoptSolver::Summary* s, std::vector<StageRecord>* stages) {
  const auto t_pass = std::chrono::steady_clock::now();
  IpoptSolver::Options io = PassSettings(options, to.mesh(), pass);
  io.watchdog_iterations = WatchdogLeft(options, *stages);
  IpoptSolver::Solve(io, to, start, s);
  stages->push_back(RecordOf(to.mesh(), *s, "pass", io));
  MeshPass mp{pass, to.mesh(), s->status, s->iterations, 0.0, s->objective, 0.0, {}, {}, {}};
  if (s->x.size() == to.NumVariables() && s->x.allFinite()) {
    mp.errors = problem.EstimateMeshError(to, s->x, &mp.peaks);
    for (double e : mp.errors) mp.max_error = std::max(mp.max_error, e);
  }
  mp.seconds = SecondsSince(t_pass);
  return mp;
}

}  // namespace

void AppendPasses(std::vector<MeshPass> later, std::vector<MeshPass>* to) {
  const int offset = static_cast<int>(to->size());
  for (MeshPass& mp : later) {
    mp.pass += offset;
    to->push_back(std::move(mp));
  }
}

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

std::optional<SolutionCertificate> CertifyConverged(const SolutionCertificate::Options& options,
                                                    const TranscribedProblem& problem,
                                                    const Transcription& on,
                                                    const IpoptSolver::Summary& s) {
  // At an unconverged iterate the multipliers certify nothing (and the
  // envelope theorem behind the sensitivities does not hold).
  if (!s.Converged() || s.lambda.size() != on.NumConstraints()) return std::nullopt;
  return problem.Certify(options, on, PointOf(s));
}

RefinedSolve RefineLoop(const CaseSolver::Options& options, const TranscribedProblem& problem,
                        std::unique_ptr<Transcription> to, StartPoint point,
                        std::vector<StageRecord>* stages, std::vector<MeshPass>* passes) {
  const bool adaptive = options.mesh.kind == MeshOptions::Kind::kAdaptive;
  RefinedSolve out;  // out.kept: the last converged pass
  std::vector<double> kept_peaks;
  bool retried = false;
  std::string start;  // how the next pass starts, if not from the one before
  for (int pass = 0;; ++pass) {
    IpoptSolver::Summary s;
    MeshPass mp = SolvePass(options, problem, *to, pass, point, &s, stages);
    mp.start = std::exchange(start, std::string());
    passes->push_back(mp);
    if (!s.Converged() && out.kept) {  // a refined mesh failed
      // Issue 34: a damped step from the last converged pass (the mesh the
      // rule makes at a tolerance geometrically halfway between that pass's
      // estimate and the target), unless the watchdog or a deadline ended it.
      std::optional<Mesh> damped;
      // A damped step that fails itself ends refinement.
      if (adaptive && mp.start.empty() && s.status != SolveStatus::kWatchdog &&
          s.status != SolveStatus::kAbandoned)
        damped = DampedStep(options, out.kept->mesh(), out.errors, kept_peaks, to->mesh());
      if (damped) {
        retried = true;
        start = "damped step from pass " + std::to_string(out.kept_pass) + " (pass " +
                std::to_string(pass) + " ended " + ToString(s.status) + ")";
        to = problem.Transcribe(*damped);
        point = problem.Transfer(*out.kept, PointOf(out.summary), *to);
        continue;
      }
      out.note = "refinement pass " + std::to_string(pass) + " ended " + ToString(s.status) +
                 "; the solution of pass " + std::to_string(out.kept_pass) + " is kept" +
                 (retried ? " (a damped step was tried)" : "");
      break;
    }
    out.kept = std::move(to);
    out.kept_pass = pass;
    out.summary = std::move(s);
    out.errors = mp.errors;
    kept_peaks = mp.peaks;
    if (!adaptive || !out.summary.Converged()) break;
    std::optional<Mesh> next;
    out.note = WhyStop(options, out.kept->mesh(), mp, &next);
    if (!next || !out.note.empty()) break;
    to = problem.Transcribe(*next);
    point = problem.Transfer(*out.kept, PointOf(out.summary), *to);
  }
  return out;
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
    start.from = CavProblem(seed->params).Transcribe(seed->mesh);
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

StartPoint StartOn(const CavProblem& problem, const CaseStart& start, const Transcription& to,
                   const CaseResult& r) {
  if (start.from) return problem.Transfer(*start.from, start.point, to);
  return StartPoint{CavProblem::Of(to).Sample(r.guess->trajectory), {}, {}, {}};
}

bool LadderStage(const CaseSolver::Options& options, const CavProblem& problem,
                 CaseStart* start, CaseResult* r) {
  IpoptSolver::Options io = RungSettings(options);
  for (int m : start->rungs) {
    std::unique_ptr<Transcription> to = problem.Transcribe(Mesh::Single(m - 1));
    const StartPoint from = StartOn(problem, *start, *to, *r);
    io.watchdog_iterations = WatchdogLeft(options, r->stages);
    IpoptSolver::Summary s;
    IpoptSolver::Solve(io, *to, from, &s);
    r->stages.push_back(RecordOf(to->mesh(), s, "rung", io));
    if (!s.Converged()) {  // a failed rung: the case fails with that reason
      r->summary = std::move(s);
      r->summary.message += " (at continuation rung M=" + std::to_string(m) + ")";
      return false;
    }
    start->point = PointOf(s);
    start->from = std::move(to);
  }
  return true;
}

namespace {

// Whether an adaptive refinement ended with its tolerance met.
bool MetTolerance(const CaseSolver::Options& options, const RefinedSolve& d) {
  if (!d.summary.Converged() || d.errors.empty()) return false;
  return *std::max_element(d.errors.begin(), d.errors.end()) <= options.mesh.refinement.tolerance;
}

// Issue 34: a cold start whose starting mesh was too coarse for its first
// solve (it failed, or it alone converged and no refined mesh did, so the
// tolerance is unmet) starts again on the starting mesh's breaks with every
// segment at max_degree. Measured from the program's guess (nominal case):
// 36 nodes on 6 segments and 41 on 10 ended at the iteration limit, 25 on 5
// converged at J = 0.16 with an estimate of 9 and no refined pass converged;
// at degree 10 (61/6, 101/10, 51/5) each converges and meets the tolerance.
// None for seeded starts, a time or watchdog stop, or no refinement asked.
std::optional<Mesh> RaisedStart(const CaseSolver::Options& options, const CaseStart& start,
                                const RefinedSolve& done, const CaseResult& r) {
  const MeshRefinement::Options& ro = options.mesh.refinement;
  if (options.mesh.kind != MeshOptions::Kind::kAdaptive || r.seed_source != "guess" ||
      ro.max_passes == 0 || done.kept_pass != 0 || MetTolerance(options, done))
    return std::nullopt;
  const SolveStatus status = r.passes.empty() ? done.summary.status : r.passes.back().status;
  if (status == SolveStatus::kWatchdog || status == SolveStatus::kAbandoned ||
      status == SolveStatus::kMaxTime)
    return std::nullopt;
  const Mesh& m = start.target;
  std::vector<int> degrees(m.degrees().size(), ro.max_degree);
  Mesh raised(m.breaks(), std::move(degrees), m.zero_mode());
  if (raised == m || raised.NumNodes() > ro.max_nodes) return std::nullopt;
  return raised;
}

// The raised start refined, its passes numbered after the first start's. It
// replaces the first start's answer if it is better: the tolerance met, else
// converged where the first was not; the first is kept otherwise, and the
// message says the raised start was tried.
RefinedSolve RefineRaised(const CaseSolver::Options& options, const CavProblem& problem,
                          const CaseStart& start, const Mesh& raised, RefinedSolve first,
                          CaseResult* r) {
  std::unique_ptr<Transcription> to = problem.Transcribe(raised);
  StartPoint point = StartOn(problem, start, *to, *r);
  std::vector<MeshPass> passes;
  RefinedSolve again = RefineLoop(options, problem, std::move(to), std::move(point), &r->stages, &passes);
  const bool better = MetTolerance(options, again) ||
                      (again.summary.Converged() && !first.summary.Converged());
  const std::string what = "the starting mesh at degree " + std::to_string(options.mesh.refinement.max_degree);
  if (!better) {
    first.note += std::string(first.note.empty() ? "" : "; ") + what + " was tried and ended " +
                  ToString(again.summary.status);
    return first;
  }
  const int offset = static_cast<int>(r->passes.size());
  passes.front().start = what + " (the first start ended " + ToString(first.summary.status) +
                         (first.summary.Converged() ? ", its tolerance unmet)" : ")");
  AppendPasses(std::move(passes), &r->passes);
  again.kept_pass += offset;
  return again;
}

}  // namespace

void RefineStage(const CaseSolver::Options& options, const CavProblem& problem,
                 const CaseStart& start, CaseResult* r) {
  const bool adaptive = options.mesh.kind == MeshOptions::Kind::kAdaptive;
  std::unique_ptr<Transcription> first = problem.Transcribe(start.target);
  StartPoint point = StartOn(problem, start, *first, *r);
  RefinedSolve done =
      RefineLoop(options, problem, std::move(first), std::move(point), &r->stages, &r->passes);
  if (std::optional<Mesh> raised = RaisedStart(options, start, done, *r))
    done = RefineRaised(options, problem, start, *raised, std::move(done), r);
  r->summary = std::move(done.summary);
  if (!done.note.empty()) r->summary.message += " (" + done.note + ")";
  FinishStage(options.certificate, problem, *done.kept, std::move(done.errors), r);
  r->mesh_tolerance_met =
      !adaptive || (r->summary.Converged() && r->MaxMeshError() <= options.mesh.refinement.tolerance);
}

void FinishSolve(const SolutionCertificate::Options& certificate, const TranscribedProblem& problem,
                 const Transcription& on, std::optional<std::vector<double>> errors,
                 CaseResult* r) {
  r->mesh = on.mesh();
  r->nodes = r->mesh.NumNodes();
  r->scheme = on.Scheme();
  r->layout = on.LayoutVersion();
  const Eigen::VectorXd& x = r->summary.x;
  if (x.size() != on.NumVariables()) return;
  r->decoded.emplace(on, x);
  // The figures every problem has; a problem's own (ComputeMetrics for the
  // CAV) replace them all, and those it does not have stay unknown (NaN).
  r->metrics = SolutionMetrics::Unknown();
  r->metrics.cost_J = on.Cost(x);
  r->metrics.tf_s = r->decoded->FinalTime();
  r->certificate = CertifyConverged(certificate, problem, on, r->summary);
  r->mesh_errors = errors ? std::move(*errors) : problem.EstimateMeshError(on, x, nullptr);
}

void FinishStage(const SolutionCertificate::Options& certificate, const CavProblem& problem,
                 const Transcription& on, std::optional<std::vector<double>> errors,
                 CaseResult* r) {
  FinishSolve(certificate, problem, on, std::move(errors), r);
  const Eigen::VectorXd& x = r->summary.x;
  if (x.size() != on.NumVariables()) return;
  const CavTranscription& to = CavProblem::Of(on);
  r->trajectory = to.Decode(x);
  r->metrics = ComputeMetrics(to, x);
  if (r->certificate) r->sensitivities = CostSensitivities(to, PointOf(r->summary));
}

}  // namespace cavopt
