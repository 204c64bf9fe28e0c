#include "sweep/worker_job.hpp"

#include <chrono>
#include <iostream>

#include "core/case_solver.hpp"
#include "core/guidance_simulation.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"

namespace cavopt {

int RunWorkerJob(const WorkerJob& w) {
  try {
    std::optional<CaseSeed> seed;
    CaseSpec spec;
    std::optional<CaseResult> plan;  // a flight's initial plan, taken from its seed job
    {
      const ResultsReader reader(w.db_path);
      spec = reader.Job(w.job_id).spec;
      if (w.seed_job_id) {
        const JobRecord s = reader.Job(*w.seed_job_id);
        std::optional<StartPoint> point = reader.NlpPoint(*w.seed_job_id);
        if (!point)
          throw std::runtime_error("seed job " + std::to_string(*w.seed_job_id) +
                                   " has no stored NLP solution");
        seed = CaseSeed{s.spec.Parameters(), s.spec.Nodes(), std::move(*point)};
        if (spec.IsGuidance()) {
          const std::optional<SolutionRecord> sol = reader.Solution(*w.seed_job_id);
          if (!s.spec.IsGuidance() || s.spec.PlanHash() != spec.PlanHash() || !sol ||
              !sol->converged)
            throw std::runtime_error("seed job " + std::to_string(*w.seed_job_id) +
                                     " is not a converged plan of this flight's mission");
          plan = AdoptSolution(spec.Parameters(), spec.Nodes(), seed->point,
                               "plan of job " + std::to_string(*w.seed_job_id));
          plan->summary.objective = sol->objective;  // as Ipopt reported it
          plan->summary.scaled_violation = sol->scaled_violation;
          plan->summary.dual_infeasibility = sol->dual_infeasibility;
        }
      }
    }
    if (spec.IsGuidance()) {
      // A closed-loop flight: its initial plan (its own, or the stored plan
      // of a flight of the same mission), then re-solves every cycle.
      const auto t0 = std::chrono::steady_clock::now();
      GuidanceSimulation::Options go = spec.GuidanceOptions();
      go.solver.ipopt.output_file = w.ipopt_log;
      const GuidanceResult g = SimulateGuidance(go, spec.Parameters(), plan ? &*plan : nullptr);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ResultsWriter writer(w.db_path);
      writer.RecordGuidance(w.job_id, spec, g, wall, w.attempt,
                            plan ? w.seed_job_id : std::nullopt);
      std::cout << g.Report(go.cycle_s);
      return g.initial_converged && g.impacted ? kWorkerConverged : kWorkerNotConverged;
    }
    CaseSolver::Options options = spec.SolverOptions();
    options.ipopt.output_file = w.ipopt_log;
    const CaseResult r =
        SolveCase(options, spec.Parameters(), spec.Nodes(), seed ? &*seed : nullptr);
    ResultsWriter writer(w.db_path);
    writer.RecordResult(w.job_id, spec, r, w.seed_job_id, w.attempt);
    std::cout << r.Report();
    return r.Converged() ? kWorkerConverged : kWorkerNotConverged;
  } catch (const std::exception& e) {
    std::cerr << "worker error: " << e.what() << std::endl;
    return kWorkerError;
  }
}

}  // namespace cavopt
