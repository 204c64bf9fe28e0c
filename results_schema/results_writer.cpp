#include "results_schema/results_writer.hpp"

#include "core/derived_outputs.hpp"
#include "core/sha256.hpp"
#include "core/solution_report.hpp"
#include "results_schema/schema_migrations.hpp"

namespace cavopt {

namespace {

void BindParam(Statement& s, int i, const ParamValue& v) {
  std::visit(
      [&](const auto& x) {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, std::monostate>)
          s.BindNull(i);
        else if constexpr (std::is_same_v<X, bool>)
          s.Bind(i, int64_t{x ? 1 : 0});
        else
          s.Bind(i, x);
      },
      v);
}

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

void InsertTable(Database& db, const std::string& table, const char* index_column,
                 int64_t job_id, const std::vector<std::string>& columns,
                 const Eigen::MatrixXd& rows) {
  std::string sql = "INSERT INTO " + table + " (job_id, " + index_column;
  std::string marks = "?, ?";
  for (const std::string& c : columns) {
    sql += ", " + c;
    marks += ", ?";
  }
  Statement s = db.Prepare(sql + ") VALUES (" + marks + ")");
  for (int r = 0; r < rows.rows(); ++r) {
    s.Bind(1, job_id).Bind(2, int64_t{r});
    for (int c = 0; c < rows.cols(); ++c) s.Bind(3 + c, rows(r, c));
    s.Run();
  }
}

// The propagated trajectory as rows of the `sample` table.
void InsertSamples(Database& db, const std::string& table, int64_t job_id,
                   const CavParameters& p, const SampledTrajectory& samples) {
  constexpr double kDeg = 180.0 / M_PI;
  const TrackFrame frame(p.r0, p.v0, p.model.re);
  const std::vector<std::string> cols = {"t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps",
                                         "vz_mps", "alpha_deg", "sigma_deg", "altitude_km",
                                         "speed_mps", "downtrack_km", "crosstrack_km"};
  const Eigen::Index n = samples.times().size();
  Eigen::MatrixXd rows(n, static_cast<Eigen::Index>(cols.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto v = samples.values().row(i);
    const Eigen::Vector3d r = v.head<3>().transpose();
    rows(i, 0) = samples.times()(i);
    for (int c = 0; c < 6; ++c) rows(i, 1 + c) = v(c);
    rows(i, 7) = v(kAlpha) * kDeg;
    rows(i, 8) = v(kSigma) * kDeg;
    rows(i, 9) = (r.norm() - p.model.re) / 1e3;
    rows(i, 10) = v.segment<3>(3).norm();
    rows(i, 11) = frame.DowntrackM(r) / 1e3;
    rows(i, 12) = frame.CrosstrackM(r) / 1e3;
  }
  InsertTable(db, table, "i", job_id, cols, rows);
}

}  // namespace

ResultsWriter::ResultsWriter(const std::string& path) : db_(path) { MigrateSchema(db_); }

int64_t ResultsWriter::AddStudy(const StudyRecord& st) {
  const std::string hash = Sha256Hex(st.file_text);
  const std::string now = UtcNow();
  Transaction t(db_);
  db_.Prepare(
         "INSERT INTO study (name, description, file_path, file_text, file_hash, created_at)"
         " VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT (name, file_hash) DO NOTHING")
      .Bind(1, st.name).Bind(2, st.description).Bind(3, st.file_path).Bind(4, st.file_text)
      .Bind(5, hash).Bind(6, now).Run();
  db_.Prepare("UPDATE study SET last_run_at = ?, file_path = ? WHERE name = ? AND file_hash = ?")
      .Bind(1, now).Bind(2, st.file_path).Bind(3, st.name).Bind(4, hash).Run();
  Statement q = db_.Prepare("SELECT study_id FROM study WHERE name = ? AND file_hash = ?");
  q.Bind(1, st.name).Bind(2, hash);
  q.Step();
  const int64_t id = q.Int(0);
  q.Reset();
  t.Commit();
  return id;
}

int64_t ResultsWriter::AddJob(const CaseSpec& spec) {
  const auto& table = CaseParameterTable();
  std::string sql = "INSERT INTO job (case_hash, label, params_json, created_at";
  std::string marks = "?, ?, ?, ?";
  for (const ParamInfo& p : table) {
    sql += ", " + std::string(p.name);
    marks += ", ?";
  }
  sql += ") VALUES (" + marks + ") ON CONFLICT (case_hash) DO NOTHING";
  const std::string hash = spec.Hash();
  Statement s = db_.Prepare(sql);
  s.Bind(1, hash).Bind(2, spec.Label()).Bind(3, spec.ToJson().dump()).Bind(4, UtcNow());
  for (size_t i = 0; i < table.size(); ++i) BindParam(s, 5 + static_cast<int>(i), spec.values()[i]);
  s.Run();
  Statement q = db_.Prepare("SELECT job_id FROM job WHERE case_hash = ?");
  q.Bind(1, hash);
  q.Step();
  return q.Int(0);
}

void ResultsWriter::LinkJob(int64_t study_id, int64_t job_id, int position) {
  db_.Prepare("INSERT OR IGNORE INTO study_job (study_id, job_id, position) VALUES (?, ?, ?)")
      .Bind(1, study_id).Bind(2, job_id).Bind(3, position).Run();
}

void ResultsWriter::MarkRunning(int64_t job_id, std::optional<int64_t> seed) {
  Statement s = db_.Prepare(
      "UPDATE job SET status = 'running', attempts = attempts + 1, started_at = ?,"
      " finished_at = NULL, seed_job_id = ? WHERE job_id = ?");
  s.Bind(1, UtcNow());
  if (seed) s.Bind(2, *seed); else s.BindNull(2);
  s.Bind(3, job_id).Run();
}

void ResultsWriter::WriteSolutionRows(int64_t job_id, const CavParameters& params,
                                      const CaseResult& r) {
  const SolutionMetrics& m = r.metrics;
  const IpoptSolver::Summary& su = r.summary;
  // A re-solve of a job replaces its previous solution (and, by cascade, nodes).
  db_.Prepare("DELETE FROM solution WHERE job_id = ?").Bind(1, job_id).Run();
  Statement s = db_.Prepare(
      "INSERT INTO solution (job_id, converged, status, ipopt_status, seed, cost_J, term1, term2,"
      " term3, total, tf_s, alpha_max_deg, heat_load_mj_m2, max_crosstrack_km, max_q_kpa,"
      " min_q_kpa, max_accel_g, max_heat_rate_w_m2, iterations, total_iterations,"
      " solve_seconds, total_seconds, objective, max_violation, scaled_violation,"
      " dual_infeasibility, e_pos_m, e_speed_mps, impact_time_s, impacted, stages_json)"
      " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  int i = 1;
  s.Bind(i++, job_id);
  s.Bind(i++, int64_t{r.Converged()});
  s.Bind(i++, ToString(su.status));
  s.Bind(i++, su.ipopt_status);
  s.Bind(i++, r.seed_source);
  for (double v : {m.cost_J, m.term1, m.term2, m.term3, m.total, m.tf_s, m.alpha_max_deg,
                   m.heat_load_mj_m2, m.max_crosstrack_km, m.max_q_kpa, m.min_q_kpa,
                   m.max_accel_g, m.max_heat_rate_w_m2})
    s.Bind(i++, v);
  s.Bind(i++, su.iterations);
  s.Bind(i++, r.TotalIterations());
  for (double v : {su.solve_seconds, r.total_seconds, su.objective, su.max_violation,
                   su.scaled_violation, su.dual_infeasibility})
    s.Bind(i++, v);
  if (r.verification) {
    const Verification& v = *r.verification;
    for (double x : {v.e_pos_m, v.e_speed_mps, v.impact_time_s}) s.Bind(i++, x);
    s.Bind(i++, int64_t{v.impacted});
  } else {
    for (int k = 0; k < 4; ++k) s.BindNull(i++);
  }
  s.Bind(i++, StagesJson(r).dump()).Run();

  if (r.trajectory) {
    const NodeTable nodes = MakeNodeTable(params, *r.trajectory);
    InsertTable(db_, "node", "k", job_id, nodes.columns, nodes.rows);
  }
  if (r.verification && r.verification->samples)
    InsertSamples(db_, "sample", job_id, params, *r.verification->samples);
  if (su.x.size() > 0)
    db_.Prepare("INSERT INTO nlp_point (job_id, x, lambda, z_lower, z_upper) VALUES (?,?,?,?,?)")
        .Bind(1, job_id).BindBlob(2, ToVector(su.x)).BindBlob(3, ToVector(su.lambda))
        .BindBlob(4, ToVector(su.z_lo)).BindBlob(5, ToVector(su.z_up)).Run();
}

void ResultsWriter::FinishJob(int64_t job_id, const std::string& reason, double wall_seconds,
                              std::optional<int64_t> seed, std::optional<int> attempt,
                              std::optional<int> iterations) {
  Statement j = db_.Prepare(
      "UPDATE job SET status = ?, failure_reason = ?, finished_at = ?, wall_seconds = ?,"
      " seed_job_id = ? WHERE job_id = ?");
  j.Bind(1, reason.empty() ? "done" : "failed");
  if (reason.empty()) j.BindNull(2); else j.Bind(2, reason);
  j.Bind(3, UtcNow()).Bind(4, wall_seconds);
  if (seed) j.Bind(5, *seed); else j.BindNull(5);
  j.Bind(6, job_id).Run();
  if (attempt)
    EndAttempt(job_id, *attempt, reason.empty() ? "converged" : "not_converged", reason,
               iterations, wall_seconds);
}

void ResultsWriter::RecordResult(int64_t job_id, const CaseSpec& spec, const CaseResult& r,
                                 std::optional<int64_t> seed, std::optional<int> attempt) {
  Transaction t(db_);
  WriteSolutionRows(job_id, spec.Parameters(), r);
  const std::string reason =
      r.Converged() ? std::string()
                    : std::string("not converged: ") + ToString(r.summary.status) + " (" +
                          r.summary.ipopt_status + ")";
  FinishJob(job_id, reason, r.total_seconds, seed, attempt, r.TotalIterations());
  t.Commit();
}

void ResultsWriter::RecordGuidance(int64_t job_id, const CaseSpec& spec, const GuidanceResult& g,
                                   double wall_seconds, std::optional<int> attempt,
                                   std::optional<int64_t> plan_job) {
  constexpr double kDeg = 180.0 / M_PI;
  const CavParameters params = spec.Parameters();
  Transaction t(db_);
  if (g.initial) WriteSolutionRows(job_id, params, *g.initial);
  db_.Prepare("DELETE FROM guidance_run WHERE job_id = ?").Bind(1, job_id).Run();
  const TrackFrame frame(params.r0, params.v0, params.model.re);
  const Eigen::Vector3d ri(g.impact_state[kX], g.impact_state[kY], g.impact_state[kZ]);
  const GuidanceSimulation::Options go = spec.GuidanceOptions();
  Statement s = db_.Prepare(
      "INSERT INTO guidance_run (job_id, mass_offset, ld_offset, density_offset, speed_window_mps,"
      " impacted, impact_time_s, e_pos_m, e_speed_mps, downtrack_miss_km, crosstrack_miss_km,"
      " t_closed_loop_s, t_open_loop_s, dtf_s, predicted_tf_s, initial_tf_s, cycles,"
      " converged_cycles, median_solve_s, max_solve_s, real_time_margin)"
      " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  int i = 1;
  s.Bind(i++, job_id);
  for (const char* k : {"mass_offset", "ld_offset", "density_offset", "speed_window_mps"})
    s.Bind(i++, spec.Real(k));
  s.Bind(i++, int64_t{g.impacted});
  for (double v : {g.impact_time_s, g.e_pos_m, g.e_speed_mps,
                   (frame.DowntrackM(ri) - frame.DowntrackM(params.rf)) / 1e3,
                   (frame.SignedCrosstrackM(ri) - frame.SignedCrosstrackM(params.rf)) / 1e3,
                   g.t_closed_loop_s, g.t_open_loop_s, g.dtf_s, g.predicted_tf_s, g.initial_tf_s})
    s.Bind(i++, v);
  s.Bind(i++, static_cast<int64_t>(g.cycles.size()));
  s.Bind(i++, g.ConvergedCycles());
  for (double v : {g.MedianSolveSeconds(), g.MaxSolveSeconds(), g.RealTimeMargin(go.cycle_s)})
    s.Bind(i++, v);
  s.Run();
  Statement c = db_.Prepare(
      "INSERT INTO guidance_cycle (job_id, cycle, t_s, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps,"
      " alpha_deg, sigma_deg, altitude_km, status, iterations, solve_seconds, predicted_tf_s)"
      " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  for (const GuidanceCycle& gc : g.cycles) {
    int k = 1;
    c.Bind(k++, job_id);
    c.Bind(k++, gc.index);
    c.Bind(k++, gc.t_s);
    for (int j = 0; j < 6; ++j) c.Bind(k++, gc.state[j]);
    c.Bind(k++, gc.state[kAlpha] * kDeg);
    c.Bind(k++, gc.state[kSigma] * kDeg);
    const Eigen::Vector3d r(gc.state[kX], gc.state[kY], gc.state[kZ]);
    c.Bind(k++, (r.norm() - params.model.re) / 1e3);
    c.Bind(k++, ToString(gc.status));
    c.Bind(k++, gc.iterations);
    c.Bind(k++, gc.solve_seconds);
    if (gc.status == SolveStatus::kConverged) c.Bind(k++, gc.predicted_tf_s);
    else c.BindNull(k++);
    c.Run();
  }
  if (g.flown) InsertSamples(db_, "guidance_sample", job_id, params, *g.flown);
  std::string reason;
  if (!g.initial_converged) reason = "the initial plan did not converge";
  else if (!g.impacted) reason = "no impact before max_time";
  int iterations = g.initial ? g.initial->TotalIterations() : 0;
  for (const GuidanceCycle& gc : g.cycles) iterations += gc.iterations;
  FinishJob(job_id, reason, wall_seconds, plan_job, attempt, iterations);
  t.Commit();
}

void ResultsWriter::RecordFailure(int64_t job_id, const std::string& reason, double wall) {
  db_.Prepare(
         "UPDATE job SET status = 'failed', failure_reason = ?, finished_at = ?, wall_seconds = ?"
         " WHERE job_id = ?")
      .Bind(1, reason).Bind(2, UtcNow()).Bind(3, wall).Bind(4, job_id).Run();
}

int ResultsWriter::ResetInterrupted() {
  Transaction t(db_);
  db_.Prepare("UPDATE job SET status = 'pending' WHERE status = 'running'").Run();
  const int n = sqlite3_changes(db_.handle());
  db_.Prepare("UPDATE attempt SET outcome = 'interrupted', finished_at = ?,"
              " reason = 'the run was killed' WHERE outcome = 'running'")
      .Bind(1, UtcNow()).Run();
  // The run that left them (its finished_at stays NULL: it never finished).
  db_.Prepare("UPDATE run SET outcome = 'interrupted' WHERE outcome = 'running'").Run();
  t.Commit();
  return n;
}

int ResultsWriter::BeginAttempt(int64_t job_id, std::optional<int64_t> seed,
                                const std::string& ipopt_log) {
  Transaction t(db_);
  MarkRunning(job_id, seed);
  Statement q = db_.Prepare("SELECT attempts FROM job WHERE job_id = ?");
  q.Bind(1, job_id);
  q.Step();
  const int n = static_cast<int>(q.Int(0));
  q.Reset();
  Statement s = db_.Prepare(
      "INSERT INTO attempt (job_id, attempt, seed_job_id, started_at, ipopt_log)"
      " VALUES (?, ?, ?, ?, ?)");
  s.Bind(1, job_id).Bind(2, n);
  if (seed) s.Bind(3, *seed); else s.BindNull(3);
  s.Bind(4, UtcNow()).Bind(5, ipopt_log).Run();
  t.Commit();
  return n;
}

void ResultsWriter::EndAttempt(int64_t job_id, int attempt, const std::string& outcome,
                               const std::string& reason, std::optional<int> iterations,
                               double wall_seconds) {
  Statement s = db_.Prepare(
      "UPDATE attempt SET outcome = ?, reason = ?, iterations = ?, wall_seconds = ?,"
      " finished_at = ? WHERE job_id = ? AND attempt = ?");
  s.Bind(1, outcome);
  if (reason.empty()) s.BindNull(2); else s.Bind(2, reason);
  if (iterations) s.Bind(3, *iterations); else s.BindNull(3);
  s.Bind(4, wall_seconds).Bind(5, UtcNow()).Bind(6, job_id).Bind(7, attempt).Run();
}

void ResultsWriter::MarkPending(int64_t job_id) {
  db_.Prepare("UPDATE job SET status = 'pending' WHERE job_id = ?").Bind(1, job_id).Run();
}

void ResultsWriter::SetPlannedSeed(int64_t job_id, std::optional<int64_t> seed) {
  Statement s = db_.Prepare("UPDATE job SET planned_seed_job_id = ? WHERE job_id = ?");
  if (seed) s.Bind(1, *seed); else s.BindNull(1);
  s.Bind(2, job_id).Run();
}

int64_t ResultsWriter::BeginRun(std::optional<int64_t> study_id, int workers) {
  Statement s = db_.Prepare("INSERT INTO run (study_id, started_at, workers) VALUES (?, ?, ?)");
  if (study_id) s.Bind(1, *study_id); else s.BindNull(1);
  s.Bind(2, UtcNow()).Bind(3, workers).Run();
  return db_.LastInsertId();
}

void ResultsWriter::EndRun(int64_t run_id, const std::string& outcome, int done, int failed) {
  db_.Prepare("UPDATE run SET finished_at = ?, outcome = ?, jobs_done = ?, jobs_failed = ?"
              " WHERE run_id = ?")
      .Bind(1, UtcNow()).Bind(2, outcome).Bind(3, done).Bind(4, failed).Bind(5, run_id).Run();
}

}  // namespace cavopt
