#include "results_schema/results_writer.hpp"

#include <cstdio>

#include "case/result_records.hpp"
#include "case/sha256.hpp"
#include "core/derived_outputs.hpp"
#include "results_schema/record_io.hpp"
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

}  // namespace

ResultsWriter::ResultsWriter(const std::string& path, double busy_timeout_s)
    : db_(path, Database::Mode::kReadWrite, busy_timeout_s) {
  MigrateSchema(db_);
}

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
  // A job with a converged solution keeps the seed of that solution until a
  // better one replaces it (the attempt row has the new try's seed).
  Statement s = db_.Prepare(
      "UPDATE job SET status = ?, attempts = attempts + 1, started_at = ?, finished_at = NULL,"
      " seed_job_id = CASE WHEN EXISTS (SELECT 1 FROM solution s WHERE s.job_id = job.job_id"
      " AND s.converged) THEN seed_job_id ELSE ? END WHERE job_id = ?");
  s.Bind(1, ToString(JobStatus::kRunning)).Bind(2, UtcNow());
  if (seed) s.Bind(3, *seed); else s.BindNull(3);
  s.Bind(4, job_id).Run();
}

void ResultsWriter::WriteSolution(int64_t job_id, const CavParameters& params,
                                  const CaseResult& r) {
  // A re-solve of a job replaces its previous solution (and, by cascade, nodes).
  db_.Prepare("DELETE FROM solution WHERE job_id = ?").Bind(1, job_id).Run();
  InsertRecord(db_, "solution", job_id, SolutionFields(), SolutionRecordOf(r));
  InsertRecords(db_, "mesh_segment", "segment", job_id, SegmentFields(), SegmentRecordsOf(r));
  InsertRecords(db_, "mesh_pass", "pass", job_id, MeshPassFields(), MeshPassRecordsOf(r));
  if (r.trajectory) WriteTable("node", "k", job_id, MakeNodeTable(params, *r.trajectory));
  if (r.verification && r.verification->samples)
    WriteTable("sample", "i", job_id, MakePropagatedTable(params, *r.verification->samples));
  const IpoptSolver::Summary& su = r.summary;
  if (su.x.size() > 0)
    db_.Prepare("INSERT INTO nlp_point (job_id, x, lambda, z_lower, z_upper) VALUES (?,?,?,?,?)")
        .Bind(1, job_id).BindBlob(2, ToVector(su.x)).BindBlob(3, ToVector(su.lambda))
        .BindBlob(4, ToVector(su.z_lo)).BindBlob(5, ToVector(su.z_up)).Run();
}

void ResultsWriter::WriteTable(const std::string& table, const char* index_column,
                               int64_t job_id, const NodeTable& t) {
  std::string sql = "INSERT INTO " + table + " (job_id, " + index_column;
  std::string marks = "?, ?";
  for (const std::string& c : t.columns) {
    sql += ", " + c;
    marks += ", ?";
  }
  Statement s = db_.Prepare(sql + ") VALUES (" + marks + ")");
  for (int r = 0; r < t.rows.rows(); ++r) {
    s.Bind(1, job_id).Bind(2, int64_t{r});
    for (int c = 0; c < t.rows.cols(); ++c) s.Bind(3 + c, t.rows(r, c));
    s.Run();
  }
}

void ResultsWriter::FinishJob(int64_t job_id, const JobEnd& end) {
  const bool done = end.failure_reason.empty();
  Statement j = db_.Prepare(
      "UPDATE job SET status = ?, failure_reason = ?, finished_at = ?, wall_seconds = ?,"
      " seed_job_id = ? WHERE job_id = ?");
  j.Bind(1, ToString(done ? JobStatus::kDone : JobStatus::kFailed));
  if (done) j.BindNull(2); else j.Bind(2, end.failure_reason);
  j.Bind(3, UtcNow()).Bind(4, end.wall_seconds);
  if (end.seed_job_id) j.Bind(5, *end.seed_job_id); else j.BindNull(5);
  j.Bind(6, job_id).Run();
  if (end.attempt)
    EndAttempt(job_id, *end.attempt,
               done ? AttemptOutcome::kConverged : AttemptOutcome::kNotConverged,
               end.failure_reason, end.iterations, end.wall_seconds);
}

void ResultsWriter::RecordJob(int64_t job_id, const std::function<void()>& rows,
                              const JobEnd& end) {
  Transaction t(db_);
  rows();
  FinishJob(job_id, end);
  t.Commit();
}

bool ResultsWriter::RecordResult(int64_t job_id, const CaseSpec& spec, const CaseResult& r,
                                 std::optional<int64_t> seed, std::optional<int> attempt) {
  // A stored converged solution is replaced only by a better one (lower J);
  // the attempt that found a worse one is recorded all the same.
  std::optional<double> stored_j;
  {
    Statement q = db_.Prepare("SELECT cost_J FROM solution WHERE job_id = ? AND converged = 1");
    q.Bind(1, job_id);
    if (q.Step() && !q.IsNull(0)) stored_j = q.Double(0);
  }
  if (stored_j && !(r.Converged() && r.metrics.cost_J < *stored_j)) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "not stored: the stored solution (J = %.10g) is as good or better than this"
                  " one (%s, J = %.10g)",
                  *stored_j, ToString(r.summary.status), r.metrics.cost_J);
    Transaction t(db_);
    if (attempt)
      EndAttempt(job_id, *attempt,
                 r.Converged() ? AttemptOutcome::kConverged : AttemptOutcome::kNotConverged, why,
                 r.TotalIterations(), r.total_seconds);
    // The job keeps its solution, its seed and its status.
    db_.Prepare("UPDATE job SET status = ?, finished_at = ? WHERE job_id = ?")
        .Bind(1, ToString(JobStatus::kDone)).Bind(2, UtcNow()).Bind(3, job_id).Run();
    t.Commit();
    return false;
  }
  JobEnd end;
  if (!r.Converged())
    end.failure_reason = std::string("not converged: ") + ToString(r.summary.status) + " (" +
                         r.summary.message + ")";
  end.wall_seconds = r.total_seconds;
  end.seed_job_id = seed;
  end.attempt = attempt;
  end.iterations = r.TotalIterations();
  RecordJob(job_id, [&] { WriteSolution(job_id, spec.Parameters(), r); }, end);
  return true;
}

void ResultsWriter::RecordFailure(int64_t job_id, const std::string& reason, double wall) {
  db_.Prepare(
         "UPDATE job SET status = ?, failure_reason = ?, finished_at = ?, wall_seconds = ?"
         " WHERE job_id = ?")
      .Bind(1, ToString(JobStatus::kFailed)).Bind(2, reason).Bind(3, UtcNow()).Bind(4, wall)
      .Bind(5, job_id).Run();
}

int ResultsWriter::ResetInterrupted() {
  Transaction t(db_);
  db_.Prepare("UPDATE job SET status = ? WHERE status = ?")
      .Bind(1, ToString(JobStatus::kPending)).Bind(2, ToString(JobStatus::kRunning)).Run();
  const int n = sqlite3_changes(db_.handle());
  db_.Prepare("UPDATE attempt SET outcome = ?, finished_at = ?,"
              " reason = 'the run was killed' WHERE outcome = ?")
      .Bind(1, ToString(AttemptOutcome::kInterrupted)).Bind(2, UtcNow())
      .Bind(3, ToString(AttemptOutcome::kRunning)).Run();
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

void ResultsWriter::EndAttempt(int64_t job_id, int attempt, AttemptOutcome outcome,
                               const std::string& reason, std::optional<int> iterations,
                               double wall_seconds) {
  // Only an open attempt is closed: each is closed once, by whoever learns
  // its outcome first (the worker with its result, or the run for a worker
  // that crashed, timed out or was interrupted).
  Statement s = db_.Prepare(
      "UPDATE attempt SET outcome = ?, reason = ?, iterations = ?, wall_seconds = ?,"
      " finished_at = ? WHERE job_id = ? AND attempt = ? AND outcome = ?");
  s.Bind(1, ToString(outcome));
  if (reason.empty()) s.BindNull(2); else s.Bind(2, reason);
  if (iterations) s.Bind(3, *iterations); else s.BindNull(3);
  s.Bind(4, wall_seconds).Bind(5, UtcNow()).Bind(6, job_id).Bind(7, attempt)
      .Bind(8, ToString(AttemptOutcome::kRunning)).Run();
}

void ResultsWriter::MarkPending(int64_t job_id) {
  db_.Prepare("UPDATE job SET status = ? WHERE job_id = ?")
      .Bind(1, ToString(JobStatus::kPending)).Bind(2, job_id).Run();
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
