#include "results_schema/results_reader.hpp"

#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/cav_transcription.hpp"
#include "core/lgl.hpp"
#include "results_schema/record_io.hpp"
#include "results_schema/schema_migrations.hpp"

namespace cavopt {

namespace {
Database OpenExisting(const std::string& path, double busy_timeout_s) {
  if (!std::filesystem::exists(path)) throw SqliteError("no such database: " + path);
  if (!std::filesystem::is_regular_file(path)) throw SqliteError("not a regular file: " + path);
  // A database in WAL mode needs its -shm file; where it cannot be made
  // (a read-only mount or folder) and nobody can be writing, read it immutable.
  const bool writable_dir =
      access(std::filesystem::absolute(path).parent_path().c_str(), W_OK) == 0 &&
      access(path.c_str(), W_OK) == 0;
  for (const Database::Mode mode : {Database::Mode::kReadOnly, Database::Mode::kImmutable}) {
    // Immutable reads ignore the WAL: with committed results still in it (a
    // killed run's), they would show an older database without a word.
    std::error_code ec;
    const std::string wal = path + "-wal";
    if (mode == Database::Mode::kImmutable && std::filesystem::exists(wal, ec) &&
        std::filesystem::file_size(wal, ec) > 0)
      throw SqliteError(path + ": its results are partly in " + wal +
                            ", which cannot be read where the folder is not writable (SQLite needs"
                            " its -shm file beside it); copy the database with its -wal to a"
                            " writable folder and read it there",
                        SQLITE_READONLY);
    try {
      Database db(path, mode, busy_timeout_s);
      db.Exec("PRAGMA query_only = ON");
      CheckSchemaCurrent(db);
      return db;
    } catch (const SqliteError& e) {
      const int c = e.code() & 0xff;
      if (mode == Database::Mode::kImmutable || writable_dir ||
          (c != SQLITE_CANTOPEN && c != SQLITE_READONLY && c != SQLITE_IOERR)) {
        const std::string what = e.what();
        if (what.find(path) != std::string::npos) throw;
        throw SqliteError(path + ": not a readable cavopt results database (" + what + ")", e.code());
      }
    }
  }
  throw SqliteError("cannot open " + path);
}

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
}  // namespace

ResultsReader::ResultsReader(const std::string& path, double busy_timeout_s)
    : db_(OpenExisting(path, busy_timeout_s)) {}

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
  std::optional<Statement> prepared;
  try {
    prepared.emplace(db_.Prepare(sql));
  } catch (const SqliteError& e) {
    if (sel.where.empty()) throw;
    throw SqliteError("--where \"" + sel.where + "\" is not one SQL condition on job columns: " +
                      e.what());
  }
  Statement& s = *prepared;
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
  if (!ParseJobStatus(s.Text(3), &j.status))
    throw SqliteError(db_.path() + ": job " + std::to_string(job_id) + " has an unknown status '" +
                      s.Text(3) + "'");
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
  return ReadRecord(db_, "solution", job_id, SolutionFields());
}

std::optional<FlightRecord> ResultsReader::Flight(int64_t job_id) const {
  return ReadRecord(db_, "guidance_run", job_id, FlightFields());
}

std::vector<CycleRecord> ResultsReader::Cycles(int64_t job_id) const {
  return ReadRecords(db_, "guidance_cycle", job_id, CycleFields(), "cycle");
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
  const std::optional<Mesh> mesh = SolutionMesh(job_id);
  if (!mesh || mesh->NumNodes() != m) return std::nullopt;
  return LglTrajectory(*mesh, tf, std::move(values));
}

std::optional<Mesh> ResultsReader::SolutionMesh(int64_t job_id) const {
  const std::optional<SolutionRecord> s = Solution(job_id);
  if (!s) return std::nullopt;
  const std::vector<SegmentRecord> segments =
      ReadRecords(db_, "mesh_segment", job_id, SegmentFields(), "segment");
  if (segments.empty()) {  // written before schema v5: one global segment
    Statement n = db_.Prepare("SELECT count(*) FROM node WHERE job_id = ?");
    n.Bind(1, job_id);
    n.Step();
    const int64_t m = n.Int(0);
    if (m < 3) return std::nullopt;
    return Mesh::Single(static_cast<int>(m) - 1);
  }
  try {
    return MeshOf(segments, s->zero_mode);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(db_.path() + ": job " + std::to_string(job_id) + ": stored mesh: " + e.what());
  }
}

std::vector<MeshPassRecord> ResultsReader::MeshPasses(int64_t job_id) const {
  return ReadRecords(db_, "mesh_pass", job_id, MeshPassFields(), "pass");
}

std::vector<SensitivityRecord> ResultsReader::Sensitivities(int64_t job_id) const {
  return ReadRecords(db_, "solution_sensitivity", job_id, SensitivityFields(), "position");
}

namespace {
// The four vectors of a stored NLP point, from the statement's first columns.
StartPoint PointOfRow(Statement& s) {
  StartPoint p;
  p.x = ToEigen(s.Blob(0));
  p.lambda = ToEigen(s.Blob(1));
  p.z_lo = ToEigen(s.Blob(2));
  p.z_up = ToEigen(s.Blob(3));
  return p;
}

// The mesh of a stored point from its JSON columns (at `col`: breaks,
// degrees, zero mode), naming where it is in an error.
Mesh MeshOfRow(const Database& db, Statement& s, int col, const std::string& where) {
  try {
    return Mesh(nlohmann::json::parse(s.Text(col)).get<std::vector<double>>(),
                nlohmann::json::parse(s.Text(col + 1)).get<std::vector<int>>(), s.Int(col + 2) != 0);
  } catch (const std::exception& e) {
    throw std::runtime_error(db.path() + ": " + where + ": stored point's mesh: " + e.what());
  }
}

// A stored point is read only as a point of the transcription it was written
// by (schema v9): by default the LGL transcription of the CAV, layout 1, the
// one this program builds for a stored case.
struct PointLayout {
  CollocationScheme scheme = CollocationScheme::kLgl;
  int layout = CavTranscription::kLayoutVersion;
};
void CheckPointLayout(const Database& db, Statement& s, int scheme_col, const std::string& where,
                      const PointLayout& want = {}) {
  const std::string scheme = s.Text(scheme_col);
  const int64_t layout = s.Int(scheme_col + 1);
  if (scheme == ToString(want.scheme) && layout == want.layout) return;
  throw std::runtime_error(db.path() + ": " + where + ": the stored point is a " + scheme +
                           " point of layout " + std::to_string(layout) + "; this cavopt reads " +
                           ToString(want.scheme) + " points of layout " + std::to_string(want.layout));
}

std::optional<StartPoint> ReadNlpPoint(const Database& db, int64_t job_id, const PointLayout& want) {
  Statement s = db.Prepare(
      "SELECT x, lambda, z_lower, z_upper, scheme, layout FROM nlp_point WHERE job_id = ?");
  s.Bind(1, job_id);
  if (!s.Step()) return std::nullopt;
  CheckPointLayout(db, s, 4, "job " + std::to_string(job_id), want);
  return PointOfRow(s);
}
}  // namespace

std::optional<StartPoint> ResultsReader::NlpPoint(int64_t job_id) const {
  return ReadNlpPoint(db_, job_id, {});
}

std::optional<StartPoint> ResultsReader::NlpPoint(int64_t job_id, const Transcription& as) const {
  std::optional<StartPoint> p = ReadNlpPoint(db_, job_id, {as.Scheme(), as.LayoutVersion()});
  if (p && (p->x.size() != as.NumVariables() ||
            (p->lambda.size() > 0 && p->lambda.size() != as.NumConstraints())))
    throw std::runtime_error(db_.path() + ": job " + std::to_string(job_id) + ": the stored point has " +
                             std::to_string(p->x.size()) + " variables and " +
                             std::to_string(p->lambda.size()) + " multipliers; the transcription " +
                             std::to_string(as.NumVariables()) + " and " +
                             std::to_string(as.NumConstraints()));
  return p;
}

std::optional<ResultsReader::StoredPoint> ResultsReader::AttemptPoint(int64_t job_id,
                                                                     int attempt) const {
  Statement s = db_.Prepare(
      "SELECT x, lambda, z_lower, z_upper, breaks_json, degrees_json, zero_mode, scheme, layout"
      " FROM attempt_point WHERE job_id = ? AND attempt = ?");
  s.Bind(1, job_id).Bind(2, int64_t{attempt});
  if (!s.Step()) return std::nullopt;
  const std::string where = "job " + std::to_string(job_id) + " attempt " + std::to_string(attempt);
  CheckPointLayout(db_, s, 7, where);
  StartPoint p = PointOfRow(s);
  return StoredPoint{std::move(p), MeshOfRow(db_, s, 4, where)};
}

namespace {
AttemptRecord ReadAttempt(Statement& s) {
  AttemptRecord a;
  a.job_id = s.Int(0);
  a.attempt = static_cast<int>(s.Int(1));
  if (!s.IsNull(2)) a.study_id = s.Int(2);
  if (!s.IsNull(3)) a.round = static_cast<int>(s.Int(3));
  a.start = s.IsNull(4) ? (s.IsNull(5) ? "guess" : "planned") : s.Text(4);
  if (!s.IsNull(5)) a.seed_job_id = s.Int(5);
  if (!s.IsNull(6)) a.seed_attempt = static_cast<int>(s.Int(6));
  if (!ParseAttemptOutcome(s.Text(7), &a.outcome)) a.outcome = AttemptOutcome::kInterrupted;
  if (!s.IsNull(8)) a.cost_J = s.Double(8);
  a.converged = !s.IsNull(9) && s.Int(9) != 0;
  a.kept = s.Int(10) != 0;
  if (!s.IsNull(11)) a.iterations = static_cast<int>(s.Int(11));
  a.reason = s.IsNull(12) ? "" : s.Text(12);
  a.linear_solver = s.IsNull(13) ? "" : s.Text(13);
  if (!s.IsNull(14)) a.factorizations = static_cast<int>(s.Int(14));
  a.fallbacks = static_cast<int>(s.Int(15));
  a.fallback_reason = s.IsNull(16) ? "" : s.Text(16);
  a.watchdog_reason = s.IsNull(17) ? "" : s.Text(17);
  a.seed_import = s.IsNull(18) ? "" : s.Text(18);
  return a;
}
constexpr const char* kAttemptColumns =
    "SELECT job_id, attempt, study_id, round, start, seed_job_id, seed_attempt, outcome, cost_J,"
    " coalesce(converged, outcome = 'converged'), kept, iterations, reason, linear_solver,"
    " factorizations, fallbacks, fallback_reason, watchdog_reason, seed_import FROM attempt";
}  // namespace

std::vector<AttemptRecord> ResultsReader::Attempts(std::optional<int64_t> job_id) const {
  Statement s = db_.Prepare(std::string(kAttemptColumns) +
                            (job_id ? " WHERE job_id = ?" : "") + " ORDER BY job_id, attempt");
  if (job_id) s.Bind(1, *job_id);
  std::vector<AttemptRecord> out;
  while (s.Step()) out.push_back(ReadAttempt(s));
  return out;
}

std::optional<AttemptRecord> ResultsReader::Attempt(int64_t job_id, int attempt) const {
  Statement s = db_.Prepare(std::string(kAttemptColumns) + " WHERE job_id = ? AND attempt = ?");
  s.Bind(1, job_id).Bind(2, int64_t{attempt});
  if (!s.Step()) return std::nullopt;
  return ReadAttempt(s);
}

std::optional<ImportedPoint> ResultsReader::SolutionAsImport(int64_t job_id) const {
  Statement s = db_.Prepare(
      "SELECT p.x, p.lambda, p.z_lower, p.z_upper, p.breaks_json, p.degrees_json, p.zero_mode,"
      " p.scheme, p.layout, a.attempt, a.uid, a.cost_J, a.tf_s"
      " FROM attempt a JOIN attempt_point p USING (job_id, attempt) JOIN solution s USING (job_id)"
      " WHERE a.job_id = ? AND a.kept = 1 AND s.converged = 1 AND a.cost_J IS NOT NULL"
      " ORDER BY a.cost_J, a.attempt LIMIT 1");
  s.Bind(1, job_id);
  if (!s.Step()) return std::nullopt;
  const std::string where = "job " + std::to_string(job_id) + " attempt " + std::to_string(s.Int(9));
  CheckPointLayout(db_, s, 7, where);
  ImportedPoint p;
  p.point = PointOfRow(s);
  p.mesh = MeshOfRow(db_, s, 4, where);
  p.source_job_id = job_id;
  p.source_attempt = static_cast<int>(s.Int(9));
  p.uid = s.Text(10);
  p.cost_J = s.Double(11);
  p.tf_s = s.OptionalDouble(12);
  p.source_file = std::filesystem::absolute(db_.path()).lexically_normal().string();
  const JobRecord job = Job(job_id);
  p.source_case_hash = job.case_hash;
  p.spec = job.spec;
  return p;
}

std::optional<ImportedPoint> ResultsReader::Imported(const std::string& uid) const {
  Statement s = db_.Prepare(
      "SELECT x, lambda, z_lower, z_upper, breaks_json, degrees_json, zero_mode, scheme, layout,"
      " source_file, source_job_id, source_attempt, source_case_hash, problem_hash, spec_json,"
      " cost_J, tf_s FROM imported_point WHERE uid = ?");
  s.Bind(1, uid);
  if (!s.Step()) return std::nullopt;
  const std::string where = "imported solution " + uid;
  CheckPointLayout(db_, s, 7, where);
  ImportedPoint p;
  p.uid = uid;
  p.point = PointOfRow(s);
  p.mesh = MeshOfRow(db_, s, 4, where);
  p.source_file = s.Text(9);
  p.source_job_id = s.Int(10);
  p.source_attempt = static_cast<int>(s.Int(11));
  p.source_case_hash = s.Text(12);
  p.problem_hash = s.Text(13);
  std::string why;
  if (!CaseSpec::FromJson(nlohmann::json::parse(s.Text(14)), &p.spec, &why))
    throw std::runtime_error(db_.path() + ": " + where + ": its case: " + why);
  p.cost_J = s.Double(15);
  p.tf_s = s.OptionalDouble(16);
  return p;
}

}  // namespace cavopt
