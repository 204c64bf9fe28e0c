#include "core/limit_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/case_solve_stages.hpp"
#include "core/node_functions.hpp"

namespace cavopt {

bool LimitPath::Options::IsValid(std::string* why) const {
  if (!(step_ratio > 0 && step_ratio < 1)) {
    if (why) *why = "step_ratio: must lie in (0, 1)";
    return false;
  }
  if (max_halvings < 0) {
    if (why) *why = "max_halvings: must be >= 0";
    return false;
  }
  return true;
}

std::string FormatHeatLoadLimit(double q_j_m2) {
  char b[40];
  std::snprintf(b, sizeof b, "%.1f MJ/m^2", q_j_m2 / 1e6);
  return b;
}

bool TakesLimitPath(const CaseSolver::Options& options, const CavParameters& params,
                    const CaseSeed* seed) {
  return !seed && options.limit_path.enabled && params.heat_load_max.has_value();
}

namespace {

// The heat load of a solution of `on` [J/m^2] (its heat-load row).
double HeatLoadOf(const Transcription& on, const Eigen::VectorXd& x) {
  Eigen::VectorXd g(on.NumConstraints());
  on.Constraints(x, &g);
  return g(CavProblem::Of(on).HeatRow()) * kHeatRowJM2;
}

// One step of the path: the case at heat-load limit `limit` (none = no
// limit) on `mesh`, from *point; on success *point is its solution.
bool SolveStep(const CaseSolver::Options& options, const CavParameters& params,
               std::optional<double> limit, const Mesh& mesh, StartPoint* point,
               IpoptSolver::Summary* s, CaseResult* r) {
  CavParameters p = params;
  p.heat_load_max = limit;
  const std::unique_ptr<Transcription> on = CavProblem(p).Transcribe(mesh);
  // A step only makes a start: the rungs' tolerance, the pass's ordering.
  IpoptSolver::Options io = PassSettings(options, mesh, 0);
  io.tolerance = std::max(io.tolerance, options.ladder_tolerance);
  io.watchdog_iterations = WatchdogLeft(options, r->stages);
  IpoptSolver::Solve(io, *on, *point, s);
  StageRecord record = RecordOf(mesh, *s, "limit", io);
  record.heat_load_max = limit;
  r->stages.push_back(std::move(record));
  if (!s->Converged()) return false;
  *point = PointOf(*s);
  return true;
}

// The tightening loop shared by both paths: from a solution at heat load
// `reached` in *point (on `mesh`), the limit tightened to params' in
// geometric steps, a failed step retried with its logarithmic step halved.
// The constraint tightened: spec §6, the terminal heat load Q <= Q_max.
bool Tighten(const CaseSolver::Options& options, const CavParameters& params, const Mesh& mesh,
             double reached, StartPoint* point, IpoptSolver::Summary* s, CaseResult* r,
             std::string* failure) {
  const LimitPath::Options& lp = options.limit_path;
  const double target = *params.heat_load_max;
  double ratio = lp.step_ratio;
  int halvings = 0;
  while (reached > target) {
    const double next = std::max(target, reached * ratio);
    if (SolveStep(options, params, next, mesh, point, s, r)) {
      reached = next;
      halvings = 0;
      ratio = lp.step_ratio;
      continue;
    }
    if (++halvings > lp.max_halvings || s->status == SolveStatus::kWatchdog) {
      *failure = "heat-load limit path: the step from " + FormatHeatLoadLimit(reached) + " to " +
                 FormatHeatLoadLimit(next) + " failed after " + std::to_string(halvings - 1) +
                 " halving(s); the last feasible limit on the path is " +
                 FormatHeatLoadLimit(reached);
      return false;
    }
    ratio = std::sqrt(ratio);
  }
  return true;
}

// The path's end: *start holds its last solution, on `mesh`, of the case.
void EndPath(const CavParameters& params, const Mesh& mesh, StartPoint point, CaseStart* start) {
  start->from = CavProblem(params).Transcribe(mesh);
  start->point = std::move(point);
}

}  // namespace

bool LimitPathStage(const CaseSolver::Options& options, const CavParameters& params,
                    CaseStart* start, CaseResult* r) {
  const Mesh mesh = start->target;
  CavParameters free = params;
  free.heat_load_max.reset();
  const CavProblem unlimited(free);
  const std::unique_ptr<Transcription> first = unlimited.Transcribe(mesh);
  StartPoint point = StartOn(unlimited, *start, *first, *r);
  IpoptSolver::Summary s;
  auto fail = [&](const std::string& what) {
    r->summary = std::move(s);
    r->summary.message += " (" + what + ")";
    return false;
  };
  if (!SolveStep(options, params, std::nullopt, mesh, &point, &s, r))
    return fail("heat-load limit path: the case without the limit failed");
  std::string failure;
  if (!Tighten(options, params, mesh, HeatLoadOf(*first, point.x), &point, &s, r, &failure))
    return fail(failure);
  EndPath(params, mesh, std::move(point), start);
  return true;
}

bool TakesSeedLimitPath(const CaseSolver::Options& options, const CavParameters& params,
                        const CaseSeed* seed) {
  // Whether the seed is over the limit is decided by the stage, which has
  // the seed's transcription at hand.
  return seed && options.limit_path.from_seeds && params.heat_load_max.has_value();
}

bool SeedLimitPathStage(const CaseSolver::Options& options, const CavParameters& params,
                        CaseStart* start, CaseResult* r) {
  // A seed of the wrong size is left to the refine stage to report.
  if (start->point.x.size() != start->from->NumVariables()) return true;
  const double reached = HeatLoadOf(*start->from, start->point.x);
  if (!(reached > *params.heat_load_max)) return true;  // the seed is feasible here
  const Mesh mesh = start->target;
  const CavProblem problem(params);
  const std::unique_ptr<Transcription> first = problem.Transcribe(mesh);
  StartPoint point = StartOn(problem, *start, *first, *r);
  IpoptSolver::Summary s;
  std::string failure;
  if (!Tighten(options, params, mesh, reached, &point, &s, r, &failure)) {
    r->summary = std::move(s);
    r->summary.message += " (" + failure + ", from the seed's " + FormatHeatLoadLimit(reached) + ")";
    return false;
  }
  EndPath(params, mesh, std::move(point), start);
  return true;
}

}  // namespace cavopt
