#include "results_schema/csv_export.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "case/case_spec.hpp"
#include "case/csv_format.hpp"

namespace cavopt {

namespace {

// The columns every long-format row starts with: the job, then the case
// parameters the case table marks `in_csv`, in its order.
const std::vector<std::string>& CaseColumnNames() {
  static const std::vector<std::string> names = [] {  // constant data
    std::vector<std::string> n = {"job_id", "label"};
    for (const ParamInfo& p : CaseParameterTable())
      if (p.in_csv) n.emplace_back(p.name);
    return n;
  }();
  return names;
}
const std::string& CaseColumns() {  // "j.job_id, j.label, j.nodes, ..."
  static const std::string sql = [] {
    std::string s;
    for (const std::string& n : CaseColumnNames()) s.append(s.empty() ? "j." : ", j.").append(n);
    return s;
  }();
  return sql;
}

std::string Field(const Statement& s, int c) {
  switch (s.ColumnType(c)) {
    case SQLITE_NULL: return "";
    case SQLITE_INTEGER: return std::to_string(s.Int(c));
    case SQLITE_FLOAT: return ExactDouble(s.Double(c));
    default: return CsvField(s.Text(c));
  }
}

void WriteHeader(std::ostream& out, const std::vector<std::string>& names) {
  for (size_t i = 0; i < names.size(); ++i) out << (i ? "," : "") << CsvField(names[i]);
  out << "\n";
}

std::string IdList(const std::vector<int64_t>& ids) {
  std::string s;
  for (size_t i = 0; i < ids.size(); ++i) s.append(i ? ", " : "").append(std::to_string(ids[i]));
  return s;
}

// Streams a query's rows; the header comes from the query's column names.
long WriteQuery(Database& db, const std::string& sql, std::ostream& out) {
  Statement s = db.Prepare(sql);
  std::vector<std::string> names;
  for (int c = 0; c < s.ColumnCount(); ++c) names.push_back(s.ColumnName(c));
  WriteHeader(out, names);
  long rows = 0;
  while (s.Step()) {
    for (int c = 0; c < s.ColumnCount(); ++c) out << (c ? "," : "") << Field(s, c);
    out << "\n";
    ++rows;
  }
  return rows;
}

// The case columns of one job, formatted once per job.
std::string CasePrefix(Database& db, int64_t job_id) {
  Statement s = db.Prepare("SELECT " + CaseColumns() + " FROM job j WHERE job_id = ?");
  s.Bind(1, job_id);
  s.Step();
  std::string p;
  for (int c = 0; c < s.ColumnCount(); ++c) p.append(c ? "," : "").append(Field(s, c));
  return p;
}

long WriteSamples(const ResultsReader& reader, const std::vector<int64_t>& ids, double dt,
                  std::ostream& out) {
  // The rows this would write, before writing any: a tiny step must be an
  // error naming the count, not an allocation failure.
  double rows_needed = 0;
  for (int64_t id : ids)
    if (const auto s = reader.Solution(id); s && std::isfinite(s->metrics.tf_s))
      rows_needed += std::floor(s->metrics.tf_s / dt) + 2;
  if (rows_needed > double(kMaxSampleRows)) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "--dt %g s would write %.0f rows for %zu case(s); at most %ld: use a larger --dt",
                  dt, rows_needed, ids.size(), kMaxSampleRows);
    throw std::runtime_error(b);
  }
  bool header = false;
  long rows = 0;
  for (int64_t id : ids) {
    const std::optional<LglTrajectory> tr = reader.Trajectory(id);
    if (!tr) continue;
    const CavParameters params = reader.Job(id).spec.Parameters();
    const NodeTable t = MakeSampleTable(params, *tr, UniformTimes(tr->FinalTime(), dt));
    if (!header) {
      std::vector<std::string> names = CaseColumnNames();
      names.push_back("i");
      names.insert(names.end(), t.columns.begin(), t.columns.end());
      WriteHeader(out, names);
      header = true;
    }
    const std::string prefix = CasePrefix(reader.db(), id);
    for (Eigen::Index r = 0; r < t.rows.rows(); ++r) {
      out << prefix << "," << r;
      for (Eigen::Index c = 0; c < t.rows.cols(); ++c) out << "," << ExactDouble(t.rows(r, c));
      out << "\n";
      ++rows;
    }
  }
  if (!header) {  // no job matched: still a well-formed file with its header
    std::vector<std::string> names = CaseColumnNames();
    names.push_back("i");
    for (const std::string& c : NodeTableColumns()) names.push_back(c);
    WriteHeader(out, names);
  }
  return rows;
}

// "a.c1, a.c2, ..." for every column of `table` but job_id, in schema order.
std::string ColumnsOf(Database& db, const std::string& table, const std::string& alias) {
  Statement s = db.Prepare("SELECT name FROM pragma_table_info('" + table + "') ORDER BY cid");
  std::string cols;
  while (s.Step())
    if (s.Text(0) != "job_id") cols += ", " + alias + "." + s.Text(0);
  return cols;
}

// Rows of a per-job table (nodes, samples, cycles) in long format: the case
// columns, for guided flights their dispersion, then the table's own columns.
std::string LongTableSql(Database& db, const std::string& table, const std::string& order,
                         bool guided, const std::string& in) {
  std::string sql = "SELECT " + CaseColumns();
  if (guided) sql += ", g.mass_offset, g.ld_offset, g.density_offset, g.speed_window_mps";
  sql += ColumnsOf(db, table, "t") + " FROM " + table + " t";
  if (guided) sql += " JOIN guidance_run g USING (job_id)";
  return sql + " JOIN job j USING (job_id) WHERE job_id IN " + in + " ORDER BY j.job_id, t." + order;
}

}  // namespace

bool ExportOptions::IsValid(std::string* why) const {
  if (!(dt_s > 0.0 && dt_s <= 1e5)) {
    if (why) *why = "dt_s: must lie in (0, 1e5] seconds";
    return false;
  }
  return true;
}

namespace {

// A text as an SQL literal.
std::string SqlQuote(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// The design searches' steps or frontier points of the selected studies'
// searches and jobs; a point's first two variables and first constraint
// unpacked for plotting (x0, x1, c0), the JSON arrays beside them.
long WriteSearches(Database& db, const ExportOptions& o, const std::string& in, std::ostream& out) {
  if (db.UserVersion() < 18) return WriteQuery(db, "SELECT NULL AS no_design_searches WHERE 0", out);
  const std::string study = o.selector.study.empty() ? "" : " AND st.name = " + SqlQuote(o.selector.study);
  if (o.what == ExportWhat::kFootprint) {
    if (db.UserVersion() < 19) return WriteQuery(db, "SELECT NULL AS no_footprints WHERE 0", out);
    return WriteQuery(db,
                      "SELECT b.* FROM footprint_boundary b WHERE 1" +
                          (o.selector.study.empty() ? "" : " AND b.study = " + SqlQuote(o.selector.study)) +
                          " ORDER BY b.study, b.footprint, b.polygon_order",
                      out);
  }
  if (o.what == ExportWhat::kBreakpoints) {
    if (db.UserVersion() < 20) return WriteQuery(db, "SELECT NULL AS no_adaptive_sweeps WHERE 0", out);
    return WriteQuery(db,
                      "SELECT b.* FROM adaptive_breakpoint b WHERE 1" +
                          (o.selector.study.empty() ? "" : " AND b.study = " + SqlQuote(o.selector.study)) +
                          " ORDER BY b.study, b.sweep, b.position",
                      out);
  }
  if (o.what == ExportWhat::kFrontier)
    return WriteQuery(db,
                      "SELECT st.name AS study, f.name AS search, f.position, f.swept_parameter, f.swept_value,"
                      " f.searched_parameter, f.state, f.feasible_value, f.feasible_job_id, f.other_value,"
                      " f.other_job_id, f.other_result, f.width, f.evaluations FROM design_frontier_point f"
                      " JOIN study st USING (study_id) WHERE 1" + study + " ORDER BY study, search, position",
                      out);
  return WriteQuery(db,
                    "SELECT p.study, p.search, p.kind, p.step, p.evaluation, p.frontier_position, p.job_id,"
                    " p.label, p.result, p.feasible, p.objective, json_extract(p.variables, '$[0]') AS x0,"
                    " json_extract(p.variables, '$[1]') AS x1, json_extract(p.constraint_values, '$[0]') AS c0,"
                    " p.variables, p.constraint_values, p.gradient, p.cost_J, p.e_pos_m, p.certified"
                    " FROM design_search_path p WHERE p.job_id IN " + in +
                    (o.selector.study.empty() ? "" : " AND p.study = " + SqlQuote(o.selector.study)) +
                    " ORDER BY p.study, p.search, p.step",
                    out);
}

}  // namespace

bool ParseExportWhat(const std::string& text, ExportWhat* what) {
  if (text == "nodes") *what = ExportWhat::kNodes;
  else if (text == "summary") *what = ExportWhat::kSummary;
  else if (text == "samples") *what = ExportWhat::kSamples;
  else if (text == "propagated") *what = ExportWhat::kPropagated;
  else if (text == "guidance") *what = ExportWhat::kGuidance;
  else if (text == "cycles") *what = ExportWhat::kCycles;
  else if (text == "flown") *what = ExportWhat::kFlown;
  else if (text == "search") *what = ExportWhat::kSearch;
  else if (text == "frontier") *what = ExportWhat::kFrontier;
  else if (text == "footprint") *what = ExportWhat::kFootprint;
  else if (text == "breakpoints") *what = ExportWhat::kBreakpoints;
  else return false;
  return true;
}

long ExportCsv(const ResultsReader& reader, const ExportOptions& o, std::ostream& out) {
  const std::vector<int64_t> ids = reader.SelectJobs(o.selector);
  std::string in = IdList(ids);
  in.insert(in.begin(), '(');
  in.push_back(')');
  Database& db = reader.db();
  switch (o.what) {
    case ExportWhat::kSummary:
      return WriteQuery(db, "SELECT * FROM solution_summary WHERE job_id IN " + in +
                                " ORDER BY job_id", out);
    case ExportWhat::kNodes:
      return WriteQuery(db, LongTableSql(db, "node", "k", false, in), out);
    case ExportWhat::kPropagated:
      return WriteQuery(db, LongTableSql(db, "sample", "i", false, in), out);
    case ExportWhat::kSamples:
      return WriteSamples(reader, ids, o.dt_s, out);
    case ExportWhat::kGuidance:
      return WriteQuery(db, "SELECT * FROM guidance_summary WHERE job_id IN " + in +
                                " ORDER BY job_id", out);
    case ExportWhat::kCycles:
      return WriteQuery(db, LongTableSql(db, "guidance_cycle", "cycle", true, in), out);
    case ExportWhat::kFlown:
      return WriteQuery(db, LongTableSql(db, "guidance_sample", "i", true, in), out);
    case ExportWhat::kSearch:
    case ExportWhat::kFrontier:
    case ExportWhat::kFootprint:
    case ExportWhat::kBreakpoints:
      return WriteSearches(db, o, in, out);
  }
  return 0;
}

}  // namespace cavopt
