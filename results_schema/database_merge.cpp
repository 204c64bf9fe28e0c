#include "results_schema/database_merge.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "results_schema/results_writer.hpp"
#include "results_schema/schema_migrations.hpp"
#include "results_schema/sqlite_db.hpp"
#include "results_schema/writer_lock.hpp"

namespace cavopt {

namespace {

using StudyKey = std::pair<std::string, std::string>;  // name, file hash

std::set<StudyKey> Studies(const Database& db, const std::string& schema = "main") {
  std::set<StudyKey> out;
  Statement s = db.Prepare("SELECT name, file_hash FROM " + schema + ".study");
  while (s.Step()) out.insert({s.Text(0), s.Text(1)});
  return out;
}

std::vector<std::string> Columns(const Database& db, const std::string& table) {
  std::vector<std::string> cols;
  Statement s = db.Prepare("SELECT name FROM pragma_table_info('" + table + "') ORDER BY cid");
  while (s.Step()) cols.push_back(s.Text(0));
  return cols;
}

// Copies rows of s.<table> matching `where` into main.<table>, with the
// columns in `set` taken from named parameters (":<column>") instead.
void CopyRows(Database& db, const std::string& table, const std::string& where,
              const std::map<std::string, int64_t>& set, const std::map<std::string, int64_t>& where_args,
              const std::set<std::string>& skip = {}) {
  std::string cols, exprs;
  for (const std::string& c : Columns(db, table)) {
    if (skip.count(c)) continue;
    if (!cols.empty()) cols += ", ", exprs += ", ";
    cols += "\"" + c + "\"";
    exprs += set.count(c) ? ":" + c : "\"" + c + "\"";
  }
  Statement s = db.Prepare("INSERT INTO main." + table + " (" + cols + ") SELECT " + exprs + " FROM s." +
                           table + " WHERE " + where);
  for (const auto& [c, v] : set) s.Bind(s.ParameterIndex((":" + c).c_str()), v);
  for (const auto& [c, v] : where_args) s.Bind(s.ParameterIndex((":" + c).c_str()), v);
  s.Run();
}

// The tables that hold a job's solution (and a guided flight): every table
// with a job_id column but the job itself, its study links and its attempts.
// The solution first and the flight before its cycles (their foreign keys).
// Not a design search's rows (design_*): they name their cases, they are no
// part of one, and a shard writes none (it runs its study's initial cases).
std::vector<std::string> SolutionTables(const Database& db) {
  std::vector<std::string> tables = {"solution", "guidance_run"};
  Statement t = db.Prepare(
      "SELECT name FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name");
  while (t.Step()) {
    const std::string name = t.Text(0);
    if (name == "job" || name == "study_job" || name == "attempt" || name == "attempt_point" ||
        name == "solution" || name == "guidance_run" || name.rfind("design_", 0) == 0)
      continue;
    for (const std::string& c : Columns(db, name))
      if (c == "job_id") tables.push_back(name);
  }
  return tables;
}

struct Sol {
  bool present = false, converged = false;
  double J = 0;
};
Sol SolutionOf(const Database& db, const std::string& schema, int64_t job) {
  Statement s = db.Prepare("SELECT converged, cost_J FROM " + schema + ".solution WHERE job_id = ?");
  s.Bind(1, job);
  Sol out;
  if (s.Step()) out = {true, s.Int(0) != 0, s.IsNull(1) ? 0.0 : s.Double(1)};
  return out;
}

std::string FolderOf(const std::string& path) {
  return std::filesystem::absolute(path).parent_path().string();
}
bool FolderWritable(const std::string& path) { return access(FolderOf(path).c_str(), W_OK) == 0; }

// How a shard is read. A WAL-mode database needs its -shm file, which SQLite
// cannot create in a folder this process cannot write (a read-only mount):
// there a shard whose -wal is empty or gone is read immutable (its .db holds
// everything); one with transactions in its -wal is refused, since immutable
// would silently read it without them (issue 33, item 10: merge called such a
// shard bad, naming neither the folder nor what to do).
struct ShardAccess {
  bool immutable = false;
};
Database OpenShard(const std::string& path, ShardAccess* how) {
  try {
    Database db(path, Database::Mode::kReadOnly);
    db.UserVersion();  // the first read, where a missing -shm shows
    return db;
  } catch (const SqliteError& e) {
    const int c = e.code() & 0xff;
    if (FolderWritable(path) || (c != SQLITE_CANTOPEN && c != SQLITE_READONLY && c != SQLITE_IOERR)) throw;
  }
  std::error_code ec;
  const std::string wal = path + "-wal";
  if (std::filesystem::exists(wal, ec) && std::filesystem::file_size(wal, ec) > 0)
    throw std::runtime_error(
        "cannot read shard " + path + " here: its folder " + FolderOf(path) +
        " is not writable by this process, and SQLite must create " + path +
        "-shm there to read the transactions still in " + wal +
        " (a run is still writing it, or did not finish). Nothing is wrong with the shard: copy it with its -wal to a"
        " writable folder (cp " + path + " " + wal + " DIR/) and merge that copy, or make the folder writable");
  how->immutable = true;
  Database db(path, Database::Mode::kImmutable);
  db.UserVersion();
  return db;
}

// A shard's studies, once it is known to be a cavopt database of this
// schema version (else an error naming it).
std::set<StudyKey> ShardStudies(const std::string& path, const std::string& out_canonical, ShardAccess* how) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw std::runtime_error("shard " + path + ": no such file");
  if (fs::weakly_canonical(path) == out_canonical)
    throw std::runtime_error("shard " + path + " is the output database itself");
  std::optional<Database> opened;
  try {
    opened.emplace(OpenShard(path, how));
  } catch (const SqliteError& e) {
    throw std::runtime_error("shard " + path + " has " + e.what());
  }
  Database& db = *opened;
  try {
    const int v = db.UserVersion();
    if (v != LatestSchemaVersion())
      throw std::runtime_error("schema version " + std::to_string(v) + "; this cavopt merges version " +
                               std::to_string(LatestSchemaVersion()) +
                               (v < LatestSchemaVersion() ? " (bring it forward with `cavopt migrate --db " + path + "`)"
                                                          : " (it was written by a newer cavopt)"));
    // Every page, not only those the merge reads: a shard with bad pages
    // elsewhere merged with exit 0 (issue 33, item 13).
    std::string problems;
    try {
      Statement check = db.Prepare("PRAGMA integrity_check(5)");
      while (check.Step()) {
        const std::string row = check.Text(0);
        if (row != "ok") problems += (problems.empty() ? "" : "; ") + row;
      }
    } catch (const SqliteError& e) {  // pages too broken for the check to walk
      problems = e.what();
    }
    if (!problems.empty()) throw std::runtime_error("failed SQLite's integrity check: " + problems);
    return Studies(db);
  } catch (const std::exception& e) {
    throw std::runtime_error("shard " + path + " has " + e.what());
  }
}

void CheckStudies(const std::string& path, const std::set<StudyKey>& theirs, const std::set<StudyKey>& studies) {
  for (const StudyKey& k : theirs)
    if (!studies.count(k)) {
      std::string have;
      for (const StudyKey& o : studies) have += (have.empty() ? "" : ", ") + o.first + " (" + o.second.substr(0, 12) + ")";
      throw std::runtime_error("shard " + path + " holds study " + k.first + " (file hash " +
                               k.second.substr(0, 12) + "), which the output does not: it holds " + have +
                               ". Only shards of one study are merged");
    }
}

// A shard read immutable is merged from a copy beside the output: ATTACH
// opens it as the output's connection was opened (no URI, so no
// immutable=1), which needs the -shm it cannot create. The copy has a name
// of its own, made exclusively, and is removed after the merge.
class ShardCopy {
 public:
  ShardCopy(const std::string& shard, const std::string& out_path) {
    std::string name = out_path + ".shard-XXXXXX";
    const int fd = mkstemp(name.data());
    if (fd < 0) throw std::runtime_error("cannot make a copy of shard " + shard + " beside " + out_path);
    close(fd);
    path_ = name;
    try {  // a constructor that throws runs no destructor: the copy goes here then
      const Database src(shard, Database::Mode::kImmutable);
      src.Prepare("VACUUM INTO ?").Bind(1, path_).Run();
      // A writer that started since the check (through another, writable
      // name of the folder) may have changed what was copied.
      std::error_code ec;
      if (std::filesystem::exists(shard + "-wal", ec) && std::filesystem::file_size(shard + "-wal", ec) > 0)
        throw std::runtime_error("shard " + shard + " is being written (its -wal has filled since it was checked);"
                                 " merge it when that run has ended");
    } catch (...) {
      Remove();
      throw;
    }
  }
  ~ShardCopy() { Remove(); }
  ShardCopy(const ShardCopy&) = delete;
  ShardCopy& operator=(const ShardCopy&) = delete;
  const std::string& path() const { return path_; }

 private:
  void Remove() const {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(path_ + suffix, ec);
  }
  std::string path_;
};

class ShardMerge {
 public:
  // `attach` is the file to read (the shard, or its copy); `path` names it.
  ShardMerge(Database& db, const std::string& path, const std::string& attach, DatabaseMerge::Summary* total)
      : db_(db), path_(path), attach_(attach), total_(total) {}
  void Run();

 private:
  void MapStudies();
  void MapJobs();
  void MergeAttempts();
  void MergeRuns();
  void MergeSolutions();
  int64_t Job(int64_t shard_job) const { return jobs_.at(shard_job); }

  Database& db_;
  std::string path_, attach_;
  DatabaseMerge::Summary* total_;
  DatabaseMerge::Summary s_;
  std::map<int64_t, int64_t> studies_, jobs_;
  std::set<int64_t> new_jobs_;
};

void ShardMerge::MapStudies() {
  Statement q = db_.Prepare("SELECT study_id, name, file_hash FROM s.study");
  while (q.Step()) {
    const int64_t sid = q.Int(0);
    Statement m = db_.Prepare("SELECT study_id FROM main.study WHERE name = ? AND file_hash = ?");
    m.Bind(1, q.Text(1)).Bind(2, q.Text(2));
    if (m.Step()) {
      studies_[sid] = m.Int(0);
      continue;
    }
    CopyRows(db_, "study", "study_id = :sid", {}, {{"sid", sid}}, {"study_id"});
    studies_[sid] = db_.LastInsertId();
  }
}

void ShardMerge::MapJobs() {
  Statement q = db_.Prepare("SELECT job_id, case_hash FROM s.job ORDER BY job_id");
  while (q.Step()) {
    const int64_t sj = q.Int(0);
    Statement m = db_.Prepare("SELECT job_id FROM main.job WHERE case_hash = ?");
    m.Bind(1, q.Text(1));
    if (m.Step()) {
      jobs_[sj] = m.Int(0);
      continue;
    }
    // A case the output has not seen: its parameters now, its state below.
    CopyRows(db_, "job", "job_id = :sj", {}, {{"sj", sj}},
             {"job_id", "seed_job_id", "planned_seed_job_id", "status", "attempts", "failure_reason",
              "started_at", "finished_at", "wall_seconds", "optimum_check"});
    jobs_[sj] = db_.LastInsertId();
    new_jobs_.insert(jobs_[sj]);
    ++s_.jobs_added;
  }
  Statement l = db_.Prepare("SELECT study_id, job_id, position FROM s.study_job");
  while (l.Step())
    db_.Prepare("INSERT OR IGNORE INTO main.study_job (study_id, job_id, position) VALUES (?, ?, ?)")
        .Bind(1, studies_.at(l.Int(0))).Bind(2, Job(l.Int(1))).Bind(3, l.Int(2)).Run();
  // The planned seed is the plan's, the same in every shard of one study.
  Statement p = db_.Prepare("SELECT job_id, planned_seed_job_id FROM s.job WHERE planned_seed_job_id IS NOT NULL");
  while (p.Step())
    db_.Prepare("UPDATE main.job SET planned_seed_job_id = ? WHERE job_id = ? AND planned_seed_job_id IS NULL")
        .Bind(1, Job(p.Int(1))).Bind(2, Job(p.Int(0))).Run();
}

void ShardMerge::MergeAttempts() {
  // First every shard attempt's number here (those already here by uid, the
  // new ones after the job's last), then the rows: a seed attempt may be a
  // new attempt of a job merged later.
  struct Att {
    int64_t sjob;
    int sattempt;
    std::string uid;
  };
  std::vector<Att> all;
  Statement q = db_.Prepare("SELECT job_id, attempt, uid FROM s.attempt ORDER BY job_id, attempt");
  while (q.Step()) all.push_back({q.Int(0), static_cast<int>(q.Int(1)), q.IsNull(2) ? "" : q.Text(2)});
  std::map<std::pair<int64_t, int>, int> number;  // (shard job, shard attempt) -> attempt here
  std::vector<const Att*> fresh;
  std::map<int64_t, int> next;  // job here -> its next attempt number
  for (const Att& a : all) {
    const int64_t job = Job(a.sjob);
    Statement m = db_.Prepare("SELECT attempt FROM main.attempt WHERE uid = ? AND job_id = ?");
    m.Bind(1, a.uid).Bind(2, job);
    if (!a.uid.empty() && m.Step()) {
      number[{a.sjob, a.sattempt}] = static_cast<int>(m.Int(0));
      ++s_.attempts_present;
      continue;
    }
    if (!next.count(job)) {
      Statement n = db_.Prepare("SELECT coalesce(max(attempt), 0) FROM main.attempt WHERE job_id = ?");
      n.Bind(1, job).Step();
      next[job] = static_cast<int>(n.Int(0)) + 1;
    }
    number[{a.sjob, a.sattempt}] = next[job]++;
    fresh.push_back(&a);
  }
  // The imported solutions the attempts name (keyed by their source's uid,
  // the same in every shard).
  db_.Exec("INSERT OR IGNORE INTO main.imported_point SELECT * FROM s.imported_point");
  for (const Att* a : fresh) {
    const int64_t job = Job(a->sjob);
    const int n = number.at({a->sjob, a->sattempt});
    Statement r = db_.Prepare("SELECT seed_job_id, seed_attempt, study_id FROM s.attempt WHERE job_id = ? AND attempt = ?");
    r.Bind(1, a->sjob).Bind(2, a->sattempt).Step();
    std::map<std::string, int64_t> set = {{"job_id", job}, {"attempt", n}};
    CopyRows(db_, "attempt", "job_id = :sj AND attempt = :sa", set, {{"sj", a->sjob}, {"sa", a->sattempt}});
    Statement u = db_.Prepare("UPDATE main.attempt SET seed_job_id = ?, seed_attempt = ?, study_id = ?"
                              " WHERE job_id = ? AND attempt = ?");
    if (r.IsNull(0)) u.BindNull(1); else u.Bind(1, Job(r.Int(0)));
    const auto seed_number =
        r.IsNull(0) || r.IsNull(1) ? std::nullopt
                                   : std::optional<int>(number.count({r.Int(0), static_cast<int>(r.Int(1))})
                                                            ? number.at({r.Int(0), static_cast<int>(r.Int(1))})
                                                            : static_cast<int>(r.Int(1)));
    if (seed_number) u.Bind(2, int64_t{*seed_number}); else u.BindNull(2);
    if (r.IsNull(2)) u.BindNull(3); else u.Bind(3, studies_.at(r.Int(2)));
    u.Bind(4, job).Bind(5, int64_t{n}).Run();
    CopyRows(db_, "attempt_point", "job_id = :sj AND attempt = :sa", set, {{"sj", a->sjob}, {"sa", a->sattempt}});
    ++s_.attempts_added;
  }
  // A job counts its attempts (the next attempt's number follows the last).
  for (const auto& [job, n] : next)
    db_.Prepare("UPDATE main.job SET attempts = max(attempts, ?) WHERE job_id = ?")
        .Bind(1, int64_t{n - 1}).Bind(2, job).Run();
}

void ShardMerge::MergeRuns() {
  Statement q = db_.Prepare("SELECT run_id, study_id FROM s.run WHERE uid IS NULL OR uid NOT IN"
                            " (SELECT uid FROM main.run WHERE uid IS NOT NULL)");
  while (q.Step()) {
    std::map<std::string, int64_t> set;
    CopyRows(db_, "run", "run_id = :sr", set, {{"sr", q.Int(0)}}, {"run_id"});
    if (!q.IsNull(1))
      db_.Prepare("UPDATE main.run SET study_id = ? WHERE run_id = ?")
          .Bind(1, studies_.at(q.Int(1))).Bind(2, db_.LastInsertId()).Run();
    ++s_.runs_added;
  }
}

void ShardMerge::MergeSolutions() {
  const std::vector<std::string> tables = SolutionTables(db_);
  for (const auto& [sj, job] : jobs_) {
    const Sol theirs = SolutionOf(db_, "s", sj), ours = SolutionOf(db_, "main", job);
    bool take = false;
    if (theirs.present) {
      if (!ours.present) {
        take = true;
        ++s_.solutions_added;
      } else if (theirs.converged && (!ours.converged || theirs.J < ours.J)) {
        take = true;
        ++s_.solutions_replaced;
      } else {
        ++s_.solutions_kept;
      }
    }
    if (take) {
      for (auto t = tables.rbegin(); t != tables.rend(); ++t)
        db_.Prepare("DELETE FROM main." + *t + " WHERE job_id = ?").Bind(1, job).Run();
      for (const std::string& t : tables) CopyRows(db_, t, "job_id = :sj", {{"job_id", job}}, {{"sj", sj}});
    }
    // The job's state: the shard's where its solution was taken (or the case
    // is new here), else the further along of the two (done, failed, pending).
    Statement r = db_.Prepare("SELECT status, seed_job_id, failure_reason, started_at, finished_at, wall_seconds,"
                              " optimum_check FROM s.job WHERE job_id = ?");
    r.Bind(1, sj).Step();
    Statement o = db_.Prepare("SELECT status FROM main.job WHERE job_id = ?");
    o.Bind(1, job).Step();
    auto rank = [](const std::string& st) { return st == "done" ? 3 : st == "failed" ? 2 : st == "pending" ? 1 : 0; };
    if (take || new_jobs_.count(job) || rank(r.Text(0)) > rank(o.Text(0))) {
      Statement u = db_.Prepare("UPDATE main.job SET status = ?, seed_job_id = ?, failure_reason = ?,"
                                " started_at = ?, finished_at = ?, wall_seconds = ? WHERE job_id = ?");
      u.Bind(1, r.Text(0));
      if (r.IsNull(1)) u.BindNull(2); else u.Bind(2, Job(r.Int(1)));
      for (int i = 2; i <= 4; ++i)
        if (r.IsNull(i)) u.BindNull(i + 1); else u.Bind(i + 1, r.Text(i));
      u.Bind(6, r.OptionalDouble(5)).Bind(7, job).Run();
    }
    if (!r.IsNull(6))
      db_.Prepare("UPDATE main.job SET optimum_check = coalesce(optimum_check, ?) WHERE job_id = ?")
          .Bind(1, r.Text(6)).Bind(2, job).Run();
  }
}

void ShardMerge::Run() {
  db_.Prepare("ATTACH DATABASE ? AS s").Bind(1, attach_).Run();
  try {
    Transaction t(db_);
    MapStudies();
    MapJobs();
    MergeAttempts();
    MergeRuns();
    MergeSolutions();
    db_.Prepare("INSERT INTO main.shard_merge (source_path, merged_at, jobs_added, attempts_added,"
                " attempts_present, solutions_added, solutions_replaced, solutions_kept)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
        .Bind(1, std::filesystem::absolute(path_).string()).Bind(2, UtcNow()).Bind(3, s_.jobs_added)
        .Bind(4, s_.attempts_added).Bind(5, s_.attempts_present).Bind(6, s_.solutions_added)
        .Bind(7, s_.solutions_replaced).Bind(8, s_.solutions_kept).Run();
    t.Commit();
  } catch (...) {
    db_.Exec("DETACH DATABASE s");
    throw;
  }
  db_.Exec("DETACH DATABASE s");
  total_->jobs_added += s_.jobs_added;
  total_->attempts_added += s_.attempts_added;
  total_->attempts_present += s_.attempts_present;
  total_->runs_added += s_.runs_added;
  total_->solutions_added += s_.solutions_added;
  total_->solutions_replaced += s_.solutions_replaced;
  total_->solutions_kept += s_.solutions_kept;
  ++total_->shards;
}

}  // namespace

ShardBaseline ReadShardBaseline(const std::string& db_path) {
  ShardBaseline b;
  if (!std::filesystem::exists(db_path)) return b;
  const Database db(db_path, Database::Mode::kReadOnly);
  if (db.UserVersion() < 7) return b;
  Statement a = db.Prepare("SELECT uid FROM attempt WHERE uid IS NOT NULL");
  while (a.Step()) b.attempts.insert(a.Text(0));
  Statement r = db.Prepare("SELECT uid FROM run WHERE uid IS NOT NULL");
  while (r.Step()) b.runs.insert(r.Text(0));
  return b;
}

void WriteShardDelta(const std::string& db_path, const std::string& out_path, const ShardBaseline& baseline) {
  const std::string part = out_path + ".part";
  std::filesystem::remove(part);
  {
    const Database src(db_path, Database::Mode::kReadOnly);
    src.Prepare("VACUUM INTO ?").Bind(1, part).Run();
  }
  {
    Database d(part);
    {
      Transaction t(d);
      d.Exec("CREATE TEMP TABLE before_attempt (uid TEXT PRIMARY KEY); CREATE TEMP TABLE before_run (uid TEXT PRIMARY KEY)");
      for (const std::string& u : baseline.attempts)
        d.Prepare("INSERT INTO before_attempt VALUES (?)").Bind(1, u).Run();
      for (const std::string& u : baseline.runs) d.Prepare("INSERT INTO before_run VALUES (?)").Bind(1, u).Run();
      d.Exec("DELETE FROM attempt_point WHERE EXISTS (SELECT 1 FROM attempt a WHERE a.job_id = attempt_point.job_id"
             " AND a.attempt = attempt_point.attempt AND a.uid IN (SELECT uid FROM before_attempt))");
      d.Exec("DELETE FROM attempt WHERE uid IN (SELECT uid FROM before_attempt)");
      d.Exec("DELETE FROM run WHERE uid IN (SELECT uid FROM before_run)");
      d.Exec("DELETE FROM shard_merge");
      const std::vector<std::string> tables = SolutionTables(d);
      for (auto t2 = tables.rbegin(); t2 != tables.rend(); ++t2)
        d.Exec("DELETE FROM " + *t2 + " WHERE job_id NOT IN (SELECT job_id FROM attempt)");
      t.Commit();
    }
    d.Exec("VACUUM");
  }
  std::filesystem::rename(part, out_path);
}

DatabaseMerge::Summary MergeShards(const DatabaseMerge::Options& o, const std::string& out_path,
                                   const std::vector<std::string>& shard_paths) {
  // Every shard is checked before anything is written (the output included).
  // The output's folder holds its -wal, -shm and lock: where it cannot be
  // written, the output is the fault, whatever the shards hold.
  const bool out_exists = std::filesystem::exists(out_path);
  if (!FolderWritable(out_path) || (out_exists && access(out_path.c_str(), W_OK) != 0))
    throw std::runtime_error("the output " + out_path + " cannot be written: " +
                             (FolderWritable(out_path) ? "the file" : "its folder " + FolderOf(out_path)) +
                             " is not writable by this process (a read-only mount?). Merge into a database in a"
                             " writable folder");
  std::set<StudyKey> studies;
  if (out_exists) {
    const Database out(out_path, Database::Mode::kReadOnly);
    if (out.UserVersion() > 0) studies = Studies(out);
  }
  const std::string out_canonical = std::filesystem::weakly_canonical(out_path).string();
  std::vector<ShardAccess> how(shard_paths.size());
  for (size_t i = 0; i < shard_paths.size(); ++i) {
    const std::string& p = shard_paths[i];
    const std::set<StudyKey> theirs = ShardStudies(p, out_canonical, &how[i]);
    if (studies.empty()) studies = theirs;  // a new output takes the first shard's study
    CheckStudies(p, theirs, studies);
  }
  const WriterLock lock(out_path);
  ResultsWriter writer(out_path, o.busy_timeout_s);
  Database& db = writer.db();
  DatabaseMerge::Summary total;
  for (size_t i = 0; i < shard_paths.size(); ++i) {
    const std::string& p = shard_paths[i];
    if (!how[i].immutable) {
      ShardMerge(db, p, p, &total).Run();
      continue;
    }
    const ShardCopy copy(p, out_path);
    ShardMerge(db, p, copy.path(), &total).Run();
  }
  writer.Checkpoint();
  return total;
}

std::string DatabaseMerge::Summary::Report() const {
  std::ostringstream s;
  s << "Merged " << shards << " shard(s)\n"
    << "  cases added      " << jobs_added << "\n"
    << "  attempts added   " << attempts_added << " (" << attempts_present << " already here)\n"
    << "  runs added       " << runs_added << "\n"
    << "  solutions        " << solutions_added << " added, " << solutions_replaced
    << " replaced by a better one, " << solutions_kept << " kept (the shard's was not better)\n";
  return s.str();
}

}  // namespace cavopt
