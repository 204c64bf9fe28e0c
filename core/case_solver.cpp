#include "core/case_solver.hpp"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "core/continuation.hpp"

namespace cavopt {

namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
StartPoint PointOf(const IpoptSolver::Summary& s) {
  return StartPoint{s.x, s.lambda, s.z_lo, s.z_up};
}
}  // namespace

bool CaseSolver::Options::IsValid(std::string* why) const {
  if (!ipopt.IsValid(why)) return false;
  if (!guess.IsValid(why)) return false;
  for (int m : ladder)
    if (m < 3) {
      if (why) *why = "ladder: node counts must be >= 3";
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
  return CaseSeed{params, nodes, PointOf(summary)};
}

namespace {
CaseResult AdoptUnguarded(const CavParameters& params, int nodes, const StartPoint& solution,
                          const std::string& source,
                          const std::optional<ReportedFigures>& reported) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.nodes = nodes;
  r.seed_source = source;
  const CavTranscription to(params, nodes - 1);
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
  r.stages.push_back({nodes, s.status, 0, 0.0, s.objective});
  r.total_seconds = Since(t0);
  return r;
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

  // The starting rung: a seed's grid, or the guess sampled on the first rung.
  std::optional<CavTranscription> from;
  StartPoint point;
  std::vector<int> rungs;
  if (seed) {
    from.emplace(seed->params, seed->nodes - 1);
    point = seed->point;
    r.seed_source = "seed(M=" + std::to_string(seed->nodes) + ")";
  } else {
    r.guess = GenerateInitialGuess(params, options.guess);
    r.seed_source = "guess";
    for (int m : options.ladder)
      if (m < nodes) rungs.push_back(m);
  }
  rungs.push_back(nodes);

  for (size_t i = 0; i < rungs.size(); ++i) {
    const bool last = i + 1 == rungs.size();
    CavTranscription to(params, rungs[i] - 1);
    StartPoint start = from ? TransferSolution(*from, point, to)
                            : StartPoint{to.Sample(r.guess->trajectory), {}, {}, {}};
    IpoptSolver::Options io = options.ipopt;
    if (!last) io.tolerance = std::max(io.tolerance, options.ladder_tolerance);
    IpoptSolver::Summary s;
    IpoptSolver::Solve(io, to, start, &s);
    r.stages.push_back({rungs[i], s.status, s.iterations, s.solve_seconds, s.objective});
    if (last) {
      r.summary = std::move(s);
      if (r.summary.x.size() == to.NumVariables()) {
        r.trajectory = to.Decode(r.summary.x);
        r.metrics = ComputeMetrics(to, r.summary.x);
      }
      break;
    }
    if (!s.Converged()) {  // a failed rung: the case fails with that reason
      r.summary = std::move(s);
      r.summary.message += " (at continuation rung M=" + std::to_string(rungs[i]) + ")";
      r.total_seconds = Since(t0);
      return r;
    }
    point = PointOf(s);
    from.emplace(to);
  }
  if (options.verify && r.trajectory)
    r.verification = VerifyByPropagation(params, *r.trajectory, options.verification);
  r.total_seconds = Since(t0);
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

CaseResult AdoptSolution(const CavParameters& params, int nodes, const StartPoint& solution,
                         const std::string& source, const std::optional<ReportedFigures>& reported) {
  try {
    return AdoptUnguarded(params, nodes, solution, source, reported);
  } catch (const std::invalid_argument& e) {
    return Failed(nodes, SolveStatus::kInvalidInput, e.what());
  } catch (const std::exception& e) {
    return Failed(nodes, SolveStatus::kInternalError, e.what());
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
  for (const StageRecord& st : stages) {
    std::snprintf(line, sizeof line, "  stage M=%-4d %-18s %4d it %8.3f s  J=%.6e\n", st.nodes,
                  ToString(st.status), st.iterations, st.seconds, st.cost);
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
