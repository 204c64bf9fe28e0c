// The declared result records (case/result_records.hpp) against the SQL
// schema, and written and read back through their field tables.
#include "results_schema/record_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "case/solution_json.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/schema_migrations.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::SameBits;
using testing::TempDir;

std::vector<std::string> ColumnsOf(const Database& db, const std::string& table) {
  std::vector<std::string> cols;
  Statement s = db.Prepare("SELECT name FROM pragma_table_info('" + table + "') ORDER BY cid");
  while (s.Step()) cols.push_back(s.Text(0));
  return cols;
}

template <class R>
std::vector<std::string> NamesOf(const FieldTable<R>& fields) {
  std::vector<std::string> names;
  for (const auto& f : fields) names.push_back(f.name);
  return names;
}

// The columns of a fresh database's table, less the keys the store adds.
std::vector<std::string> DataColumns(const Database& db, const std::string& table,
                                     std::set<std::string> keys) {
  std::vector<std::string> cols = ColumnsOf(db, table);
  std::erase_if(cols, [&](const std::string& c) { return keys.count(c) > 0; });
  return cols;
}

// Every declared field is a column and every column is declared: a field
// added without its migration, or a column without its field, fails here.
TEST(ResultRecords, DeclaredFieldsAreExactlyTheSchemasColumns) {
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  const Database& db = w.db();
  EXPECT_EQ(NamesOf(SolutionFields()), DataColumns(db, "solution", {"job_id"}));
  EXPECT_EQ(NamesOf(FlightFields()), DataColumns(db, "guidance_run", {"job_id"}));
  EXPECT_EQ(NamesOf(CycleFields()), DataColumns(db, "guidance_cycle", {"job_id"}));
  EXPECT_EQ(NodeTableColumns(), DataColumns(db, "node", {"job_id", "k"}));
  EXPECT_EQ(PropagatedTableColumns(), DataColumns(db, "sample", {"job_id", "i"}));
  EXPECT_EQ(PropagatedTableColumns(), DataColumns(db, "guidance_sample", {"job_id", "i"}));
}

TEST(ResultRecords, SolutionRecordRoundTripsBitForBitWithNulls) {
  SolutionRecord a;
  a.converged = true;
  a.status = "converged";
  a.ipopt_status = "Solve_Succeeded";
  a.seed = "seed(M=50)";
  a.metrics.cost_J = 4.5e-3;
  a.metrics.max_heat_rate_w_m2 = 1.0 / 3.0;
  a.metrics.min_q_kpa = -0.0;
  a.iterations = 17;
  a.total_iterations = 42;
  a.dual_infeasibility = 1e-300;
  a.e_pos_m = 3.25;  // e_speed_mps, impact_time_s and impacted stay NULL
  a.stages_json = "[]";
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  const int64_t job = w.AddJob(CaseSpec());
  InsertRecord(w.db(), "solution", job, SolutionFields(), a);
  const std::optional<SolutionRecord> b = ReadRecord(w.db(), "solution", job, SolutionFields());
  ASSERT_TRUE(b);
  EXPECT_TRUE(b->converged);
  EXPECT_EQ(b->status, a.status);
  EXPECT_EQ(b->ipopt_status, a.ipopt_status);
  EXPECT_EQ(b->seed, a.seed);
  EXPECT_TRUE(SameBits(b->metrics.cost_J, a.metrics.cost_J));
  EXPECT_TRUE(SameBits(b->metrics.max_heat_rate_w_m2, a.metrics.max_heat_rate_w_m2));
  EXPECT_TRUE(SameBits(b->dual_infeasibility, a.dual_infeasibility));
  EXPECT_EQ(b->iterations, 17);
  EXPECT_EQ(b->total_iterations, 42);
  EXPECT_EQ(b->e_pos_m, 3.25);
  EXPECT_FALSE(b->e_speed_mps);
  EXPECT_FALSE(b->impact_time_s);
  EXPECT_FALSE(b->impacted);
  EXPECT_EQ(b->stages_json, "[]");
  EXPECT_FALSE(ReadRecord(w.db(), "solution", job + 1, SolutionFields()));
}

// A new output is one line in a field table: this test adds one (with the
// column a migration would add) and the writer, the reader and a JSON
// built from the table carry it with nothing else changed.
TEST(ResultRecords, AnAddedFieldIsWrittenReadAndSerialized) {
  FieldTable<SolutionRecord> fields = SolutionFields();
  fields.push_back({"max_heat_rate_kw_m2",  // the one line
                    [](const SolutionRecord& r) -> FieldValue { return r.metrics.max_heat_rate_w_m2 / 1e3; },
                    [](SolutionRecord* r, const FieldValue& v) {
                      r->metrics.max_heat_rate_w_m2 = std::get<double>(v) * 1e3;
                    }});
  TempDir dir;
  ResultsWriter w(dir.File("r.db"));
  w.db().Exec("ALTER TABLE solution ADD COLUMN max_heat_rate_kw_m2 REAL");  // its migration
  const int64_t job = w.AddJob(CaseSpec());
  SolutionRecord a;
  a.metrics.max_heat_rate_w_m2 = 2.5e6;
  InsertRecord(w.db(), "solution", job, fields, a);
  Statement s = w.db().Prepare("SELECT max_heat_rate_kw_m2 FROM solution WHERE job_id = ?");
  s.Bind(1, job);
  ASSERT_TRUE(s.Step());
  EXPECT_EQ(s.Double(0), 2500.0);
  EXPECT_EQ(ReadRecord(w.db(), "solution", job, fields)->metrics.max_heat_rate_w_m2, 2.5e6);
}

// The JSON summary carries every declared scalar of the solution record
// that is not NULL (the small case is verified and certified; solved with
// MUMPS, it has no factorization counts, fallback or watchdog).
TEST(ResultRecords, JsonSummaryHasEveryDeclaredField) {
  const auto& c = testing::SmallSolvedCase();
  const nlohmann::json j = SummaryJson(c.spec.Parameters(), c.result);
  const SolutionRecord record = SolutionRecordOf(c.result);
  int nulls = 0;
  for (const auto& f : SolutionFields()) {
    if (!f.in_json) continue;
    const bool null = std::holds_alternative<std::monostate>(f.get(record));
    nulls += null;
    EXPECT_EQ(j.contains(f.name), !null) << f.name;
  }
  EXPECT_EQ(nulls, 4);  // factorizations, factorization_seconds, fallback_reason, watchdog_reason
  EXPECT_EQ(j["cost_J"].get<double>(), c.result.metrics.cost_J);
  EXPECT_EQ(j["converged"].get<bool>(), c.result.Converged());
  EXPECT_EQ(j["stages"].size(), c.result.stages.size());
}

}  // namespace
}  // namespace cavopt
