// Databases written by earlier schema versions are kept as fixtures
// (fixtures/schema_vN.db, each made by the cavopt of that version: v1 with
// `cavopt solve --nodes 25 --verify --verify-step 0.05 --db ...`, v2 and v3
// with `cavopt run` of a one-case study of the same case); each must open,
// migrate to the latest version and keep its data.
#include <gtest/gtest.h>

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

  const auto jobs = r.SelectJobs({});
  ASSERT_EQ(jobs.size(), 1u);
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
  ASSERT_TRUE(r.NlpPoint(jobs[0]).has_value());

  // The views answer and a new job can be written next to the old one.
  Statement v = r.db().Prepare("SELECT count(*) FROM solution_summary");
  ASSERT_TRUE(v.Step());
  EXPECT_EQ(v.Int(0), 1);
  ResultsWriter w(path);
  CaseSpec other;
  std::string why;
  other.Set("k3", 1.0, &why);
  EXPECT_NE(w.AddJob(other), jobs[0]);
  EXPECT_EQ(w.AddJob(j.spec), jobs[0]);  // the old case keeps its identity
}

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
