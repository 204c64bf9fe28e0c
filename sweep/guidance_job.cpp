// mode = "guidance": a closed-loop flight (spec §10, thesis Chapter 6). Its
// initial plan is its own solve, or the stored plan of a done flight of the
// same mission (CaseSpec::PlanHash); it stores the plan as the job's
// solution and the `guidance_run`, `guidance_cycle` and `guidance_sample` rows.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <chrono>
#include <map>

#include "core/guidance_simulation.hpp"
#include "results_schema/record_io.hpp"
#include "results_schema/results_writer.hpp"
#include "sweep/job_kind.hpp"

namespace cavopt {

namespace {

class GuidanceJobKind final : public JobKind {
 public:
  std::string_view Name() const override { return "guidance"; }
  bool SeedsFromNeighbours() const override { return false; }

  bool ChooseSeed(const CaseSpec& spec, const AttemptHistory& h, const SeedContext& c,
                  std::optional<int64_t>* seed) const override {
    // Flights of one mission share its initial plan (the same NLP, solved
    // the same way): the mission's first flight in plan order solves it, the
    // others wait for it and adopt its stored plan; should that fail (or its
    // flight), they solve their own. So the plan, not which flight happens
    // to finish first, decides where each plan comes from.
    *seed = std::nullopt;
    if (!h.tried.empty()) return true;  // an adopted plan failed: solve its own
    const std::string mission = spec.PlanHash();
    if (const auto done = plan_of_.find(mission); done != plan_of_.end()) {
      *seed = done->second;
      return true;
    }
    const auto owner = first_of_.find(mission);
    if (owner == first_of_.end() || owner->second == h.job_id || c.is_failed(owner->second))
      return true;
    return false;  // the mission's plan is still being solved
  }

  void OnQueued(int64_t job_id, const CaseSpec& spec) override {
    first_of_.emplace(spec.PlanHash(), job_id);  // plan order: the first queued flies first
  }

  void OnDone(int64_t job_id, const CaseSpec& spec) override {
    // The mission's first flight in plan order is the plan's source once it
    // is done; until then the first flight done (each done flight's plan is
    // the same).
    const std::string mission = spec.PlanHash();
    const auto owner = first_of_.find(mission);
    if (owner != first_of_.end() && owner->second == job_id) plan_of_[mission] = job_id;
    else plan_of_.emplace(mission, job_id);
  }

  int Execute(const WorkerJob& w, const CaseSpec& spec) const override {
    std::optional<CaseResult> plan;
    if (w.seed_job_id) plan = StoredPlan(w, spec);
    const auto t0 = std::chrono::steady_clock::now();
    GuidanceSimulation::Options go = spec.GuidanceOptions();
    go.solver.ipopt.output_file = w.ipopt_log;
    go.solver.ipopt.threads = w.threads;
    if (!w.ipopt_log.empty()) std::ofstream(w.ipopt_log, std::ios::trunc);  // each re-solve appends
    const CavParameters params = spec.Parameters();
    const GuidanceResult g = SimulateGuidance(go, params, plan ? &*plan : nullptr);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    JobEnd end;
    if (!g.failure.empty()) end.failure_reason = g.failure;
    else if (!g.initial_converged) end.failure_reason = "the initial plan did not converge";
    else if (!g.impacted) end.failure_reason = "no impact before max_time";
    end.wall_seconds = wall;
    if (plan) end.seed_job_id = w.seed_job_id;
    end.attempt = w.attempt;
    int iterations = g.initial ? g.initial->TotalIterations() : 0;
    for (const GuidanceCycle& c : g.cycles) iterations += c.iterations;
    end.iterations = iterations;

    ResultsWriter writer(w.db_path, w.busy_timeout_s);
    writer.RecordJob(w.job_id, [&] {
      if (g.initial) writer.WriteSolution(w.job_id, params, *g.initial);
      Database& db = writer.db();
      db.Prepare("DELETE FROM guidance_run WHERE job_id = ?").Bind(1, w.job_id).Run();
      InsertRecord(db, "guidance_run", w.job_id, FlightFields(), FlightRecordOf(spec, g));
      InsertRecords(db, "guidance_cycle", nullptr, w.job_id, CycleFields(), CycleRecordsOf(params, g));
      if (g.flown) writer.WriteTable("guidance_sample", "i", w.job_id, MakePropagatedTable(params, *g.flown));
      // A flight's attempt always keeps what it flew; its J is the plan's.
      // (Left unset, the run's log called a stored flight "not kept".)
      if (w.attempt && g.initial && g.initial->trajectory) {
        db.Prepare("UPDATE attempt SET kept = 1, converged = ?, cost_J = ?, tf_s = ?"
                   " WHERE job_id = ? AND attempt = ?")
            .Bind(1, int64_t{g.initial_converged && g.impacted})
            .Bind(2, g.initial->metrics.cost_J).Bind(3, g.initial->metrics.tf_s)
            .Bind(4, w.job_id).Bind(5, int64_t{*w.attempt}).Run();
      }
    }, end);
    std::cout << g.Report(go.cycle_s);
    return g.initial_converged && g.impacted ? kWorkerConverged : kWorkerNotConverged;
  }

  std::string DoneLine(const ResultsReader& reader, int64_t job_id, double wall,
                       std::optional<int64_t> seed) const override {
    const std::optional<FlightRecord> f = reader.Flight(job_id);
    if (!f) return "flown (no flight stored)";
    char b[240];
    std::snprintf(b, sizeof b,
                  "flown: e_pos %.1f m, e_speed %.2f m/s, T_CL %.0f s, max re-solve %.2f s"
                  " (real-time margin %.1f); %.1f s",
                  f->e_pos_m, f->e_speed_mps, f->t_closed_loop_s, f->max_solve_s,
                  f->real_time_margin, wall);
    return b + (seed ? ", plan of job " + std::to_string(*seed) : std::string());
  }

 private:
  // The stored plan of the seed flight, rebuilt bit for bit.
  static CaseResult StoredPlan(const WorkerJob& w, const CaseSpec& spec) {
    const ResultsReader reader(w.db_path, w.busy_timeout_s);
    const JobRecord s = reader.Job(*w.seed_job_id);
    const std::optional<StartPoint> point = reader.NlpPoint(*w.seed_job_id);
    const std::optional<SolutionRecord> sol = reader.Solution(*w.seed_job_id);
    const std::optional<Mesh> mesh = reader.SolutionMesh(*w.seed_job_id);
    if (!point || !mesh || s.spec.Text("mode") != spec.Text("mode") ||
        s.spec.PlanHash() != spec.PlanHash() || !sol || !sol->converged)
      throw std::runtime_error("seed job " + std::to_string(*w.seed_job_id) +
                               " is not a converged plan of this flight's mission");
    return AdoptSolution(spec.Parameters(), *mesh, *point,
                         "plan of job " + std::to_string(*w.seed_job_id),
                         ReportedFigures{sol->objective, sol->scaled_violation,
                                         sol->dual_infeasibility});
  }

  std::map<std::string, int64_t> plan_of_;   // PlanHash -> its done flight of lowest id
  std::map<std::string, int64_t> first_of_;  // PlanHash -> its first flight in plan order
};

}  // namespace

std::unique_ptr<JobKind> MakeGuidanceJobKind() { return std::make_unique<GuidanceJobKind>(); }

}  // namespace cavopt
