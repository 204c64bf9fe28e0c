#include "report/study_section.hpp"

#include <filesystem>
#include <optional>
#include <regex>
#include <set>
#include <vector>

#include "case/case_spec.hpp"
#include "report/log_excerpt.hpp"
#include "report/query_table.hpp"

namespace cavopt {

namespace {
const char* KindName(ParamKind k) {
  switch (k) {
    case ParamKind::kReal:
    case ParamKind::kOptionalReal:
      return "number";
    case ParamKind::kInteger:
      return "integer";
    case ParamKind::kBoolean:
      return "boolean";
    case ParamKind::kText:
      break;
  }
  return "text";
}

// One column of the case table: its name, its SQL over one job row `j`, its
// solution `s` and guided flight `g` (NULL rows: LEFT JOINs; empty: s.<name>),
// its label with the unit, and whether the page's figures table shows it.
struct CaseColumn {
  const char* name;
  const char* select;
  const char* label;
  bool figure;
};

// The solution's figures, constraint margins (positive = inside the limit;
// spec §5), the certificate and the solver's statistics; then a guided
// flight's figures. The figures table shows them in this order.
const std::vector<CaseColumn>& CaseColumns() {
  static const std::vector<CaseColumn> columns = {  // constant data
      {"converged", "", "converged", true},
      {"solve_status", "s.status", "solve status", true},
      {"cost_J", "", "J", true},
      {"term1", "", "Term1", true},
      {"term2", "", "Term2", true},
      {"term3", "", "Term3", true},
      {"tf_s", "", "tf [s]", true},
      {"alpha_max_deg", "", "alpha max [deg]", true},
      {"heat_load_mj_m2", "", "heat load [MJ/m²]", true},
      {"max_q_kpa", "", "max q [kPa]", true},
      {"min_q_kpa", "", "min q [kPa]", true},
      {"max_accel_g", "", "max accel [g]", true},
      {"max_heat_rate_w_m2", "", "max heat rate [W/m²]", true},
      {"max_crosstrack_km", "", "max crosstrack [km]", true},
      {"e_pos_m", "", "RK4 e_pos [m]", true},
      {"e_speed_mps", "", "RK4 e_speed [m/s]", true},
      {"q_margin_kpa", "s.min_q_kpa - j.q_min_kpa", "q margin [kPa]", true},
      {"load_margin_g", "j.accel_max_g - s.max_accel_g", "load margin [g]", true},
      {"alpha_margin_deg", "j.alpha_max_deg - s.alpha_max_deg", "alpha margin [deg]", true},
      {"heat_load_margin_mj_m2", "j.heat_load_max_mj_m2 - s.heat_load_mj_m2", "heat load margin [MJ/m²]",
       true},
      {"max_violation", "", "max violation", true},
      {"certificate",
       "CASE WHEN s.certified IS NULL THEN NULL WHEN s.certified THEN 'pass' ELSE 'fail' END",
       "certificate", true},
      {"hamiltonian_spread", "", "H spread", true},
      {"certificate_detail", "s.certificate", "certificate detail", false},
      {"optima_found", "(SELECT o.distinct_optima FROM case_optima o WHERE o.job_id = j.job_id)",
       "optima found", true},
      {"optima_J_spread", "(SELECT o.J_spread FROM case_optima o WHERE o.job_id = j.job_id)",
       "J spread of optima", true},
      {"optimum_check", "j.optimum_check", "polishing", true},
      {"start", "CASE WHEN s.job_id IS NULL THEN NULL WHEN s.seed = 'guess' THEN 'cold' ELSE 'warm' END",
       "start", true},
      {"seed", "", "seed", false},
      {"iterations", "", "iterations (final)", false},
      {"total_iterations", "", "iterations (all rungs)", true},
      {"solve_seconds", "", "final solve [s]", false},
      {"total_seconds", "", "time [s]", true},
      {"wall_seconds", "j.wall_seconds", "wall [s]", false},
      {"segments", "", "segments", true},
      {"mesh_nodes", "", "mesh nodes", true},
      {"mesh_passes", "", "mesh passes", true},
      {"mesh_max_error", "", "mesh error", true},
      {"mesh_tolerance_used", "CASE WHEN s.mesh_passes > 1 THEN j.mesh_tolerance END",
       "mesh tolerance used", false},
      {"miss_m", "g.e_pos_m", "miss [m]", true},
      {"downtrack_miss_km", "g.downtrack_miss_km", "downtrack miss [km]", true},
      {"crosstrack_miss_km", "g.crosstrack_miss_km", "crosstrack miss [km]", true},
      {"impacted", "g.impacted", "impacted", true},
      {"t_closed_loop_s", "g.t_closed_loop_s", "t closed loop [s]", true},
      {"dtf_s", "g.dtf_s", "dtf [s]", true},
      {"cycles", "g.cycles", "cycles", true},
      {"converged_cycles", "g.converged_cycles", "converged cycles", true},
      {"median_solve_s", "g.median_solve_s", "median solve [s]", true},
      {"max_solve_s", "g.max_solve_s", "max solve [s]", true},
      {"real_time_margin", "g.real_time_margin", "cycle / max solve", true},
      {"min_q_flown_kpa", "g.min_q_kpa", "least q flown [kPa]", true},
      {"heat_load_flown_mj_m2", "g.heat_load_mj_m2", "heat load flown [MJ/m²]", true},
      {"cycle_length_s", "CASE WHEN g.job_id IS NOT NULL THEN j.guidance_cycle_s END", "cycle length [s]",
       false},
  };
  return columns;
}

std::string CaseColumnsSql() {
  std::string sql;
  for (const CaseColumn& c : CaseColumns()) {
    sql += sql.empty() ? "" : ", ";
    sql += *c.select ? std::string(c.select) + " AS " + c.name : std::string("s.") + c.name;
  }
  return sql;
}
}  // namespace

nlohmann::json ColumnLabels() {
  nlohmann::json labels = nlohmann::json::object();
  for (const ParamInfo& p : CaseParameterTable()) labels[std::string(p.name)] = ParamLabel(p);
  for (const CaseColumn& c : CaseColumns()) labels[c.name] = c.label;
  return labels;
}

nlohmann::json FigureColumns() {
  nlohmann::json names = nlohmann::json::array();
  for (const CaseColumn& c : CaseColumns())
    if (c.figure) names.push_back(c.name);
  return names;
}

nlohmann::json SweptParameters(const Database& db, int64_t study_id) {
  const std::vector<ParamInfo>& table = CaseParameterTable();
  std::string sql = "SELECT ";
  for (size_t i = 0; i < table.size(); ++i) {
    sql += (i ? ", j." : "j.") + std::string(table[i].name);
  }
  sql += " FROM study_job sj JOIN job j USING (job_id) WHERE sj.study_id = ?1";
  const nlohmann::json rows = QueryTable(db, sql, {study_id}, 12)["rows"];
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 0; i < table.size(); ++i) {
    std::set<std::string> values;
    for (const nlohmann::json& row : rows) values.insert(row[i].dump());
    if (values.size() > 1) {
      out.push_back({{"key", table[i].name}, {"kind", KindName(table[i].kind)},
                     {"help", table[i].help}});
    }
  }
  return out;
}

nlohmann::json CaseTable(const Database& db, int64_t study_id, const nlohmann::json& swept) {
  std::string sql = "SELECT sj.position, j.job_id, j.label, j.status AS job_status, j.mode,"
                    " j.attempts, j.failure_reason";
  for (const nlohmann::json& p : swept) sql += ", j." + p["key"].get<std::string>();
  // dJ/dp of the solution along each swept parameter (per unit of its key;
  // issue 15's envelope sensitivities), where the store has it.
  for (const nlohmann::json& p : swept) {
    const std::string key = p["key"].get<std::string>();
    if (key.find('\'') != std::string::npos) continue;
    sql += ", (SELECT x.dj_dp FROM solution_sensitivity x WHERE x.job_id = j.job_id AND"
           " x.parameter = '" + key + "') AS \"dJ/d " + key + "\"";
  }
  sql += ", " + CaseColumnsSql() +
         " FROM study_job sj JOIN job j USING (job_id)"
         " LEFT JOIN solution s USING (job_id) LEFT JOIN guidance_run g USING (job_id)"
         " WHERE sj.study_id = ?1 ORDER BY sj.position, j.job_id";
  return QueryTable(db, sql, {study_id});
}

namespace {
// The file an attempt's stored log path names, if it is one of this
// database's logs (issue 33, item 6: a crafted or merged row named
// /etc/passwd): relative, inside the database's folder once every link is
// resolved, and named as the sweep names its logs.
std::optional<std::string> OwnLog(const std::string& folder, const std::string& relative) {
  namespace fs = std::filesystem;
  static const std::regex kLogName(R"(job-[0-9]+-attempt-[0-9]+\.ipopt\.log)");
  const fs::path rel(relative);
  if (rel.empty() || rel.is_absolute() || !std::regex_match(rel.filename().string(), kLogName))
    return std::nullopt;
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(folder), ec);
  const fs::path file = fs::weakly_canonical(fs::absolute(folder) / rel, ec);
  if (ec) return std::nullopt;
  const fs::path inside = file.lexically_relative(root);
  if (inside.empty() || *inside.begin() == "..") return std::nullopt;
  return file.string();
}
}  // namespace

nlohmann::json FailedCases(const Database& db, int64_t study_id, const StudySectionOptions& options) {
  nlohmann::json failed = QueryTable(db,
      "SELECT j.job_id, j.label, j.status, j.failure_reason, s.status AS solve_status,"
      " s.ipopt_status, s.iterations FROM study_job sj JOIN job j USING (job_id)"
      " LEFT JOIN solution s USING (job_id)"
      " WHERE sj.study_id = ?1 AND (j.status = 'failed' OR s.converged = 0)"
      " ORDER BY sj.position, j.job_id", {study_id});
  nlohmann::json out = nlohmann::json::array();
  const nlohmann::json& cols = failed["columns"];
  for (const nlohmann::json& row : failed["rows"]) {
    nlohmann::json f = nlohmann::json::object();
    for (size_t i = 0; i < cols.size(); ++i) f[cols[i].get<std::string>()] = row[i];
    const int64_t job_id = row[0].get<int64_t>();
    f["attempts"] = QueryTable(db,
        "SELECT attempt, start, outcome, reason, iterations, wall_seconds, cost_J, ipopt_log"
        " FROM attempt WHERE job_id = ?1 ORDER BY attempt", {job_id});
    // The last attempt that left a log: the one that decided the outcome.
    const nlohmann::json& attempts = f["attempts"]["rows"];
    for (auto a = attempts.rbegin(); a != attempts.rend(); ++a) {
      if (!(*a)[7].is_string()) continue;  // columns as selected: 0 attempt, 7 ipopt_log
      const std::string relative = (*a)[7].get<std::string>();
      const std::optional<std::string> path = OwnLog(options.log_folder, relative);
      bool found = false;
      const std::string text = path ? LogExcerpt(*path, options.max_log_lines, &found) : "";
      f["log"] = {{"attempt", (*a)[0]}, {"file", relative}, {"found", found}, {"tail", text},
                  {"lines", options.max_log_lines}};
      break;
    }
    out.push_back(std::move(f));
  }
  return out;
}

nlohmann::json AttemptTable(const Database& db, int64_t study_id) {
  return QueryTable(db,
      "SELECT a.job_id, a.attempt, a.start, a.outcome, a.iterations, a.wall_seconds, a.cost_J,"
      " CASE WHEN a.seed_job_id IS NULL THEN 'cold' ELSE 'warm' END AS seeding, a.kept"
      " FROM study_job sj JOIN attempt a USING (job_id) WHERE sj.study_id = ?1"
      " ORDER BY sj.position, a.job_id, a.attempt", {study_id});
}

}  // namespace cavopt
