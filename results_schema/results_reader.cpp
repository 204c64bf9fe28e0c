#include "results_schema/results_reader.hpp"

#include <filesystem>
#include <limits>

#include "core/lgl.hpp"
#include "results_schema/schema_migrations.hpp"

namespace cavopt {

namespace {
Database OpenExisting(const std::string& path) {
  if (!std::filesystem::exists(path)) throw SqliteError("no such database: " + path);
  return Database(path);
}

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
}  // namespace

ResultsReader::ResultsReader(const std::string& path) : db_(OpenExisting(path)) {
  MigrateSchema(db_);
}

std::vector<int64_t> ResultsReader::SelectJobs(const JobSelector& sel) const {
  std::string sql = "SELECT job_id FROM job WHERE 1";
  if (sel.with_solution) sql += " AND job_id IN (SELECT job_id FROM solution)";
  if (!sel.study.empty())
    sql += " AND job_id IN (SELECT job_id FROM study_job JOIN study USING (study_id)"
           " WHERE study.name = :study)";
  if (!sel.job_ids.empty()) {
    sql += " AND job_id IN (";
    for (size_t i = 0; i < sel.job_ids.size(); ++i)
      sql.append(i ? ", " : "").append(std::to_string(sel.job_ids[i]));
    sql += ")";
  }
  if (!sel.where.empty()) sql += " AND (" + sel.where + ")";
  sql += " ORDER BY job_id";
  Statement s = db_.Prepare(sql);
  if (!sel.study.empty()) s.Bind(s.ParameterIndex(":study"), sel.study);
  std::vector<int64_t> ids;
  while (s.Step()) ids.push_back(s.Int(0));
  return ids;
}

JobRecord ResultsReader::Job(int64_t job_id) const {
  Statement s = db_.Prepare(
      "SELECT job_id, case_hash, label, status, attempts, seed_job_id, failure_reason,"
      " wall_seconds, params_json FROM job WHERE job_id = ?");
  s.Bind(1, job_id);
  if (!s.Step()) throw SqliteError(db_.path() + ": no job " + std::to_string(job_id));
  JobRecord j;
  j.job_id = s.Int(0);
  j.case_hash = s.Text(1);
  j.label = s.Text(2);
  j.status = s.Text(3);
  j.attempts = static_cast<int>(s.Int(4));
  if (!s.IsNull(5)) j.seed_job_id = s.Int(5);
  if (!s.IsNull(6)) j.failure_reason = s.Text(6);
  j.wall_seconds = s.OptionalDouble(7);
  std::string why;
  if (!CaseSpec::FromJson(nlohmann::json::parse(s.Text(8)), &j.spec, &why))
    throw SqliteError(db_.path() + ": job " + std::to_string(job_id) + " parameters: " + why);
  return j;
}

std::vector<JobRecord> ResultsReader::Jobs(const JobSelector& selector) const {
  std::vector<JobRecord> jobs;
  for (int64_t id : SelectJobs(selector)) jobs.push_back(Job(id));
  return jobs;
}

std::optional<SolutionRecord> ResultsReader::Solution(int64_t job_id) const {
  Statement s = db_.Prepare(
      "SELECT converged, status, ipopt_status, seed, cost_J, term1, term2, term3, total, tf_s,"
      " alpha_max_deg, heat_load_mj_m2, max_crosstrack_km, max_q_kpa, min_q_kpa, max_accel_g,"
      " max_heat_rate_w_m2, iterations, total_iterations, solve_seconds, total_seconds,"
      " objective, max_violation, scaled_violation, dual_infeasibility, e_pos_m, e_speed_mps,"
      " impact_time_s, impacted, stages_json FROM solution WHERE job_id = ?");
  s.Bind(1, job_id);
  if (!s.Step()) return std::nullopt;
  SolutionRecord r;
  int i = 0;
  r.converged = s.Int(i++) != 0;
  r.status = s.Text(i++);
  r.ipopt_status = s.Text(i++);
  r.seed = s.Text(i++);
  SolutionMetrics& m = r.metrics;
  for (double* v : {&m.cost_J, &m.term1, &m.term2, &m.term3, &m.total, &m.tf_s,
                    &m.alpha_max_deg, &m.heat_load_mj_m2, &m.max_crosstrack_km, &m.max_q_kpa,
                    &m.min_q_kpa, &m.max_accel_g, &m.max_heat_rate_w_m2})
    *v = s.Double(i++);
  r.iterations = static_cast<int>(s.Int(i++));
  r.total_iterations = static_cast<int>(s.Int(i++));
  for (double* v : {&r.solve_seconds, &r.total_seconds, &r.objective, &r.max_violation,
                    &r.scaled_violation, &r.dual_infeasibility})
    *v = s.Double(i++);
  r.e_pos_m = s.OptionalDouble(i++);
  r.e_speed_mps = s.OptionalDouble(i++);
  r.impact_time_s = s.OptionalDouble(i++);
  if (!s.IsNull(i)) r.impacted = s.Int(i) != 0;
  ++i;
  r.stages_json = s.Text(i++);
  return r;
}

std::optional<FlightRecord> ResultsReader::Flight(int64_t job_id) const {
  Statement s = db_.Prepare(
      "SELECT impacted, impact_time_s, e_pos_m, e_speed_mps, downtrack_miss_km,"
      " crosstrack_miss_km, t_closed_loop_s, t_open_loop_s, dtf_s, cycles, converged_cycles,"
      " median_solve_s, max_solve_s, real_time_margin FROM guidance_run WHERE job_id = ?");
  s.Bind(1, job_id);
  if (!s.Step()) return std::nullopt;
  constexpr double kNull = std::numeric_limits<double>::quiet_NaN();
  FlightRecord f;
  int i = 0;
  f.impacted = s.Int(i++) != 0;
  for (double* v : {&f.impact_time_s, &f.e_pos_m, &f.e_speed_mps, &f.downtrack_miss_km,
                    &f.crosstrack_miss_km, &f.t_closed_loop_s, &f.t_open_loop_s, &f.dtf_s})
    *v = s.OptionalDouble(i++).value_or(kNull);
  f.cycles = static_cast<int>(s.Int(i++));
  f.converged_cycles = static_cast<int>(s.Int(i++));
  for (double* v : {&f.median_solve_s, &f.max_solve_s, &f.real_time_margin})
    *v = s.OptionalDouble(i++).value_or(kNull);
  return f;
}

NodeTable ResultsReader::Nodes(int64_t job_id) const {
  Statement s = db_.Prepare("SELECT * FROM node WHERE job_id = ? ORDER BY k");
  s.Bind(1, job_id);
  NodeTable t;
  for (int c = 2; c < s.ColumnCount(); ++c) t.columns.push_back(s.ColumnName(c));
  std::vector<std::vector<double>> rows;
  while (s.Step()) {
    std::vector<double> row;
    for (int c = 2; c < s.ColumnCount(); ++c) row.push_back(s.Double(c));
    rows.push_back(std::move(row));
  }
  t.rows.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(t.columns.size()));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c) t.rows(Eigen::Index(r), Eigen::Index(c)) = rows[r][c];
  return t;
}

std::optional<LglTrajectory> ResultsReader::Trajectory(int64_t job_id) const {
  const NodeTable t = Nodes(job_id);
  const auto m = t.rows.rows();
  if (m < 2) return std::nullopt;
  constexpr double kRad = M_PI / 180.0;
  // Node values back to SI radians, in NodeVector order.
  const char* names[kNodeDim] = {"x_m",       "y_m",       "z_m",           "vx_mps",        "vy_mps",
                                 "vz_mps",    "alpha_deg", "sigma_deg",     "u_alpha_deg_s", "u_sigma_deg_s"};
  Eigen::MatrixXd values(m, kNodeDim);
  for (int c = 0; c < kNodeDim; ++c) {
    const int col = t.Column(names[c]);
    values.col(c) = t.rows.col(col) * (c >= 6 ? kRad : 1.0);
  }
  const double tf = t.rows(m - 1, t.Column("t_s"));
  return LglTrajectory(MakeLglGrid(static_cast<int>(m) - 1).tau, tf, std::move(values));
}

std::optional<StartPoint> ResultsReader::NlpPoint(int64_t job_id) const {
  Statement s = db_.Prepare("SELECT x, lambda, z_lower, z_upper FROM nlp_point WHERE job_id = ?");
  s.Bind(1, job_id);
  if (!s.Step()) return std::nullopt;
  StartPoint p;
  p.x = ToEigen(s.Blob(0));
  p.lambda = ToEigen(s.Blob(1));
  p.z_lo = ToEigen(s.Blob(2));
  p.z_up = ToEigen(s.Blob(3));
  return p;
}

}  // namespace cavopt
