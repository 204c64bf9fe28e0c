// `cavopt merge` (issue 14): shards of one study into one database.
// Idempotence, conflicting duplicates (the better converged solution wins and
// every attempt is kept), a seed's attempt renumbered with it, and refusals
// (another schema version, another study) that write nothing.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "results_schema/database_merge.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/schema_migrations.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::Count;
using testing::SmallSolvedCase;
using testing::TempDir;

const StudyRecord kStudy{"merge", "merge test", "merge.toml", "[study]\nname = \"merge\"\n"};

CaseSpec Case(double q_min_kpa) {
  CaseSpec s = SmallSolvedCase().spec;
  std::string why;
  EXPECT_TRUE(s.Set("q_min_kpa", q_min_kpa, &why)) << why;
  return s;
}

// The small case's result with J scaled by `scale` and, for `shift` != 0,
// a solution of its own: node values, final time, NLP point and mesh
// estimates all moved by `shift` (relative), so each shard's rows differ.
CaseResult Variant(double scale, double shift) {
  CaseResult r = SmallSolvedCase().result;
  r.metrics.cost_J *= scale;
  if (shift == 0) return r;
  const LglTrajectory& t = *r.trajectory;
  r.trajectory = LglTrajectory(t.mesh(), t.FinalTime() * (1 + shift), t.values() * (1 + shift));
  r.summary.x *= 1 + shift;
  r.summary.lambda *= 1 + shift;
  for (double& e : r.mesh_errors) e *= 1 + shift;
  if (r.mesh_errors.empty()) r.mesh_errors.assign(r.mesh.NumSegments(), shift);
  return r;
}

// A shard that solved the cases `q_min` (one attempt each, J scaled by
// `scale`, the solution moved by `shift`), the second seeded by the first's attempt.
void WriteShard(const std::string& path, const std::vector<double>& q_min, double scale,
                const StudyRecord& study = kStudy, double shift = 0) {
  ResultsWriter w(path);
  const int64_t sid = w.AddStudy(study);
  std::optional<std::pair<int64_t, int>> seed;
  for (size_t i = 0; i < q_min.size(); ++i) {
    const CaseSpec spec = Case(q_min[i]);
    const int64_t job = w.AddJob(spec);
    w.LinkJob(sid, job, static_cast<int>(i));
    AttemptStart a;
    a.study_id = sid;
    a.round = 1;
    a.start = "planned";
    if (seed) {
      a.seed_job_id = seed->first;
      a.seed_attempt = seed->second;
    }
    const int n = w.BeginAttempt(job, a, "log");
    const CaseResult r = Variant(scale, shift);
    ASSERT_TRUE(w.RecordResult(job, spec, r, a.seed_job_id, n));
    seed = {job, n};
  }
  const int64_t run = w.BeginRun(sid, 1, std::pair{1, 2});
  w.EndRun(run, "finished", int(q_min.size()), 0);
  w.Checkpoint();
}

double CostOf(const std::string& db, double q_min) {
  const ResultsReader r(db);
  for (const JobRecord& j : r.Jobs({}))
    if (j.spec.Real("q_min_kpa") == q_min) return r.Solution(j.job_id)->metrics.cost_J;
  ADD_FAILURE() << "no case at q_min " << q_min;
  return 0;
}

TEST(DatabaseMerge, MergingAShardTwiceChangesNothing) {
  ASSERT_TRUE(SmallSolvedCase().result.Converged());
  TempDir dir;
  WriteShard(dir.File("a.db"), {12.0, 15.0}, 1.0);
  WriteShard(dir.File("b.db"), {18.0}, 1.0);
  const std::string out = dir.File("out.db");
  const DatabaseMerge::Summary first = MergeShards({}, out, {dir.File("a.db"), dir.File("b.db")});
  EXPECT_EQ(first.shards, 2);
  EXPECT_EQ(first.jobs_added, 3);
  EXPECT_EQ(first.attempts_added, 3);
  EXPECT_EQ(first.solutions_added, 3);
  EXPECT_EQ(first.runs_added, 2);
  Database before(out, Database::Mode::kReadOnly);
  const int64_t nodes = Count(before, "SELECT count(*) FROM node");
  EXPECT_GT(nodes, 0);
  const DatabaseMerge::Summary again = MergeShards({}, out, {dir.File("a.db"), dir.File("b.db")});
  EXPECT_EQ(again.jobs_added, 0);
  EXPECT_EQ(again.attempts_added, 0);
  EXPECT_EQ(again.attempts_present, 3);
  EXPECT_EQ(again.runs_added, 0);
  EXPECT_EQ(again.solutions_added + again.solutions_replaced, 0);
  Database d(out, Database::Mode::kReadOnly);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM job"), 3);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt"), 3);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt_point"), 3);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM node"), nodes);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM study"), 1);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM study_job"), 3);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM shard_merge"), 4);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM job WHERE status = 'done'"), 3);
  Statement ic = d.Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(ic.Step());
  EXPECT_EQ(ic.Text(0), "ok");
  // The seeded attempt names its seed's attempt under the merged numbering.
  EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt a JOIN attempt s ON s.job_id = a.seed_job_id"
                     " AND s.attempt = a.seed_attempt"),
            1);
  // A merged database reads and serves a seed as a local one does.
  const ResultsReader r(out);
  for (const JobRecord& j : r.Jobs({})) {
    ASSERT_TRUE(r.Solution(j.job_id) && r.Solution(j.job_id)->converged);
    EXPECT_TRUE(r.AttemptPoint(j.job_id, 1).has_value());
  }
}

// A shard's imported start (schema v11) arrives with the solution it
// started from, once however often it is merged.
TEST(DatabaseMerge, AnImportedStartArrivesWithItsImportedSolution) {
  TempDir dir;
  WriteShard(dir.File("src.db"), {12.0}, 1.0);
  std::optional<ImportedPoint> p = ResultsReader(dir.File("src.db")).SolutionAsImport(1);
  ASSERT_TRUE(p);
  p->problem_hash = p->spec.ProblemHash();
  {
    ResultsWriter w(dir.File("a.db"));
    const int64_t sid = w.AddStudy(kStudy);
    const CaseSpec spec = Case(12.0);
    const int64_t job = w.AddJob(spec);
    w.LinkJob(sid, job, 0);
    w.Import(*p);
    w.Import(*p);  // once
    AttemptStart a;
    a.study_id = sid;
    a.round = 1;
    a.start = "imported";
    a.seed_import = p->uid;
    const int n = w.BeginAttempt(job, a, "log");
    ASSERT_TRUE(w.RecordResult(job, spec, Variant(1.0, 0), std::nullopt, n));
    w.EndRun(w.BeginRun(sid, 1, std::pair{1, 2}), "finished", 1, 0);
    w.Checkpoint();
  }
  const std::string out = dir.File("out.db");
  MergeShards({}, out, {dir.File("a.db")});
  MergeShards({}, out, {dir.File("a.db")});
  Database d(out, Database::Mode::kReadOnly);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM imported_point"), 1);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt a JOIN imported_point i ON i.uid = a.seed_import"
                     " WHERE a.start = 'imported'"),
            1);
  const std::optional<ImportedPoint> merged = ResultsReader(out).Imported(p->uid);
  ASSERT_TRUE(merged);
  EXPECT_EQ(merged->point.x, p->point.x);
  EXPECT_EQ(merged->mesh, p->mesh);
  EXPECT_EQ(merged->source_file, p->source_file);
  EXPECT_EQ(merged->cost_J, p->cost_J);
}

TEST(DatabaseMerge, ConflictingDuplicatesKeepTheBetterSolutionAndEveryAttempt) {
  TempDir dir;
  WriteShard(dir.File("worse.db"), {12.0, 15.0}, 1.10);
  WriteShard(dir.File("better.db"), {15.0}, 0.90);
  WriteShard(dir.File("same.db"), {12.0}, 1.10);
  const std::string out = dir.File("out.db");
  MergeShards({}, out, {dir.File("worse.db")});
  const double J = SmallSolvedCase().result.metrics.cost_J;
  EXPECT_DOUBLE_EQ(CostOf(out, 15.0), 1.10 * J);
  const DatabaseMerge::Summary s = MergeShards({}, out, {dir.File("better.db"), dir.File("same.db")});
  EXPECT_EQ(s.solutions_replaced, 1);  // q_min 15: 0.9 J beats 1.1 J
  EXPECT_EQ(s.solutions_kept, 1);      // q_min 12: a tie keeps the one there
  EXPECT_EQ(s.attempts_added, 2);
  EXPECT_DOUBLE_EQ(CostOf(out, 15.0), 0.90 * J);
  EXPECT_DOUBLE_EQ(CostOf(out, 12.0), 1.10 * J);
  // The worse shard merged last changes nothing but its attempts (none new).
  MergeShards({}, out, {dir.File("worse.db")});
  EXPECT_DOUBLE_EQ(CostOf(out, 15.0), 0.90 * J);
  Database d(out, Database::Mode::kReadOnly);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt"), 4);
  // Both attempts of each case are numbered 1 and 2, and the job counts them.
  EXPECT_EQ(Count(d, "SELECT count(DISTINCT job_id || ':' || attempt) FROM attempt"), 4);
  EXPECT_EQ(Count(d, "SELECT sum(attempts) FROM job"), 4);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM case_optima WHERE converged_attempts = 2"), 2);
  // The stored solution is the one of the better attempt (its nodes too).
  const ResultsReader r(out);
  for (const JobRecord& j : r.Jobs({})) {
    const auto sol = r.Solution(j.job_id);
    ASSERT_TRUE(sol);
    Statement best = r.db().Prepare("SELECT min(cost_J) FROM attempt WHERE job_id = ? AND converged = 1");
    best.Bind(1, j.job_id);
    ASSERT_TRUE(best.Step());
    EXPECT_DOUBLE_EQ(sol->metrics.cost_J, best.Double(0));
    EXPECT_EQ(r.Nodes(j.job_id).rows.rows(), SmallSolvedCase().spec.Nodes());
  }
}

// Columns of `table` but job_id (a case's id differs between databases).
std::string ColumnsButJob(const Database& d, const std::string& table) {
  std::string cols;
  Statement s = d.Prepare("SELECT name FROM pragma_table_info('" + table + "') WHERE name != 'job_id' ORDER BY cid");
  while (s.Step()) cols += (cols.empty() ? "\"" : ", \"") + s.Text(0) + "\"";
  return cols;
}

// Rows of main.<table> and <schema>.<table> without an equal row on the
// other side (job_id aside): 0 when the two hold the same rows.
int64_t Unmatched(const Database& d, const std::string& table, const std::string& schema) {
  const std::string c = ColumnsButJob(d, table), a = "main." + table, b = schema + "." + table;
  return Count(d, "SELECT (SELECT count(*) FROM (SELECT " + c + " FROM " + a + " EXCEPT SELECT " + c + " FROM " +
                      b + ")) + (SELECT count(*) FROM (SELECT " + c + " FROM " + b + " EXCEPT SELECT " + c +
                      " FROM " + a + "))");
}

// Two shards solved one case to different optima (J, node values, final
// time, NLP point, mesh estimates): whichever is merged first, the merged
// database holds the better one's solution rows, all of them and nothing
// of the other's, and both attempts with their own points. The shards of
// the other merge tests hold one trajectory, so a merge mixing the two
// shards' rows passed them (issue 33's test gaps).
TEST(DatabaseMerge, TheBetterShardsOwnSolutionRowsSurviveUnmixed) {
  TempDir dir;
  const std::string worse = dir.File("worse.db"), better = dir.File("better.db");
  WriteShard(worse, {15.0}, 1.10, kStudy, +0.01);
  WriteShard(better, {15.0}, 0.90, kStudy, -0.01);
  const std::vector<std::string> differing = {"solution", "node", "nlp_point", "mesh_segment"};
  const std::vector<std::string> same = {"mesh_pass", "sample", "solution_sensitivity"};
  for (const auto& order : {std::vector{worse, better}, std::vector{better, worse}}) {
    SCOPED_TRACE("merged first: " + order.front());
    const std::string out = dir.File("out-" + std::filesystem::path(order.front()).stem().string() + ".db");
    MergeShards({}, out, {order[0]});
    MergeShards({}, out, {order[1]});
    Database d(out, Database::Mode::kReadOnly);
    d.Prepare("ATTACH DATABASE ? AS b").Bind(1, better).Run();
    d.Prepare("ATTACH DATABASE ? AS w").Bind(1, worse).Run();
    for (const std::string& t : differing) {
      SCOPED_TRACE(t);
      EXPECT_GT(Count(d, "SELECT count(*) FROM main." + t), 0);
      EXPECT_EQ(Unmatched(d, t, "b"), 0);
      EXPECT_GT(Unmatched(d, t, "w"), 0);  // the shards' rows do differ
    }
    for (const std::string& t : same) EXPECT_EQ(Unmatched(d, t, "b"), 0) << t;
    EXPECT_EQ(Count(d, "SELECT count(*) FROM node"), SmallSolvedCase().spec.Nodes());
    EXPECT_DOUBLE_EQ(CostOf(out, 15.0), 0.90 * SmallSolvedCase().result.metrics.cost_J);
    // Each shard's attempt is here with its own J, verdict and point.
    EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt"), 2);
    for (const std::string shard : {"b", "w"})
      EXPECT_EQ(Count(d, "SELECT count(*) FROM attempt a JOIN " + shard + ".attempt x ON x.uid = a.uid"
                         " AND x.cost_J = a.cost_J AND x.converged = a.converged"
                         " JOIN attempt_point p ON p.job_id = a.job_id AND p.attempt = a.attempt"
                         " JOIN " + shard + ".attempt_point xp ON xp.job_id = x.job_id AND xp.attempt = x.attempt"
                         " WHERE p.x = xp.x AND p.lambda = xp.lambda"),
                1)
          << shard;
  }
}

// Unmounts on the way out, whatever the assertions did.
struct Unmount {
  std::string path;
  ~Unmount() { umount2(path.c_str(), MNT_DETACH); }
};

// A WAL-mode shard in a folder this process cannot write (a read-only bind
// mount: root writes any file), where SQLite cannot create the shard's -shm
// (issue 33, item 10: merge said the shard was bad). A shard with nothing
// in a -wal merges whole; one with transactions in its -wal, which cannot
// be read without the -shm, is refused naming the folder, not the shard's
// contents; an output there is refused as the output. Skipped where this
// process may not mount.
TEST(DatabaseMerge, AShardInAnUnwritableFolderMergesOrTheFolderIsNamed) {
  TempDir dir;
  const std::string src = dir.File("src"), ro = dir.File("ro"), out_dir = dir.File("out");
  for (const std::string& d : {src, ro, out_dir}) std::filesystem::create_directories(d);
  WriteShard(src + "/clean.db", {12.0, 15.0}, 1.0);  // closed: checkpointed, no -wal or -shm
  ASSERT_FALSE(std::filesystem::exists(src + "/clean.db-wal"));
  // A run killed before its checkpoint: the database and its -wal as they
  // were (copied while a writer holds them), no -shm.
  WriteShard(src + "/live.db", {18.0}, 1.0);
  {
    Database w(src + "/live.db");
    w.Exec("PRAGMA wal_autocheckpoint = 0");
    w.Exec("UPDATE job SET label = 'only in the wal'");
    std::filesystem::copy_file(src + "/live.db", src + "/killed.db");
    std::filesystem::copy_file(src + "/live.db-wal", src + "/killed.db-wal");
  }
  ASSERT_GT(std::filesystem::file_size(src + "/killed.db-wal"), 0u);
  ASSERT_FALSE(std::filesystem::exists(src + "/killed.db-shm"));
  MergeShards({}, src + "/merged.db", {src + "/clean.db"});  // an output to find there
  if (mount(src.c_str(), ro.c_str(), nullptr, MS_BIND, nullptr) != 0)
    GTEST_SKIP() << "cannot bind-mount here (needs root): " << std::strerror(errno);
  const Unmount unmount{ro};
  ASSERT_EQ(mount(nullptr, ro.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr), 0)
      << std::strerror(errno);

  const std::string out = out_dir + "/out.db";
  try {
    const DatabaseMerge::Summary s = MergeShards({}, out, {ro + "/clean.db"});
    EXPECT_EQ(s.jobs_added, 2);
    EXPECT_EQ(s.solutions_added, 2);
    Database d(out, Database::Mode::kReadOnly);
    EXPECT_EQ(Count(d, "SELECT count(*) FROM node"), 2 * SmallSolvedCase().spec.Nodes());
  } catch (const std::exception& e) {
    ADD_FAILURE() << "the shard with nothing in a -wal was not merged: " << e.what();
    MergeShards({}, out, {src + "/clean.db"});  // the output the rest expects
  }
  // Nothing but the output is left beside it (no copy of the shard).
  for (const auto& e : std::filesystem::directory_iterator(out_dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "out.db" || name == "out.db-wal" || name == "out.db-shm" || name == "out.db.lock") << name;
  }

  auto refused = [&](const std::string& to, const std::string& shard, const std::vector<std::string>& words) {
    const auto size = std::filesystem::exists(to) ? std::filesystem::file_size(to) : 0;
    try {
      MergeShards({}, to, {shard});
      ADD_FAILURE() << "merged " << shard << " into " << to;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      for (const std::string& w : words) EXPECT_NE(what.find(w), std::string::npos) << w << " in: " << what;
      EXPECT_EQ(what.find("has unable"), std::string::npos) << what;  // not "the shard has ..."
      EXPECT_EQ(what.find("integrity"), std::string::npos) << what;
    }
    if (std::filesystem::exists(to)) {
      EXPECT_EQ(std::filesystem::file_size(to), size);
    }
  };
  // Its transactions are in the -wal: not read as if it had none (immutable
  // would), but refused with the folder and what to do.
  refused(out, ro + "/killed.db", {ro, "not writable", "-wal", "copy"});
  EXPECT_EQ(Count(Database(out, Database::Mode::kReadOnly), "SELECT count(*) FROM job"), 2);
  // The output in that folder: the output is named, not the shard.
  refused(ro + "/merged.db", src + "/clean.db", {"output", ro + "/merged.db", "not writable"});
  refused(ro + "/new.db", src + "/clean.db", {"output", ro + "/new.db", "not writable"});
}

TEST(DatabaseMerge, RefusesAnotherSchemaVersionAnotherStudyAndWritesNothing) {
  TempDir dir;
  WriteShard(dir.File("a.db"), {12.0}, 1.0);
  const std::string out = dir.File("out.db");
  MergeShards({}, out, {dir.File("a.db")});
  const auto size = std::filesystem::file_size(out);
  auto refused = [&](const std::vector<std::string>& shards, const std::string& words) {
    try {
      MergeShards({}, out, shards);
      ADD_FAILURE() << "merged: " << shards.back();
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(shards.back()), std::string::npos) << e.what();
    }
  };
  // An older schema (the v6 fixture), named with the command that brings it forward.
  std::filesystem::copy_file(std::string(CAVOPT_FIXTURES) + "/schema_v6.db", dir.File("v6.db"));
  WriteShard(dir.File("b.db"), {15.0}, 1.0);
  refused({dir.File("b.db"), dir.File("v6.db")}, "schema version 6");
  refused({dir.File("v6.db")}, "cavopt migrate --db");
  // Another study (another file text, same name).
  StudyRecord other = kStudy;
  other.file_text += "# changed\n";
  WriteShard(dir.File("other.db"), {18.0}, 1.0, other);
  refused({dir.File("b.db"), dir.File("other.db")}, "Only shards of one study are merged");
  refused({out}, "is the output database itself");
  refused({dir.File("missing.db")}, "no such file");
  // A shard with bad pages is refused, whichever pages the merge would read.
  WriteShard(dir.File("bad.db"), {13.0, 14.0, 16.0}, 1.0);
  {
    const auto bytes = std::filesystem::file_size(dir.File("bad.db"));
    const int64_t page = Count(Database(dir.File("bad.db"), Database::Mode::kReadOnly), "PRAGMA page_size");
    ASSERT_GT(static_cast<int64_t>(bytes) / page, 6);
    std::fstream f(dir.File("bad.db"), std::ios::in | std::ios::out | std::ios::binary);
    const std::string junk(page, '\x5a');
    f.seekp(static_cast<std::streamoff>(bytes - 2 * page));  // the page before the last
    f.write(junk.data(), page);
  }
  refused({dir.File("bad.db")}, "integrity check");
  // Nothing of b.db (checked first, and fine) was merged either.
  Database d(out, Database::Mode::kReadOnly);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM job"), 1);
  EXPECT_EQ(Count(d, "SELECT count(*) FROM shard_merge"), 1);
  EXPECT_EQ(std::filesystem::file_size(out), size);
}

}  // namespace
}  // namespace cavopt
