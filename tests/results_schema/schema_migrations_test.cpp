// Databases written by earlier schema versions are kept as fixtures
// (fixtures/schema_vN.db, each made by the cavopt of that version: v1 with
// `cavopt solve --nodes 25 --verify --verify-step 0.05 --db ...`, v2 and v3
// with `cavopt run` of a one-case study of the same case); each must open,
// migrate to the latest version and keep its data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include <filesystem>

#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/schema_migrations.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::TempDir;

class OldSchema : public ::testing::TestWithParam<int> {};

TEST_P(OldSchema, OpensMigratesAndKeepsItsSolution) {
  const int version = GetParam();
  TempDir dir;
  const std::string path = dir.File("old.db");
  std::filesystem::copy_file(std::string(CAVOPT_FIXTURES) + "/schema_v" +
                                 std::to_string(version) + ".db",
                             path);
  {
    Database raw(path, Database::Mode::kReadOnly);
    ASSERT_EQ(raw.UserVersion(), version);
  }
  // A reader writes nothing: it refuses the old schema and names the command.
  try {
    const ResultsReader old(path);
    ADD_FAILURE() << "a reader opened schema version " << version;
  } catch (const SqliteError& e) {
    EXPECT_NE(std::string(e.what()).find("cavopt migrate --db"), std::string::npos) << e.what();
  }
  {
    Database raw(path, Database::Mode::kReadOnly);
    ASSERT_EQ(raw.UserVersion(), version);
  }
  { const ResultsWriter migrate(path); }  // a writer migrates, once
  const ResultsReader r(path);
  EXPECT_EQ(r.db().UserVersion(), LatestSchemaVersion());
  Statement ic = r.db().Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(ic.Step());
  EXPECT_EQ(ic.Text(0), "ok");

  // One verified optimization (schema_v5.db and _v6.db also have a seeded and an
  // adaptive one after it, fixtures/schema_v5.toml; schema_v18.db the three
  // evaluations of a design search; schema_v19.db a moved target and a
  // frontier's evaluations too).
  const auto jobs = r.SelectJobs({});
  ASSERT_EQ(jobs.size(), version >= 19 ? 10u : version >= 18 ? 6u : version >= 5 ? 3u : 1u);
  const JobRecord j = r.Job(jobs[0]);
  EXPECT_EQ(j.status, JobStatus::kDone);
  EXPECT_EQ(j.spec.Nodes(), 25);
  const auto s = r.Solution(jobs[0]);
  ASSERT_TRUE(s && s->converged);
  EXPECT_GT(s->metrics.cost_J, 0.0);
  EXPECT_TRUE(s->e_pos_m.has_value());
  // The stored trajectory still ends on the target (spec §3).
  const auto tr = r.Trajectory(jobs[0]);
  ASSERT_TRUE(tr);
  const CavParameters p = j.spec.Parameters();
  EXPECT_LT((tr->At(tr->FinalTime()).head<3>() - p.rf).norm(), 1.0);
  EXPECT_EQ(tr->FinalTime(), s->metrics.tf_s);
  // Schema v5: an older solution is the thesis's single segment, and seeds as one.
  EXPECT_EQ(j.spec.Text("mesh"), "fixed");
  EXPECT_EQ(s->segments, 1);
  EXPECT_FALSE(s->zero_mode);
  if (version < 5) {  // v5 estimates every mesh
    EXPECT_TRUE(std::isnan(s->mesh_max_error));
  }
  EXPECT_EQ(r.SolutionMesh(jobs[0]), Mesh::Single(24));
  EXPECT_EQ(r.Nodes(jobs[0]).rows.col(r.Nodes(jobs[0]).Column("segment")).maxCoeff(), 0.0);
  ASSERT_TRUE(r.NlpPoint(jobs[0]).has_value());

  // The views answer and a new job can be written next to the old one.
  Statement v = r.db().Prepare("SELECT count(*) FROM solution_summary");
  ASSERT_TRUE(v.Step());
  EXPECT_EQ(v.Int(0), int64_t(jobs.size()));
  v.Reset();
  ResultsWriter w(path);
  CaseSpec other;
  std::string why;
  other.Set("k3", 1.0, &why);
  EXPECT_NE(w.AddJob(other), jobs[0]);
  EXPECT_EQ(w.AddJob(j.spec), jobs[0]);  // the old case keeps its identity
}

// Every row of every table of `db`, as text ("table|col=value|..."), in a
// stable order; REAL values to 17 digits, so equal text means equal bits.
std::map<std::string, std::vector<std::string>> AllRows(const Database& db) {
  std::map<std::string, std::vector<std::string>> out;
  Statement t = db.Prepare("SELECT name FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
  std::vector<std::string> tables;
  while (t.Step()) tables.push_back(t.Text(0));
  for (const std::string& table : tables) {
    Statement s = db.Prepare("SELECT * FROM " + table);
    while (s.Step()) {
      std::string row;
      for (int c = 0; c < s.ColumnCount(); ++c) {
        row.append("|").append(s.ColumnName(c)).append("=");
        if (s.ColumnType(c) == SQLITE_FLOAT) {
          char b[40];
          std::snprintf(b, sizeof b, "%.17g", s.Double(c));
          row.append(b);
        } else if (s.ColumnType(c) == SQLITE_BLOB) {
          const std::vector<double> v = s.Blob(c);
          const std::string bytes(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
          row.append("blob").append(std::to_string(v.size())).append(":").append(
              std::to_string(std::hash<std::string>{}(bytes)));
        } else if (!s.IsNull(c)) {
          row.append(s.Text(c));
        } else {
          row.append("NULL");
        }
      }
      out[table].push_back(row);
    }
    std::sort(out[table].begin(), out[table].end());  // some tables have no rowid
  }
  return out;
}

// The columns (name, type, default, not-null, key) of each table and the
// names of the views and indexes: what a migrated and a fresh schema share.
std::map<std::string, std::string> SchemaShape(const Database& db) {
  std::map<std::string, std::string> shape;
  Statement t = db.Prepare("SELECT type, name FROM sqlite_schema WHERE name NOT LIKE 'sqlite_%'");
  while (t.Step()) {
    const std::string type = t.Text(0), name = t.Text(1);
    std::string cols;
    if (type == "table") {
      Statement c = db.Prepare("SELECT name, type, coalesce(dflt_value, ''), \"notnull\", pk FROM"
                               " pragma_table_info('" + name + "') ORDER BY cid");
      while (c.Step())
        for (int i = 0; i < 5; ++i) cols.append(c.Text(i)).append(i < 4 ? " " : "; ");
    }
    shape[std::string(type).append(" ").append(name)] = cols;
  }
  return shape;
}

// Migration keeps every value of the old tables, to the bit, and ends at the
// schema a fresh database has (tables, columns, types, defaults, views,
// indexes). Each schema_vN.db fixture, and schema_v3_guidance.db: a v3
// database written by the v3 program (75442ca~1) with an optimization and a
// guided flight, so that migration 004 carries guidance rows; and
// schema_v4_guidance.db, written by the v4 program (f755a84) from
// fixtures/schema_v4_guidance.toml: two optimizations (one seeded) and a
// flight with a re-solve budget, for migration 005. schema_v11.db to
// schema_v19.db also hold a flight (fixtures/schema_v11.toml to
// schema_v19.toml), for migrations 012 to 020; schema_v18.db a design
// search too, schema_v19.db a design search, a frontier and a case flying
// to a moved target (migration 020 rebuilds the search tables).
class MigratedFixture : public ::testing::TestWithParam<std::string> {};

// Which later features a fixture's program already had, from its name.
struct FixtureEra {
  bool v13, v14, v15, v16, v17, v18, v19;
  bool capped;      // its flight had an iteration cap on its re-solves (v12 on)
  bool v4_budget;   // the v4 fixture flew a 5 s re-solve budget
  explicit FixtureEra(const std::string& name)
      : v13(false), v14(false), v15(false), v16(false), v17(false), v18(false), v19(name == "schema_v19.db"),
        capped(false), v4_budget(name == "schema_v4_guidance.db") {
    v18 = name == "schema_v18.db" || v19;
    v17 = name == "schema_v17.db" || v18;
    v16 = name == "schema_v16.db" || v17;
    v15 = name == "schema_v15.db" || v16;
    v14 = name == "schema_v14.db" || v15;
    capped = name == "schema_v12.db" || name == "schema_v13.db" || v14;
    v13 = name == "schema_v13.db" || v14;
  }
};

// The one number a counting query returns.
int64_t Count(const Database& db, const char* sql) {
  Statement q = db.Prepare(sql);
  EXPECT_TRUE(q.Step()) << sql;
  return q.Int(0);
}

// Every old column=value pair is still in its row (new columns may follow;
// the key columns lead, so the sorted orders agree).
void ExpectEveryOldValueKept(const std::map<std::string, std::vector<std::string>>& before,
                             const std::map<std::string, std::vector<std::string>>& after) {
  for (const auto& [table, rows] : before) {
    ASSERT_TRUE(after.count(table)) << table << " was dropped";
    ASSERT_EQ(after.at(table).size(), rows.size()) << table;
    for (size_t i = 0; i < rows.size(); ++i) {
      const std::string& now = after.at(table)[i];
      size_t at = 0;
      while (at < rows[i].size()) {
        const size_t next = rows[i].find('|', at + 1);
        const std::string pair = rows[i].substr(at, next == std::string::npos ? std::string::npos : next - at);
        const std::string hay = std::string(now).append("|"), needle = std::string(pair).append("|");
        EXPECT_NE(hay.find(needle), std::string::npos) << table << " row " << i << ": " << pair;
        if (next == std::string::npos) break;
        at = next;
      }
    }
  }
}

// The columns migrations 012 to 019 added hold what the old flights flew.
void ExpectTheAddedColumnsSayWhatWasFlown(const Database& migrated, const FixtureEra& e) {
  // Migration 012: no job stored before it had an iteration cap on its
  // re-solves (schema_v12.db's and v13's flights were flown with the cap).
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM job WHERE resolve_max_iterations != 0 AND mode = 'guidance'"),
            e.capped ? 1 : 0);
  // Migration 013: no flight stored before it had a terminal gamma_f window.
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM job WHERE terminal_gamma_window_deg != 0 AND mode = 'guidance'"),
            e.v13 ? 1 : 0);
  // Migration 014: every flight stored before it kept the adaptive barrier
  // (one Ipopt call each: no monotone fallback, no q_min relief); v14's
  // flight ran the monotone barrier.
  EXPECT_EQ(Count(migrated,
                  "SELECT count(*) FROM job WHERE (resolve_mu_strategy != 'adaptive' OR resolve_mu_init != 1e-5"
                  " OR resolve_monotone_iterations != 0 OR resolve_fallback_iterations != 0"
                  " OR resolve_q_min_relief != 0) AND mode = 'guidance'"),
            e.v14 ? 1 : 0);
  // Migration 015: no flight stored before it kept its flown path constraints.
  EXPECT_EQ(Count(migrated,
                  "SELECT count(*) FROM guidance_run WHERE min_q_kpa IS NOT NULL OR max_q_kpa IS NOT NULL"
                  " OR max_accel_g IS NOT NULL OR max_heat_rate_w_m2 IS NOT NULL"
                  " OR heat_load_mj_m2 IS NOT NULL"),
            e.v15 ? 1 : 0);
  // (v16's flight went on in one fallback; no earlier fixture's did.)
  EXPECT_EQ(Count(migrated,
                  "SELECT count(*) FROM guidance_cycle WHERE q_min_relieved != 0 OR adaptive_fallback != 0"),
            e.v16 ? 1 : 0);
  // Migration 016: no flight stored before it had a terminal cadence or
  // speed window.
  EXPECT_EQ(Count(migrated,
                  "SELECT count(*) FROM job WHERE (terminal_cycle_s != 0 OR terminal_speed_window_mps != 0)"
                  " AND mode = 'guidance'"),
            e.v16 ? 1 : 0);
  // Migration 017: no flight stored before it planned with sensed scales
  // (v17's did, with a 10 s filter).
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM job WHERE aero_estimate_time_constant_s != 0 AND mode = 'guidance'"),
            e.v17 ? 1 : 0);
  EXPECT_EQ(Count(migrated, "SELECT count(*) > 0 FROM guidance_cycle WHERE drag_scale != 1 OR lift_scale != 1"),
            e.v17 ? 1 : 0);
  // Migration 018: every case before it went down the heat-load limit
  // path where a cold start failed at its limit; and no database but v18's
  // held a design search (of three evaluations).
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM job WHERE limit_path != 1"), 0);
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM design_search"), e.v19 ? 2 : e.v18 ? 1 : 0);
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM design_search_step"), e.v19 ? 6 : e.v18 ? 3 : 0);
  // Migration 019: every case before it entered at the spec's state and
  // flew to the spec's target (v19's moved one aside).
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM job WHERE entry_altitude_km != 37 OR entry_speed_mps != 7137.9"
                            " OR entry_gamma_deg != 0 OR entry_heading_deg != 90"
                            " OR target_downrange_km IS NOT NULL OR target_crossrange_km IS NOT NULL"),
            e.v19 ? 1 : 0);
  // Migration 020: the rebuilt search tables kept their rows and their
  // links (the frontier's bracket, the steps' jobs), and no adaptive sweep
  // or breakpoint existed before it.
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM design_frontier_point"), e.v19 ? 1 : 0);
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM design_search_path WHERE job_id IS NOT NULL AND label IS NULL"), 0);
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM design_search WHERE kind = 'adaptive'"), 0);
  EXPECT_EQ(Count(migrated, "SELECT count(*) FROM design_breakpoint"), 0);
  Statement fk = migrated.Prepare("PRAGMA foreign_key_check");
  EXPECT_FALSE(fk.Step()) << "a row of the rebuilt tables lost its parent";
}

// The reader takes the migrated flights back as this program's records.
void ExpectTheReaderTakesTheFlightsBack(const std::string& path, const FixtureEra& e) {
  const ResultsReader r(path);
  const GuidanceSimulation::Options now;
  const CavParameters spec = CavParameters::Nominal();
  for (const JobRecord& j : r.Jobs({})) {
    // Every case before schema v19 entered at the spec's state and flew to
    // the spec's target, to the bit.
    // (The v19 fixture moves one case's target: its ends are built in the
    // entry's frame, which rounds the entry velocity's zero to 4e-13.)
    const CavParameters p = j.spec.Parameters();
    if (!(e.v19 && j.spec.IsSet("target_downrange_km"))) {
      EXPECT_EQ(p.r0, spec.r0);
      EXPECT_EQ(p.v0, spec.v0);
      EXPECT_EQ(p.rf, spec.rf);
    }
    if (j.spec.Text("mode") != "guidance") continue;
    const std::optional<FlightRecord> f = r.Flight(j.job_id);
    ASSERT_TRUE(f) << j.job_id;
    EXPECT_TRUE(f->impacted);
    EXPECT_EQ(size_t(f->cycles), r.Cycles(j.job_id).size());
    // 004's default (one cycle) for a v3 flight; the v4 fixture flew a 5 s budget.
    EXPECT_EQ(j.spec.Real("guidance_solve_budget_s"), e.v4_budget ? 5.0 : 0.0);
    // Every flight before schema v12 was flown with no iteration cap.
    EXPECT_EQ(std::get<int64_t>(j.spec.Get("resolve_max_iterations")),
              e.capped ? now.resolve_max_iterations : 0);
    // ... every flight before schema v13 with the exact gamma_f ...
    EXPECT_EQ(j.spec.Real("terminal_gamma_window_deg"), e.v13 ? 0.1 : 0.0);
    // ... every flight before schema v14 with Ipopt's adaptive barrier ...
    EXPECT_EQ(j.spec.Text("resolve_mu_strategy"), e.v14 ? now.resolve_mu_strategy : "adaptive");
    EXPECT_EQ(j.spec.Real("resolve_mu_init"), e.v14 ? now.resolve_mu_init : 1e-5);
    EXPECT_EQ(std::get<int64_t>(j.spec.Get("resolve_monotone_iterations")),
              e.v14 ? now.resolve_monotone_iterations : 0);
    EXPECT_EQ(std::get<int64_t>(j.spec.Get("resolve_fallback_iterations")),
              e.v14 ? now.resolve_fallback_iterations : 0);
    EXPECT_EQ(j.spec.Real("resolve_q_min_relief"), e.v14 ? now.q_min_relief : 0.0);
    // ... every flight before schema v15 reads its flown path as unknown ...
    EXPECT_EQ(std::isnan(f->min_q_kpa), !e.v15);
    EXPECT_EQ(std::isnan(f->heat_load_mj_m2), !e.v15);
    // ... every flight before schema v16 re-solved every guidance cycle to
    // the end with the exact V_f ...
    EXPECT_EQ(j.spec.Real("terminal_cycle_s"), e.v16 ? now.terminal_cycle_s : 0.0);
    EXPECT_EQ(j.spec.Real("terminal_speed_window_mps"), e.v16 ? now.terminal_speed_window_mps : 0.0);
    // ... and every one before schema v17 planned with the nominal model.
    EXPECT_EQ(j.spec.Real("aero_estimate_time_constant_s"), e.v17 ? 10.0 : 0.0);
    for (const CycleRecord& c : r.Cycles(j.job_id)) {
      if (e.v17) continue;
      EXPECT_EQ(c.drag_scale, 1.0);
      EXPECT_EQ(c.lift_scale, 1.0);
    }
    EXPECT_EQ(r.SolutionMesh(j.job_id), Mesh::Single(j.spec.Nodes() - 1));
  }
}

TEST_P(MigratedFixture, KeepsEveryValueAndReachesTheFreshSchema) {
  TempDir dir;
  const std::string path = dir.File("old.db");
  std::filesystem::copy_file(std::string(CAVOPT_FIXTURES) + "/" + GetParam(), path);
  const auto before = AllRows(Database(path, Database::Mode::kReadOnly));
  ASSERT_FALSE(before.at("job").empty());
  const FixtureEra era(GetParam());
  if (GetParam().find("_guidance") != std::string::npos || GetParam() == "schema_v11.db" || era.capped) {
    for (const char* t : {"guidance_run", "guidance_cycle", "guidance_sample", "sample"})
      ASSERT_FALSE(before.at(t).empty()) << t;
  }
  { const ResultsWriter migrate(path); }
  const Database migrated(path, Database::Mode::kReadOnly);
  ExpectEveryOldValueKept(before, AllRows(migrated));
  { const ResultsWriter fresh(dir.File("fresh.db")); }
  EXPECT_EQ(SchemaShape(migrated), SchemaShape(Database(dir.File("fresh.db"), Database::Mode::kReadOnly)));
  ExpectTheAddedColumnsSayWhatWasFlown(migrated, era);
  ExpectTheReaderTakesTheFlightsBack(path, era);
}

std::vector<std::string> FixtureFiles() {
  std::vector<std::string> files;
  for (int i = 1; i < LatestSchemaVersion(); ++i) files.push_back("schema_v" + std::to_string(i) + ".db");
  files.push_back("schema_v3_guidance.db");
  files.push_back("schema_v4_guidance.db");
  return files;
}
INSTANTIATE_TEST_SUITE_P(Fixtures, MigratedFixture, ::testing::ValuesIn(FixtureFiles()),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.size() - 3);
                           return n;
                         });

// Every version before the latest has its fixture.
std::vector<int> OldVersions() {
  std::vector<int> v;
  for (int i = 1; i < LatestSchemaVersion(); ++i) v.push_back(i);
  return v;
}
INSTANTIATE_TEST_SUITE_P(Fixtures, OldSchema, ::testing::ValuesIn(OldVersions()));
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(OldSchema);

TEST(SchemaMigrations, NewDatabaseHasTheLatestVersionAndForeignKeys) {
  TempDir dir;
  ResultsWriter w(dir.File("new.db"));
  EXPECT_EQ(w.db().UserVersion(), LatestSchemaVersion());
  Statement fk = w.db().Prepare("PRAGMA foreign_keys");
  ASSERT_TRUE(fk.Step());
  EXPECT_EQ(fk.Int(0), 1);
  Statement jm = w.db().Prepare("PRAGMA journal_mode");
  ASSERT_TRUE(jm.Step());
  EXPECT_EQ(jm.Text(0), "wal");
  // Every case parameter is a column of `job`, in the table's order.
  Statement s = w.db().Prepare("SELECT name FROM pragma_table_info('job') ORDER BY cid");
  std::vector<std::string> cols;
  while (s.Step()) cols.push_back(s.Text(0));
  size_t at = 0;
  for (const ParamInfo& p : CaseParameterTable()) {
    const auto it = std::find(cols.begin() + long(at), cols.end(), std::string(p.name));
    ASSERT_NE(it, cols.end()) << p.name;
    at = size_t(it - cols.begin());
  }
  // Node columns are exactly the core's table.
  Statement n = w.db().Prepare("SELECT name FROM pragma_table_info('node') ORDER BY cid");
  std::vector<std::string> node_cols;
  while (n.Step()) node_cols.push_back(n.Text(0));
  std::vector<std::string> expected = {"job_id", "k"};
  for (const std::string& c : NodeTableColumns()) expected.push_back(c);
  EXPECT_EQ(node_cols, expected);
}

// Schema v9: a point written before it is an LGL point of layout 1 and
// seeds as one; a point of another transcription is refused by name, not
// read as this one's.
TEST(SchemaMigrations, StoredPointsNameTheirTranscription) {
  TempDir dir;
  const std::string path = dir.File("old.db");
  std::filesystem::copy_file(std::string(CAVOPT_FIXTURES) + "/schema_v8.db", path);
  { const ResultsWriter migrate(path); }
  int64_t job = 0;
  {
    const ResultsReader r(path);
    job = r.SelectJobs({})[0];
    Statement s = r.db().Prepare("SELECT scheme, layout FROM nlp_point WHERE job_id = ?");
    s.Bind(1, job);
    ASSERT_TRUE(s.Step());
    EXPECT_EQ(s.Text(0), "lgl");
    EXPECT_EQ(s.Int(1), 1);
    ASSERT_TRUE(r.NlpPoint(job).has_value());
    const auto attempts = r.Attempts(job);
    ASSERT_FALSE(attempts.empty());
    ASSERT_TRUE(r.AttemptPoint(job, attempts[0].attempt).has_value());
  }
  {
    ResultsWriter w(path);
    w.db().Exec("UPDATE nlp_point SET scheme = 'trapezoidal'");
    w.db().Exec("UPDATE attempt_point SET layout = 2");
  }
  const ResultsReader r(path);
  try {
    r.NlpPoint(job);
    ADD_FAILURE() << "a trapezoidal point was read as an LGL one";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a trapezoidal point of layout 1; this cavopt reads lgl"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(r.AttemptPoint(job, r.Attempts(job)[0].attempt), std::runtime_error);
}

TEST(SchemaMigrations, ForeignKeysRejectAnOrphanSolution) {
  TempDir dir;
  ResultsWriter w(dir.File("new.db"));
  const std::string row = " (job_id, converged, status, ipopt_status, seed, iterations,"
                          " total_iterations, stages_json) VALUES (%, 1, 'a', 'b', 'c', 1, 1, '[]')";
  const auto insert = [&](int64_t id) {
    std::string sql = "INSERT INTO solution" + row;
    sql.replace(sql.find('%'), 1, std::to_string(id));
    w.db().Exec(sql);
  };
  EXPECT_THROW(insert(999), SqliteError);
  EXPECT_NO_THROW(insert(w.AddJob(CaseSpec())));
}

}  // namespace
}  // namespace cavopt
