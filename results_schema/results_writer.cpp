#include "results_schema/results_writer.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "case/result_records.hpp"
#include "case/sha256.hpp"
#include "core/cav_transcription.hpp"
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

int ResultsWriter::UnlinkReplacedJobs(int64_t study_id, const std::vector<int64_t>& jobs) {
  const std::set<int64_t> now(jobs.begin(), jobs.end());
  std::vector<int64_t> replaced;
  Statement q = db_.Prepare("SELECT job_id FROM study_job WHERE study_id = ? AND position < ?");
  q.Bind(1, study_id).Bind(2, static_cast<int64_t>(jobs.size()));
  while (q.Step())
    if (!now.count(q.Int(0))) replaced.push_back(q.Int(0));
  Statement d = db_.Prepare("DELETE FROM study_job WHERE study_id = ? AND job_id = ?");
  for (int64_t id : replaced) d.Bind(1, study_id).Bind(2, id).Run();
  return static_cast<int>(replaced.size());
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
  InsertRecords(db_, "solution_sensitivity", "position", job_id, SensitivityFields(),
                SensitivityRecordsOf(r));
  if (r.trajectory)
    WriteTable("node", "k", job_id,
               MakeNodeTable(params, *r.trajectory, r.certificate ? &*r.certificate : nullptr));
  if (r.verification && r.verification->samples)
    WriteTable("sample", "i", job_id, MakePropagatedTable(params, *r.verification->samples));
  const IpoptSolver::Summary& su = r.summary;
  if (su.x.size() > 0)
    InsertNlpPoint(job_id, r.scheme, r.layout, StartPoint{su.x, su.lambda, su.z_lo, su.z_up});
}

void ResultsWriter::WriteNlpPoint(int64_t job_id, const Transcription& of, const StartPoint& p) {
  db_.Prepare("DELETE FROM nlp_point WHERE job_id = ?").Bind(1, job_id).Run();
  InsertNlpPoint(job_id, of.Scheme(), of.LayoutVersion(), p);
}

void ResultsWriter::InsertNlpPoint(int64_t job_id, CollocationScheme scheme, int layout,
                                   const StartPoint& p) {
  db_.Prepare("INSERT INTO nlp_point (job_id, x, lambda, z_lower, z_upper, scheme, layout)"
              " VALUES (?,?,?,?,?,?,?)")
      .Bind(1, job_id).BindBlob(2, ToVector(p.x)).BindBlob(3, ToVector(p.lambda))
      .BindBlob(4, ToVector(p.z_lo)).BindBlob(5, ToVector(p.z_up))
      .Bind(6, std::string(ToString(scheme))).Bind(7, int64_t{layout}).Run();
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

namespace {
// The replacement rule: the first result, or a converged one of lower J.
bool Replaces(std::optional<double> stored_j, const CaseResult& r) {
  return !stored_j || (r.Converged() && r.metrics.cost_J < *stored_j);
}
}  // namespace

std::optional<double> ResultsWriter::StoredCost(int64_t job_id) {
  Statement q = db_.Prepare("SELECT cost_J FROM solution WHERE job_id = ? AND converged = 1");
  q.Bind(1, job_id);
  if (q.Step() && !q.IsNull(0)) return q.Double(0);
  return std::nullopt;
}

bool ResultsWriter::WouldStore(int64_t job_id, const CaseResult& r) {
  return Replaces(StoredCost(job_id), r);
}

bool ResultsWriter::RecordResult(int64_t job_id, const CaseSpec& spec, const CaseResult& r,
                                 std::optional<int64_t> seed, std::optional<int> attempt) {
  // A stored converged solution is replaced only by a better one (lower J);
  // the attempt that found a worse one is recorded all the same. The
  // comparison and the write are one write transaction: two workers on one
  // job (starts of one round) cannot both find themselves better.
  Transaction t(db_);
  const std::optional<double> stored_j = StoredCost(job_id);
  const bool keep = Replaces(stored_j, r);
  // What the attempt found, kept or not (case_optima).
  auto note_attempt = [&](bool kept) {
    if (!attempt) return;
    Statement a = db_.Prepare(
        "UPDATE attempt SET cost_J = ?, tf_s = ?, converged = ?, kept = ? WHERE job_id = ? AND attempt = ?");
    if (r.IsSolutionUsable()) a.Bind(1, r.metrics.cost_J).Bind(2, r.metrics.tf_s);
    else a.BindNull(1).BindNull(2);
    a.Bind(3, int64_t{r.Converged()}).Bind(4, int64_t{kept}).Bind(5, job_id).Bind(6, *attempt).Run();
    WriteAttemptFactorization(job_id, *attempt, r);
    if (r.Converged() && r.summary.x.size() > 0) WriteAttemptPoint(job_id, *attempt, r);
  };
  if (!keep) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "not stored: the stored solution (J = %.10g) is as good or better than this"
                  " one (%s, J = %.10g)",
                  *stored_j, ToString(r.summary.status), r.metrics.cost_J);
    if (attempt)
      EndAttempt(job_id, *attempt,
                 r.Converged() ? AttemptOutcome::kConverged : AttemptOutcome::kNotConverged, why,
                 r.TotalIterations(), r.total_seconds);
    note_attempt(false);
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
  WriteSolution(job_id, spec.Parameters(), r);
  note_attempt(r.Converged());
  FinishJob(job_id, end);
  t.Commit();
  return true;
}

void ResultsWriter::WriteAttemptPoint(int64_t job_id, int attempt, const CaseResult& r) {
  const IpoptSolver::Summary& su = r.summary;
  db_.Prepare(
         "INSERT OR REPLACE INTO attempt_point (job_id, attempt, x, lambda, z_lower, z_upper,"
         " breaks_json, degrees_json, zero_mode, scheme, layout) VALUES (?,?,?,?,?,?,?,?,?,?,?)")
      .Bind(1, job_id).Bind(2, int64_t{attempt}).BindBlob(3, ToVector(su.x))
      .BindBlob(4, ToVector(su.lambda)).BindBlob(5, ToVector(su.z_lo)).BindBlob(6, ToVector(su.z_up))
      .Bind(7, nlohmann::json(r.mesh.breaks()).dump()).Bind(8, nlohmann::json(r.mesh.degrees()).dump())
      .Bind(9, int64_t{r.mesh.zero_mode()}).Bind(10, std::string(ToString(r.scheme)))
      .Bind(11, int64_t{r.layout}).Run();
}

void ResultsWriter::RecordFailure(int64_t job_id, const std::string& reason, double wall) {
  db_.Prepare(
         "UPDATE job SET status = ?, failure_reason = ?, finished_at = ?, wall_seconds = ?"
         " WHERE job_id = ?")
      .Bind(1, ToString(JobStatus::kFailed)).Bind(2, reason).Bind(3, UtcNow()).Bind(4, wall)
      .Bind(5, job_id).Run();
}

void ResultsWriter::WriteAttemptFactorization(int64_t job_id, int attempt, const CaseResult& r) {
  // The same figures as the solution's columns, for every attempt, kept or not.
  const FactorizationRecord s = FactorizationRecordOf(r);
  Statement a = db_.Prepare(
      "UPDATE attempt SET linear_solver = ?, factorizations = ?, factorization_seconds = ?,"
      " fallbacks = ?, fallback_reason = ?, watchdog_reason = ? WHERE job_id = ? AND attempt = ?");
  auto text = [&a](int i, const std::string& v) {
    if (v.empty()) a.BindNull(i); else a.Bind(i, v);
  };
  text(1, s.linear_solver);
  if (s.factorizations) a.Bind(2, int64_t{*s.factorizations}); else a.BindNull(2);
  if (s.factorization_seconds) a.Bind(3, *s.factorization_seconds); else a.BindNull(3);
  a.Bind(4, int64_t{s.fallbacks});
  text(5, s.fallback_reason);
  text(6, s.watchdog_reason);
  a.Bind(7, job_id).Bind(8, attempt).Run();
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
  AttemptStart start;
  start.seed_job_id = seed;
  return BeginAttempt(job_id, start, ipopt_log);
}

int ResultsWriter::BeginAttempt(int64_t job_id, const AttemptStart& a, const std::string& ipopt_log) {
  const std::optional<int64_t> seed = a.seed_job_id;
  Transaction t(db_);
  MarkRunning(job_id, seed);
  Statement q = db_.Prepare("SELECT attempts FROM job WHERE job_id = ?");
  q.Bind(1, job_id);
  q.Step();
  const int n = static_cast<int>(q.Int(0));
  q.Reset();
  Statement s = db_.Prepare(
      "INSERT INTO attempt (job_id, attempt, seed_job_id, started_at, ipopt_log, seed_attempt,"
      " study_id, round, start, seed_import, uid)"
      " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, lower(hex(randomblob(16))))");
  s.Bind(1, job_id).Bind(2, n);
  if (seed) s.Bind(3, *seed); else s.BindNull(3);
  s.Bind(4, UtcNow()).Bind(5, ipopt_log);
  if (a.seed_attempt) s.Bind(6, int64_t{*a.seed_attempt}); else s.BindNull(6);
  if (a.study_id) s.Bind(7, *a.study_id); else s.BindNull(7);
  if (a.round) s.Bind(8, int64_t{*a.round}); else s.BindNull(8);
  s.Bind(9, !a.start.empty() ? a.start : seed ? std::string("neighbour") : std::string("guess"));
  if (!a.seed_import.empty()) s.Bind(10, a.seed_import); else s.BindNull(10);
  s.Run();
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

void ResultsWriter::SettleJob(int64_t job_id, bool complete, const std::string& reason) {
  Statement q = db_.Prepare("SELECT count(*) FROM solution WHERE job_id = ? AND converged = 1");
  q.Bind(1, job_id);
  q.Step();
  const bool solved = q.Int(0) > 0;
  q.Reset();
  if (solved) {
    db_.Prepare("UPDATE job SET status = ?, failure_reason = NULL WHERE job_id = ?")
        .Bind(1, ToString(JobStatus::kDone)).Bind(2, job_id).Run();
  } else if (!complete) {
    MarkPending(job_id);
  } else {
    db_.Prepare("UPDATE job SET status = ?, failure_reason = coalesce(failure_reason, ?),"
                " finished_at = coalesce(finished_at, ?) WHERE job_id = ?")
        .Bind(1, ToString(JobStatus::kFailed)).Bind(2, reason).Bind(3, UtcNow()).Bind(4, job_id).Run();
  }
}

std::optional<int> ResultsWriter::SolutionVersion(int64_t job_id, std::optional<int> as_of_round) {
  // The kept attempts' J only fall (a solution is replaced by a better one),
  // so the solution as of a round is its kept attempt of lowest J so far.
  Statement q = db_.Prepare(
      "SELECT (SELECT a.attempt FROM attempt a JOIN attempt_point p USING (job_id, attempt)"
      "         WHERE a.job_id = s.job_id AND a.kept = 1 AND coalesce(a.round, 0) <= ?"
      "         ORDER BY a.cost_J, a.attempt LIMIT 1),"
      "       (SELECT max(attempt) FROM attempt a WHERE a.job_id = s.job_id AND a.outcome = 'converged'),"
      "       EXISTS (SELECT 1 FROM attempt a WHERE a.job_id = s.job_id AND a.kept = 1)"
      " FROM solution s WHERE s.job_id = ? AND s.converged = 1");
  q.Bind(1, int64_t{as_of_round.value_or(1 << 30)}).Bind(2, job_id);
  if (!q.Step()) return std::nullopt;
  if (!q.IsNull(0)) return static_cast<int>(q.Int(0));
  if (q.Int(2) != 0) return std::nullopt;  // kept attempts exist, none by that round
  // A solution stored before schema v6 (or without an attempt): its point is
  // entered under its last converged attempt, so later starts can name it.
  const int version = q.IsNull(1) ? 0 : static_cast<int>(q.Int(1));
  q.Reset();
  // Its mesh: the stored segments, or (before schema v5) one global segment.
  std::vector<double> breaks = {0.0};
  std::vector<int> degrees;
  bool zero_mode = false;
  {
    Statement m = db_.Prepare(
        "SELECT break_end, degree, (SELECT zero_mode FROM solution WHERE job_id = ?)"
        " FROM mesh_segment WHERE job_id = ? ORDER BY segment");
    m.Bind(1, job_id).Bind(2, job_id);
    while (m.Step()) {
      breaks.push_back(m.Double(0));
      degrees.push_back(static_cast<int>(m.Int(1)));
      zero_mode = m.Int(2) != 0;
    }
  }
  if (degrees.empty()) {
    Statement n = db_.Prepare("SELECT count(*) FROM node WHERE job_id = ?");
    n.Bind(1, job_id);
    n.Step();
    breaks.push_back(1.0);
    degrees.push_back(static_cast<int>(n.Int(0)) - 1);
  }
  Transaction t(db_);
  db_.Prepare(
         "INSERT OR REPLACE INTO attempt_point (job_id, attempt, x, lambda, z_lower, z_upper,"
         " breaks_json, degrees_json, zero_mode, scheme, layout)"
         " SELECT n.job_id, ?, n.x, n.lambda, n.z_lower, n.z_upper, ?, ?, ?, n.scheme, n.layout"
         " FROM nlp_point n WHERE n.job_id = ?")
      .Bind(1, int64_t{version}).Bind(2, nlohmann::json(breaks).dump())
      .Bind(3, nlohmann::json(degrees).dump()).Bind(4, int64_t{zero_mode}).Bind(5, job_id).Run();
  if (version > 0)
    db_.Prepare("UPDATE attempt SET kept = 1, converged = 1,"
                " cost_J = coalesce(cost_J, (SELECT cost_J FROM solution WHERE job_id = ?))"
                " WHERE job_id = ? AND attempt = ?")
        .Bind(1, job_id).Bind(2, job_id).Bind(3, int64_t{version}).Run();
  t.Commit();
  return version;
}

void ResultsWriter::SetOptimumCheck(int64_t job_id, OptimumCheck check) {
  db_.Prepare("UPDATE job SET optimum_check = ? WHERE job_id = ?")
      .Bind(1, ToString(check))
      .Bind(2, job_id)
      .Run();
}

int64_t ResultsWriter::BeginRun(std::optional<int64_t> study_id, int workers,
                                std::optional<std::pair<int, int>> shard) {
  // The uid survives copies of the database, so a merged shard's runs are
  // told apart from the runs it was copied with.
  Statement s = db_.Prepare(
      "INSERT INTO run (study_id, started_at, workers, uid, shard, shard_count)"
      " VALUES (?, ?, ?, lower(hex(randomblob(16))), ?, ?)");
  if (study_id) s.Bind(1, *study_id); else s.BindNull(1);
  s.Bind(2, UtcNow()).Bind(3, workers);
  if (shard) s.Bind(4, int64_t{shard->first}).Bind(5, int64_t{shard->second});
  else s.BindNull(4).BindNull(5);
  s.Run();
  return db_.LastInsertId();
}

void ResultsWriter::EndRun(int64_t run_id, const std::string& outcome, int done, int failed) {
  db_.Prepare("UPDATE run SET finished_at = ?, outcome = ?, jobs_done = ?, jobs_failed = ?"
              " WHERE run_id = ?")
      .Bind(1, UtcNow()).Bind(2, outcome).Bind(3, done).Bind(4, failed).Bind(5, run_id).Run();
}

void ResultsWriter::Import(const ImportedPoint& p) {
  Statement s = db_.Prepare(
      "INSERT OR IGNORE INTO imported_point (uid, source_file, source_job_id, source_attempt,"
      " source_case_hash, problem_hash, spec_json, cost_J, tf_s, x, lambda, z_lower, z_upper,"
      " breaks_json, degrees_json, zero_mode, scheme, layout, imported_at)"
      " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  s.Bind(1, p.uid).Bind(2, p.source_file).Bind(3, p.source_job_id).Bind(4, int64_t{p.source_attempt})
      .Bind(5, p.source_case_hash).Bind(6, p.problem_hash).Bind(7, p.spec.ToJson().dump())
      .Bind(8, p.cost_J);
  if (p.tf_s) s.Bind(9, *p.tf_s); else s.BindNull(9);
  s.BindBlob(10, ToVector(p.point.x)).BindBlob(11, ToVector(p.point.lambda))
      .BindBlob(12, ToVector(p.point.z_lo)).BindBlob(13, ToVector(p.point.z_up))
      .Bind(14, nlohmann::json(p.mesh.breaks()).dump()).Bind(15, nlohmann::json(p.mesh.degrees()).dump())
      .Bind(16, int64_t{p.mesh.zero_mode()}).Bind(17, std::string(ToString(CollocationScheme::kLgl)))
      .Bind(18, int64_t{CavTranscription::kLayoutVersion}).Bind(19, UtcNow()).Run();
}

}  // namespace cavopt
