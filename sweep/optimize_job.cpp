// mode = "optimize": one start of a case (spec §6): warm from a neighbour's
// stored NLP solution (the one the plan names), or cold from a guess variant;
// kept in `solution`, `node`, `sample` and `nlp_point` if it is the best yet.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "core/case_solver.hpp"
#include "core/initial_guess.hpp"
#include "results_schema/results_writer.hpp"
#include "sweep/job_kind.hpp"

namespace cavopt {

namespace {

// The watchdog's budget of a polishing start: watchdog_factor times the
// iterations of the job's first attempt, at least the floor;
// 0 (none) for other starts or without a finished first attempt.
int WatchdogBudget(const WorkerJob& w, const ResultsReader& reader) {
  if (w.start != "polish" || !(w.watchdog_factor > 0)) return 0;
  const std::optional<AttemptRecord> first = reader.Attempt(w.job_id, 1);
  if (!first || !first->iterations || *first->iterations <= 0) return 0;
  return std::max(w.watchdog_floor_iterations,
                  static_cast<int>(std::ceil(w.watchdog_factor * *first->iterations)));
}

// x_k (1 + e u_k), u_k in [-1, 1] a fixed function of k: the same
// perturbation in every run, so that a check with it is reproducible too.
void PerturbSeed(double e, Eigen::VectorXd* x) {
  for (Eigen::Index k = 0; k < x->size(); ++k) {
    const double h = std::sin(12.9898 * double(k + 1)) * 43758.5453;
    const double u = 2.0 * (h - std::floor(h)) - 1.0;
    (*x)[k] *= 1.0 + e * u;
  }
}

class OptimizeJobKind final : public JobKind {
 public:
  std::string_view Name() const override { return "optimize"; }
  bool SeedsFromNeighbours() const override { return true; }

  bool ChooseSeed(const CaseSpec&, const AttemptHistory& h, const SeedContext& c,
                  std::optional<int64_t>* seed) const override {
    *seed = std::nullopt;
    if (!h.planned_seed) return true;  // planned cold
    if (c.is_done(*h.planned_seed)) {
      *seed = h.planned_seed;
      return true;
    }
    if (c.is_failed(*h.planned_seed)) return true;  // its seed failed: from the guess
    return false;  // the seed is still to be solved
  }

  void OnQueued(int64_t, const CaseSpec&) override {}
  void OnDone(int64_t, const CaseSpec&) override {}

  int Execute(const WorkerJob& w, const CaseSpec& spec) const override {
    std::optional<CaseSeed> seed;
    int watchdog = 0;
    if (w.seed_job_id) {
      const ResultsReader reader(w.db_path, w.busy_timeout_s);
      watchdog = WatchdogBudget(w, reader);
      const JobRecord s = reader.Job(*w.seed_job_id);
      std::optional<StartPoint> point;
      std::optional<Mesh> mesh;
      if (w.seed_attempt) {  // exactly the solution the plan named
        if (auto stored = reader.AttemptPoint(*w.seed_job_id, *w.seed_attempt)) {
          point = std::move(stored->point);
          mesh = std::move(stored->mesh);
        }
      } else {
        point = reader.NlpPoint(*w.seed_job_id);
        mesh = reader.SolutionMesh(*w.seed_job_id);
      }
      if (!point || !mesh)
        throw std::runtime_error("seed job " + std::to_string(*w.seed_job_id) +
                                 (w.seed_attempt ? " attempt " + std::to_string(*w.seed_attempt) : "") +
                                 " has no stored NLP solution");
      if (w.seed_perturbation > 0) PerturbSeed(w.seed_perturbation, &point->x);
      // A seed on another mesh is interpolated onto this case's (continuation.hpp).
      seed = CaseSeed{s.spec.Parameters(), *mesh, std::move(*point)};
    }
    bool on_seed_mesh = w.start == "polish" || (w.start_on_seed_mesh && seed.has_value());
    if (!w.seed_import.empty()) {  // a solution of the same problem, imported (sweep/imported_starts.hpp)
      const ResultsReader reader(w.db_path, w.busy_timeout_s);
      std::optional<ImportedPoint> p = reader.Imported(w.seed_import);
      if (!p) throw std::runtime_error("imported solution " + w.seed_import + " is not in the database");
      if (w.seed_perturbation > 0) PerturbSeed(w.seed_perturbation, &p->point.x);
      // An adaptive solution is refined from its own mesh, as a polishing
      // start is; the global segment's is interpolated onto the case's
      // starting mesh (refining a 100-node segment costs ~95 ms an iteration).
      on_seed_mesh = p->spec.Text("mesh") == "adaptive";
      seed = CaseSeed{p->spec.Parameters(), p->mesh, std::move(p->point)};
    }
    CaseSolver::Options options = spec.SolverOptions();
    options.ipopt.threads = w.threads;
    // A polishing start refines from the neighbour's mesh, where its
    // solution lives; interpolated onto the coarse starting mesh it would
    // first be re-solved there, and land elsewhere.
    options.start_on_seed_mesh = on_seed_mesh;
    options.watchdog_iterations = watchdog;
    // The limit path (core/limit_path.hpp) only for a case's planned start:
    // a case planned cold (a study of only tight limits) needs it, while an
    // extra guess start has the planned chain beside it. Measured on
    // studies/thesis.toml: the 1100 MJ/m^2 guess start, failed at its limit,
    // reached J = 0.0613508 along the path, below the planned 0.0625261;
    // kept in round 1, it sent polishing elsewhere and the study ended 2.9 %
    // (1100) to 10.9 % (1400) above its best known J at 1100-1400 MJ/m^2.
    const bool planned = w.start.empty() || w.start == "planned";
    if (!planned) options.limit_path.enabled = false;
    options.limit_path.from_seeds = w.seed_limit_path;
    if (!seed && !planned && w.start != "imported" && !ApplyGuessVariant(w.start, &options.guess))
      throw std::runtime_error("unknown start \"" + w.start + "\"");
    options.ipopt.output_file = w.ipopt_log;
    if (!w.ipopt_log.empty()) std::ofstream(w.ipopt_log, std::ios::trunc);  // each Ipopt call appends
    // The RK4 check (0.4 s a flight at M = 100) only for a result that will
    // be stored: most polishing starts find the stored optimum again or a
    // worse one, and those are recorded without it.
    const bool verify = options.verify;
    options.verify = false;
    CaseResult r = SolveCase(options, spec.Parameters(), spec.Nodes(), seed ? &*seed : nullptr);
    ResultsWriter writer(w.db_path, w.busy_timeout_s);
    if (verify && writer.WouldStore(w.job_id, r)) VerifyAndRefine(options, spec.Parameters(), &r);
    writer.RecordResult(w.job_id, spec, r, w.seed_job_id, w.attempt);
    std::cout << r.Report();
    return r.Converged() ? kWorkerConverged : kWorkerNotConverged;
  }

  std::string DoneLine(const ResultsReader& reader, int64_t job_id, double wall,
                       std::optional<int64_t> seed) const override {
    const std::optional<SolutionRecord> s = reader.Solution(job_id);
    char b[160];
    std::snprintf(b, sizeof b, "converged J=%.6g it=%d %.2f s ", s ? s->metrics.cost_J : 0.0,
                  s ? s->total_iterations : 0, wall);
    return b + (seed ? "warm from job " + std::to_string(*seed) : std::string("cold"));
  }
};

}  // namespace

std::unique_ptr<JobKind> MakeOptimizeJobKind() { return std::make_unique<OptimizeJobKind>(); }

}  // namespace cavopt
