// The report's data document and page: what is read from a database (the
// swept parameters, one row per case, failures with their log's end, the
// series), how numbers are kept, and that nothing in the data can end the
// page's script elements early.
#include <gtest/gtest.h>

#include <fstream>

#include "../results_schema/store_test_support.hpp"
#include "report/html_report.hpp"
#include "report/log_excerpt.hpp"
#include "report/query_table.hpp"
#include "report/report_data.hpp"
#include "case/result_records.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"

namespace cavopt {
namespace {

using testing::TempDir;

void WriteLines(const std::string& path, int n) {
  std::ofstream f(path);
  for (int i = 1; i <= n; ++i) f << "line " << i << "\n";
}

TEST(LogExcerpt, KeepsTheLastLines) {
  TempDir dir;
  const std::string log = dir.File("a.log");
  WriteLines(log, 100);
  bool found = false;
  EXPECT_EQ(LogExcerpt(log, 3, &found), "line 98\nline 99\nline 100");
  EXPECT_TRUE(found);
  WriteLines(log, 2);
  EXPECT_EQ(LogExcerpt(log, 5, &found), "line 1\nline 2");
  // Read from the last 20 bytes only: the partial first line is dropped.
  WriteLines(log, 100);
  EXPECT_EQ(LogExcerpt(log, 50, &found, 20), "line 99\nline 100");
  EXPECT_EQ(LogExcerpt(dir.File("none.log"), 5, &found), "");
  EXPECT_FALSE(found);
}

TEST(QueryTable, KeepsTypesAndSignificantDigits) {
  EXPECT_EQ(RoundedNumber(0.0123456789, 4).get<double>(), 0.01235);
  EXPECT_TRUE(RoundedNumber(std::nan(""), 6).is_null());
  TempDir dir;
  Database db(dir.File("q.db"));
  db.Exec("CREATE TABLE t (i INTEGER, x REAL, s TEXT); INSERT INTO t VALUES (7, 3.14159265358979, 'a'),"
          " (NULL, 2.0, NULL)");
  const nlohmann::json t = QueryTable(db, "SELECT i, x, s FROM t ORDER BY rowid", {}, 5);
  EXPECT_EQ(t["columns"], nlohmann::json({"i", "x", "s"}));
  EXPECT_EQ(t["rows"][0], nlohmann::json({7, 3.1416, "a"}));
  EXPECT_TRUE(t["rows"][1][0].is_null());
  EXPECT_EQ(t["rows"][1][1].get<double>(), 2.0);
  const nlohmann::json s = QuerySeries(db, "SELECT x FROM t WHERE i = ?1", {7});
  EXPECT_EQ(s["x"], nlohmann::json({3.14159}));
}

TEST(HtmlPage, NothingInTheDataEndsAScriptEarly) {
  const nlohmann::json data = {{"label", "</script><script>alert(1)</script>"}};
  const std::string page = HtmlPage("a <b> & \"c\"", DataJson(data), "var x = '</script>';");
  // Our three script elements and no other: each "</script" is ours.
  size_t closes = 0;
  for (size_t at = page.find("</script"); at != std::string::npos; at = page.find("</script", at + 1)) {
    ++closes;
  }
  EXPECT_EQ(closes, 3u);
  EXPECT_NE(page.find("<title>a &lt;b&gt; &amp; &quot;c&quot;</title>"), std::string::npos);
  // The escaped data still reads back as the same JSON.
  const std::string json = DataJson(data);
  EXPECT_EQ(nlohmann::json::parse(json), data);
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
}

// "<!--" then "<script" inside a script element puts the HTML parser in
// its double-escaped state, where the element's own "</script>" no longer
// ends it: the page stayed at "Loading the report..." (issue 33, item 5).
TEST(HtmlPage, NoCommentOpenerOrScriptTagInTheData) {
  const nlohmann::json data = {{"description", "a <!--<script> b"}, {"x", "<!-- c"}};
  const std::string json = DataJson(data);
  EXPECT_EQ(json.find('<'), std::string::npos) << json;
  EXPECT_EQ(nlohmann::json::parse(json), data);
  const std::string page = HtmlPage("t", json, "");
  const size_t open = page.find("<script id=\"cavopt-data\"");
  ASSERT_NE(open, std::string::npos);
  const size_t body = page.find('>', open) + 1, close = page.find("</script>", body);
  const std::string element = page.substr(body, close - body);
  EXPECT_EQ(element.find("<!--"), std::string::npos);
  EXPECT_EQ(element.find("<script"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(element), data);
}

TEST(ReportData, OneRowPerCaseAndTheFailuresWithTheirLogs) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  const testing::SolvedCase& solved = testing::SmallSolvedCase();
  ASSERT_TRUE(solved.result.Converged());
  const double J = SolutionRecordOf(solved.result).metrics.cost_J;
  CaseSpec failed = solved.spec, pending = solved.spec;
  std::string why;
  ASSERT_TRUE(failed.Set("q_min_kpa", 20.0, &why)) << why;
  ASSERT_TRUE(pending.Set("q_min_kpa", 25.0, &why)) << why;
  std::filesystem::create_directories(dir.File("r.db.logs"));
  WriteLines(dir.File("r.db.logs/job-2-attempt-1.ipopt.log"), 100);
  WriteLines(dir.File("job-2-attempt-2.ipopt.log.secret"), 100);
  {
    ResultsWriter w(db);
    const int64_t study = w.AddStudy({"s", "a study", "s.toml", "[study]\nname = \"s\"\n"});
    const int64_t a = w.AddJob(solved.spec), b = w.AddJob(failed), c = w.AddJob(pending);
    w.LinkJob(study, b, 0);
    w.LinkJob(study, a, 1);
    w.LinkJob(study, c, 2);
    const int first = w.BeginAttempt(a, std::nullopt, "");
    w.RecordResult(a, solved.spec, solved.result, std::nullopt, first);
    const int attempt = w.BeginAttempt(b, std::nullopt, "r.db.logs/job-2-attempt-1.ipopt.log");
    w.EndAttempt(b, attempt, AttemptOutcome::kNotConverged, "not converged: max_iterations", 3, 0.1);
    w.RecordFailure(b, "not converged: max_iterations");
  }
  const ResultsReader reader(db);
  ReportDataOptions o;
  o.log_folder = dir.File("");
  o.max_log_lines = 4;
  ReportDataCounts counts;
  const nlohmann::json d = ReportData(reader, o, &counts);
  EXPECT_EQ(counts.studies, 1);
  EXPECT_EQ(counts.cases, 3);
  EXPECT_EQ(counts.trajectories, 1);
  EXPECT_EQ(counts.flights, 0);
  EXPECT_EQ(counts.failures, 1);
  const nlohmann::json& s = d["studies"][0];
  ASSERT_EQ(s["parameters"].size(), 1u);  // only q_min_kpa differs
  EXPECT_EQ(s["parameters"][0]["key"], "q_min_kpa");
  const nlohmann::json& cols = s["cases"]["columns"];
  const auto col = [&](const char* name) {
    return static_cast<size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  ASSERT_EQ(s["cases"]["rows"].size(), 3u);
  const nlohmann::json& rows = s["cases"]["rows"];
  // The study's order, not the jobs'.
  EXPECT_EQ(rows[0][col("job_id")], 2);
  EXPECT_EQ(rows[1][col("job_id")], 1);
  EXPECT_EQ(rows[2][col("job_status")], "pending");
  EXPECT_EQ(rows[0][col("q_min_kpa")].get<double>(), 20.0);
  EXPECT_NEAR(rows[1][col("cost_J")].get<double>(), J, 1e-6 * J);
  EXPECT_EQ(rows[1][col("start")], "cold");
  EXPECT_EQ(rows[1][col("optima_found")], 1);  // one converged attempt: one optimum
  EXPECT_TRUE(rows[0][col("cost_J")].is_null());
  // dJ/dq_min of the solution, per kPa, read from solution_sensitivity.
  ASSERT_LT(col("dJ/d q_min_kpa"), cols.size());
  const std::vector<SensitivityRecord> dj = reader.Sensitivities(1);
  const auto q = std::find_if(dj.begin(), dj.end(), [](const SensitivityRecord& r) {
    return r.parameter == "q_min_kpa";
  });
  ASSERT_NE(q, dj.end());
  EXPECT_NEAR(rows[1][col("dJ/d q_min_kpa")].get<double>(), q->dj_dp, 1e-6 * std::abs(q->dj_dp));
  EXPECT_TRUE(rows[0][col("dJ/d q_min_kpa")].is_null());
  // Margins: positive inside the limit (q_min 11.97 kPa is met).
  EXPECT_GT(rows[1][col("q_margin_kpa")].get<double>(), -1e-6);
  const nlohmann::json& f = s["failures"][0];
  EXPECT_EQ(f["job_id"], 2);
  EXPECT_EQ(f["failure_reason"], "not converged: max_iterations");
  EXPECT_TRUE(f["log"]["found"].get<bool>());
  EXPECT_EQ(f["log"]["tail"], "line 97\nline 98\nline 99\nline 100");
  // The series of the solved case, at its nodes, in SI-named columns.
  const nlohmann::json& t = d["trajectories"]["1"];
  EXPECT_EQ(t["t_s"].size(), 25u);
  EXPECT_NEAR(t["altitude_km"][0].get<double>(), 37.0, 1e-3);
  EXPECT_FALSE(d["trajectories"].contains("2"));

  std::filesystem::create_symlink("/etc/passwd", dir.File("r.db.logs/job-2-attempt-3.ipopt.log"));
  std::ofstream(dir.File("../job-2-attempt-1.ipopt.log")) << "outside\n";
  // A log path that leaves the database's folder, or names a file that is
  // not a log, is not read (issue 33, item 6).
  for (const std::string& crafted :
       {std::string("/etc/passwd"), std::string("../../../../etc/passwd"),
        std::string("job-2-attempt-2.ipopt.log.secret"), std::string("/etc/job-1-attempt-1.ipopt.log"),
        std::string("../job-2-attempt-1.ipopt.log"), std::string("r.db.logs/job-2-attempt-3.ipopt.log")}) {
    {
      Database wdb(db);
      wdb.Prepare("UPDATE attempt SET ipopt_log = ? WHERE job_id = 2").Bind(1, crafted).Run();
    }
    const nlohmann::json again = ReportData(ResultsReader(db), o, &counts);
    const nlohmann::json& log = again["studies"][0]["failures"][0]["log"];
    EXPECT_FALSE(log["found"].get<bool>()) << crafted;
    EXPECT_EQ(log["tail"], "") << crafted;
  }
  std::filesystem::remove(dir.File("../job-2-attempt-1.ipopt.log"));

  o.study = "nosuch";
  EXPECT_THROW(ReportData(reader, o, &counts), std::runtime_error);
}

}  // namespace
}  // namespace cavopt
