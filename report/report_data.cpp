#include "report/report_data.hpp"

#include <set>
#include <stdexcept>

#include "report/query_table.hpp"
#include "report/study_section.hpp"
#include "report/trajectory_series.hpp"

namespace cavopt {

namespace {
struct StudyRow {
  int64_t id;
  std::string name;
};

// A study's latest registration under each name (a study file edited and
// run again is registered anew; its cases are its latest file's).
std::vector<StudyRow> Studies(const Database& db, const std::string& only) {
  Statement s = db.Prepare(
      "SELECT max(study_id), name FROM study WHERE ?1 = '' OR name = ?1"
      " GROUP BY name ORDER BY min(study_id)");
  s.Bind(1, only);
  std::vector<StudyRow> out;
  while (s.Step()) out.push_back({s.Int(0), s.Text(1)});
  return out;
}

std::string IdList(const std::vector<StudyRow>& studies) {
  std::string ids;
  for (const StudyRow& s : studies) {
    if (!ids.empty()) ids += ',';
    ids += std::to_string(s.id);
  }
  return ids;
}
}  // namespace

namespace {

// A study's design searches (schema v18, issue 36): each search, its steps,
// a frontier's brackets and an adaptive sweep's breakpoints (v20, issue
// 38); empty before v18.
nlohmann::json SearchTables(const Database& db, int64_t study_id) {
  nlohmann::json out = nlohmann::json::array();
  if (db.UserVersion() < 18) return out;
  Statement q = db.Prepare("SELECT name FROM design_search WHERE study_id = ?1 ORDER BY name");
  q.Bind(1, study_id);
  while (q.Step()) {
    const std::string name = q.Text(0);
    // QueryTable binds integers only: the name is quoted into the SQL.
    std::string quoted = "'";
    for (char c : name) quoted += c == '\'' ? std::string("''") : std::string(1, c);
    quoted += "'";
    const std::string where = " WHERE study_id = ?1 AND name = " + quoted;
    out.push_back({
        {"search", QueryTable(db, "SELECT name, kind, definition, variables, constraints, state, result, reason,"
                                  " evaluations, solves, best_job_id, best_objective, best_variables"
                                  " FROM design_search" + where, {study_id}, 10)},
        {"steps", QueryTable(db, "SELECT step, evaluation, frontier_position, p.job_id, result, feasible,"
                                 " p.objective, json_extract(variables, '$[0]') AS x0,"
                                 " json_extract(variables, '$[1]') AS x1,"
                                 " json_extract(constraint_values, '$[0]') AS c0,"
                                 " CASE WHEN s.converged = 1 THEN s.cost_J END AS solution_J"
                                 " FROM design_search_step p LEFT JOIN solution s ON s.job_id = p.job_id" +
                                     where + " ORDER BY step", {study_id}, 10)},
        {"frontier", QueryTable(db, "SELECT position, swept_parameter, swept_value, searched_parameter, state,"
                                    " feasible_value, other_value, other_result, width FROM design_frontier_point" +
                                        where + " ORDER BY position", {study_id}, 10)},
        {"breakpoints", db.UserVersion() < 20
                            ? nlohmann::json::object()
                            : QueryTable(db, "SELECT position, parameter, kind, lo, hi, width, resolved, bounds_added,"
                                             " bounds_removed, solved_end, other_result FROM design_breakpoint" +
                                                 where + " ORDER BY position", {study_id}, 10)}});
  }
  return out;
}

// A study's footprints (schema v19, issue 37): the boundary of each, ray
// by ray in polygon order, with the reachable end's target; empty before.
nlohmann::json FootprintTable(const Database& db, int64_t study_id) {
  if (db.UserVersion() < 19) return nlohmann::json::object();
  return QueryTable(db,
                    "SELECT footprint, side, azimuth_deg, state, reachable_range_km, unreachable_range_km,"
                    " width_km, downrange_km, crossrange_km, feasible_job_id FROM footprint_boundary"
                    " WHERE study = (SELECT name FROM study WHERE study_id = ?1)"
                    " ORDER BY footprint, polygon_order",
                    {study_id}, 10);
}

}  // namespace

nlohmann::json ReportData(const ResultsReader& reader, const ReportDataOptions& options,
                          ReportDataCounts* counts) {
  const Database& db = reader.db();
  const std::vector<StudyRow> studies = Studies(db, options.study);
  if (studies.empty()) {
    throw std::runtime_error(options.study.empty()
                                 ? db.path() + " holds no study"
                                 : db.path() + " has no study named '" + options.study + "'");
  }
  const std::string ids = IdList(studies);
  nlohmann::json doc;
  doc["database"] = db.path();
  doc["schema_version"] = db.UserVersion();
  // The runs that solved any of these studies' cases (a run names its top
  // study; an included study has none of its own).
  doc["runs"] = QueryTable(db,
      "SELECT r.run_id, st.name AS study, r.started_at, r.finished_at,"
      " (julianday(r.finished_at) - julianday(r.started_at)) * 86400.0 AS duration_s,"
      " r.workers, r.outcome, r.jobs_done, r.jobs_failed, r.shard, r.shard_count"
      " FROM run r LEFT JOIN study st USING (study_id)"
      " WHERE r.study_id IN (SELECT a.study_id FROM study_job a JOIN study_job b USING (job_id)"
      "                      WHERE b.study_id IN (" + ids + "))"
      " ORDER BY r.run_id");
  doc["status_counts"] = QueryTable(db,
      "SELECT j.status, count(*) AS cases, sum(s.converged = 1) AS converged FROM job j"
      " LEFT JOIN solution s USING (job_id)"
      " WHERE j.job_id IN (SELECT job_id FROM study_job WHERE study_id IN (" + ids + "))"
      " GROUP BY j.status ORDER BY j.status");

  ReportDataCounts c;
  const StudySectionOptions section{options.log_folder, options.max_log_lines};
  nlohmann::json out_studies = nlohmann::json::array();
  std::set<int64_t> jobs;
  for (const StudyRow& st : studies) {
    Statement info = db.Prepare(
        "SELECT description, file_path, created_at, last_run_at FROM study WHERE study_id = ?1");
    info.Bind(1, st.id);
    info.Step();
    nlohmann::json s = {{"study_id", st.id}, {"name", st.name}, {"description", info.Text(0)},
                        {"file_path", info.Text(1)}, {"created_at", info.Text(2)},
                        {"last_run_at", info.IsNull(3) ? nlohmann::json() : nlohmann::json(info.Text(3))}};
    s["parameters"] = SweptParameters(db, st.id);
    s["cases"] = CaseTable(db, st.id, s["parameters"]);
    s["failures"] = FailedCases(db, st.id, section);
    s["attempts"] = AttemptTable(db, st.id);
    s["searches"] = SearchTables(db, st.id);
    s["footprints"] = FootprintTable(db, st.id);
    c.cases += static_cast<int>(s["cases"]["rows"].size());
    c.failures += static_cast<int>(s["failures"].size());
    for (const nlohmann::json& row : s["cases"]["rows"]) jobs.insert(row[1].get<int64_t>());
    out_studies.push_back(std::move(s));
  }
  c.studies = static_cast<int>(studies.size());

  // Series once per job, however many studies share it.
  nlohmann::json trajectories = nlohmann::json::object(), flights = nlohmann::json::object(),
                 cycles = nlohmann::json::object(), passes = nlohmann::json::object();
  for (int64_t job : jobs) {
    const std::string key = std::to_string(job);
    nlohmann::json t = SolutionSeries(db, job);
    if (!t.empty()) {
      trajectories[key] = std::move(t);
      ++c.trajectories;
      nlohmann::json p = MeshPassSeries(db, job);
      if (!p.empty()) passes[key] = std::move(p);
    }
    nlohmann::json f = FlownSeries(db, job, options.max_flight_points);
    if (!f.empty()) {
      flights[key] = std::move(f);
      cycles[key] = CycleSeries(db, job);
      ++c.flights;
    }
  }
  doc["studies"] = std::move(out_studies);
  doc["labels"] = ColumnLabels();
  doc["figure_columns"] = FigureColumns();
  doc["trajectories"] = std::move(trajectories);
  doc["flights"] = std::move(flights);
  doc["cycles"] = std::move(cycles);
  doc["mesh_passes"] = std::move(passes);
  if (counts) *counts = c;
  return doc;
}

}  // namespace cavopt
