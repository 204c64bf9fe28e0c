#include "results_schema/csv_export.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "case/csv_format.hpp"
#include "results_schema/results_writer.hpp"
#include "results_schema/search_records.hpp"
#include "tests/results_schema/store_test_support.hpp"

namespace cavopt {
namespace {

using testing::SmallSolvedCase;
using testing::TempDir;

// A strict RFC 4180 reader: quoted fields, doubled quotes, LF line ends.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false, in_quotes = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (in_quotes) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
      else if (ch == '"') in_quotes = false;
      else field += ch;
    } else if (ch == '"' && field.empty() && !quoted) {
      in_quotes = quoted = true;
    } else if (ch == ',') {
      rows.back().push_back(field), field.clear(), quoted = false;
    } else if (ch == '\n') {
      rows.back().push_back(field), field.clear(), quoted = false;
      rows.emplace_back();
    } else {
      field += ch;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

int ColumnOf(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : int(it - header.begin());
}

class CsvExport : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto& c = SmallSolvedCase();
    ASSERT_TRUE(c.result.Converged());
    path_ = dir_.File("r.db");
    ResultsWriter w(path_);
    job_ = w.AddJob(c.spec);
    w.RecordResult(job_, c.spec, c.result);
    CaseSpec unsolved;
    std::string why;
    unsolved.Set("k1", 5.0, &why);
    w.AddJob(unsolved);  // pending: no rows in any export
  }
  std::string Export(ExportWhat what, double dt = 1.0) {
    ExportOptions o;
    o.what = what;
    o.dt_s = dt;
    std::ostringstream s;
    ExportCsv(ResultsReader(path_), o, s);
    return s.str();
  }
  TempDir dir_;
  std::string path_;
  int64_t job_ = 0;
};

TEST(CsvFormat, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(std::stod(ExactDouble(0.1)), 0.1);
}

TEST_F(CsvExport, NodesAreLongFormatWithCaseColumnsAndExactValues) {
  const auto rows = ParseCsv(Export(ExportWhat::kNodes));
  ASSERT_EQ(rows.size(), 26u);  // header + 25 nodes of the one solved job
  const auto& h = rows[0];
  const std::vector<std::string> lead = {"job_id", "label", "nodes", "k1", "k2", "k3",
                                         "q_min_kpa", "heat_load_max_mj_m2", "ld_max",
                                         "branch", "k", "t_s", "x_m"};
  ASSERT_GE(h.size(), lead.size());
  EXPECT_EQ(std::vector<std::string>(h.begin(), h.begin() + lead.size()), lead);
  for (const auto& r : rows) EXPECT_EQ(r.size(), h.size());
  const NodeTable stored = ResultsReader(path_).Nodes(job_);
  for (const char* col : {"altitude_km", "alpha_deg", "q_kpa", "heat_load_mj_m2"}) {
    const int c = ColumnOf(h, col);
    ASSERT_GE(c, 0) << col;
    EXPECT_EQ(std::stod(rows[4][c]), stored.rows(3, stored.Column(col))) << col;
  }
  EXPECT_EQ(rows[4][ColumnOf(h, "k")], "3");
  EXPECT_EQ(rows[1][ColumnOf(h, "heat_load_max_mj_m2")], "");  // no limit: NULL
}

TEST_F(CsvExport, SummaryIsOneRowPerSolvedCase) {
  const auto rows = ParseCsv(Export(ExportWhat::kSummary));
  ASSERT_EQ(rows.size(), 2u);
  const auto& h = rows[0];
  const auto s = ResultsReader(path_).Solution(job_);
  EXPECT_EQ(std::stod(rows[1][ColumnOf(h, "cost_J")]), s->metrics.cost_J);
  EXPECT_EQ(std::stod(rows[1][ColumnOf(h, "alpha_max_deg")]), s->metrics.alpha_max_deg);
  EXPECT_EQ(rows[1][ColumnOf(h, "converged")], "1");
}

TEST_F(CsvExport, SamplesAreUniformAndMatchTheNodesAtTheEnds) {
  const auto rows = ParseCsv(Export(ExportWhat::kSamples, 10.0));
  const auto& h = rows[0];
  const int t = ColumnOf(h, "t_s"), alt = ColumnOf(h, "altitude_km");
  ASSERT_GE(t, 0);
  const auto s = ResultsReader(path_).Solution(job_);
  const double tf = s->metrics.tf_s;
  const size_t expected = size_t(std::floor(tf / 10.0)) + 2;  // 0, 10, ..., and tf
  ASSERT_EQ(rows.size(), expected + 1);
  for (size_t i = 1; i + 1 < rows.size(); ++i)
    EXPECT_NEAR(std::stod(rows[i][t]), 10.0 * double(i - 1), 1e-9);
  EXPECT_EQ(std::stod(rows.back()[t]), tf);
  const NodeTable n = ResultsReader(path_).Nodes(job_);
  EXPECT_NEAR(std::stod(rows[1][alt]), n.rows(0, n.Column("altitude_km")), 1e-9);
  EXPECT_NEAR(std::stod(rows.back()[alt]), n.rows(24, n.Column("altitude_km")), 1e-6);
  const double q_end = n.rows(24, n.Column("heat_load_mj_m2"));
  EXPECT_NEAR(std::stod(rows.back()[ColumnOf(h, "heat_load_mj_m2")]), q_end, 1e-9 * q_end);
}

// The RK4 trajectory of the verification, exported row for row and value for
// value (17 digits read back are the same doubles) from the core's table of it.
TEST_F(CsvExport, PropagatedTrajectoryIsExportedValueForValue) {
  const auto rows = ParseCsv(Export(ExportWhat::kPropagated));
  const auto& c = SmallSolvedCase();
  ASSERT_TRUE(c.result.verification && c.result.verification->samples);
  const NodeTable want = MakePropagatedTable(c.spec.Parameters(), *c.result.verification->samples);
  ASSERT_EQ(rows.size(), size_t(want.rows.rows()) + 1);  // the header, then a row per sample
  EXPECT_EQ(ColumnOf(rows[0], "job_id"), 0);
  for (size_t col = 0; col < want.columns.size(); ++col) {
    const int at = ColumnOf(rows[0], want.columns[col]);
    ASSERT_GE(at, 0) << want.columns[col];
    for (Eigen::Index r = 0; r < want.rows.rows(); ++r)
      ASSERT_EQ(std::stod(rows[size_t(r) + 1][size_t(at)]), want.rows(r, Eigen::Index(col)))
          << want.columns[col] << " row " << r;
  }
  // The last sample is the impact, on the ground, at the verification's time.
  const size_t last = rows.size() - 1;
  EXPECT_NEAR(std::stod(rows[last][size_t(ColumnOf(rows[0], "altitude_km"))]), 0.0, 1e-6);
  EXPECT_EQ(std::stod(rows[last][size_t(ColumnOf(rows[0], "t_s"))]),
            c.result.verification->impact_time_s);
}

// The exported files load in Python's csv module and in gnuplot unedited.
// An adaptive sweep's breakpoints (schema v20): written, read back as
// written, and exported one row per bracket with J at both ends.
TEST_F(CsvExport, BreakpointsAreOneRowPerBracketWithJAtItsEnds) {
  SearchRecord r;
  {
    ResultsWriter w(path_);
    r.study_id = w.AddStudy({"curves", "a study", "curves.toml", "[study]\nname = \"curves\"\n"});
    w.LinkJob(r.study_id, job_, 0);
    r.name = "qmax";
    r.kind = "adaptive";
    r.definition = "adaptive sweep of J over heat_load_max_mj_m2";
    r.variables = {"heat_load_max_mj_m2"};
    r.state = "finished";
    r.result = "resolved";
    r.evaluations = r.solves = 1;
    SearchStepRecord p;
    p.step = p.evaluation = 1;
    p.job_id = job_;
    p.result = "solved";
    p.feasible = true;
    p.objective = 0.0045;
    p.variables = {2260.0};
    p.gradient = {-1e-9};
    r.steps = {p};
    BreakpointRecord a;
    a.parameter = "heat_load_max_mj_m2";
    a.kind = "active_set";
    a.lo = 2260.0;
    a.hi = 2262.5;
    a.width = 2.5;
    a.lo_job_id = a.hi_job_id = job_;
    a.resolved = true;
    a.bounds_removed = {"heat_load_max_mj_m2"};
    BreakpointRecord f = a;
    f.position = 1;
    f.kind = "feasibility";
    f.lo = 1000;
    f.hi = 1010;
    f.width = 10;
    f.resolved = false;
    f.bounds_removed.clear();
    f.solved_end = "hi";
    f.other_result = "infeasible";
    r.breakpoints = {a, f};
    WriteSearchRecord(w.db(), r);
  }
  const std::vector<SearchRecord> back = ReadSearchRecords(ResultsReader(path_).db());
  ASSERT_EQ(back.size(), 1u);
  ASSERT_EQ(back[0].breakpoints.size(), 2u);
  EXPECT_EQ(back[0].breakpoints[0].bounds_removed, std::vector<std::string>{"heat_load_max_mj_m2"});
  EXPECT_TRUE(back[0].breakpoints[0].bounds_added.empty());
  EXPECT_EQ(back[0].breakpoints[1].solved_end, "hi");
  EXPECT_EQ(back[0].breakpoints[1].other_result, "infeasible");
  EXPECT_FALSE(back[0].breakpoints[1].resolved);
  EXPECT_EQ(back[0].steps.at(0).gradient, std::vector<double>{-1e-9});

  const auto rows = ParseCsv(Export(ExportWhat::kBreakpoints));
  ASSERT_EQ(rows.size(), 3u);  // header + 2
  const auto& h = rows[0];
  for (const char* c : {"study", "sweep", "kind", "lo", "hi", "width", "resolved", "bounds_removed", "lo_cost_J"})
    EXPECT_GE(ColumnOf(h, c), 0) << c;
  EXPECT_EQ(rows[1][size_t(ColumnOf(h, "kind"))], "active_set");
  EXPECT_EQ(std::stod(rows[1][size_t(ColumnOf(h, "hi"))]), 2262.5);
  EXPECT_EQ(rows[2][size_t(ColumnOf(h, "kind"))], "feasibility");
  EXPECT_EQ(std::stod(rows[1][size_t(ColumnOf(h, "lo_cost_J"))]), SmallSolvedCase().result.metrics.cost_J);
}

TEST_F(CsvExport, LoadsInPythonAndGnuplot) {
  const std::string file = dir_.File("nodes.csv");
  std::ofstream(file) << Export(ExportWhat::kNodes);
  const NodeTable n = ResultsReader(path_).Nodes(job_);
  double max_alt = 0;
  for (Eigen::Index k = 0; k < n.rows.rows(); ++k)
    max_alt = std::max(max_alt, n.rows(k, n.Column("altitude_km")));
  if (std::system("command -v python3 > /dev/null") == 0) {
    const std::string py =
        "import csv,sys; r=list(csv.DictReader(open('" + file + "')));"
        " assert len(r)==25, len(r); m=max(float(x['altitude_km']) for x in r);"
        " sys.exit(0 if m==" + ExactDouble(max_alt) + " else 3)";
    EXPECT_EQ(std::system(("python3 -c \"" + py + "\"").c_str()), 0);
  }
  if (std::system("command -v gnuplot > /dev/null") == 0) {
    const std::string out = dir_.File("gp.txt");
    const std::string gp = "set datafile separator ','; stats '" + file +
                           "' using 'altitude_km' nooutput; print sprintf('%.9g', STATS_max)";
    ASSERT_EQ(std::system(("gnuplot -e \"" + gp + "\" 2> " + out).c_str()), 0);
    std::ifstream f(out);
    double got = 0;
    f >> got;
    EXPECT_NEAR(got, max_alt, 1e-6 * max_alt);
  } else {
    GTEST_SKIP() << "gnuplot not installed; python3 checked";
  }
}

}  // namespace
}  // namespace cavopt
