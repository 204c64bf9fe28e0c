#include "report/study_section.hpp"

#include <filesystem>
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

// Of one job row: the solution's figures, constraint margins (positive =
// inside the limit; spec §5), the certificate and the solver's statistics;
// then a guided flight's figures. `s`, `g` may be NULL rows (LEFT JOINs).
constexpr const char* kCaseColumns =
    "s.converged, s.status AS solve_status, s.cost_J, s.term1, s.term2, s.term3, s.tf_s,"
    " s.alpha_max_deg, s.heat_load_mj_m2, s.max_q_kpa, s.min_q_kpa, s.max_accel_g,"
    " s.max_heat_rate_w_m2, s.max_crosstrack_km, s.e_pos_m, s.e_speed_mps,"
    " s.min_q_kpa - j.q_min_kpa AS q_margin_kpa,"
    " j.accel_max_g - s.max_accel_g AS load_margin_g,"
    " j.alpha_max_deg - s.alpha_max_deg AS alpha_margin_deg,"
    " j.heat_load_max_mj_m2 - s.heat_load_mj_m2 AS heat_load_margin_mj_m2,"
    " s.max_violation,"
    " CASE WHEN s.certified IS NULL THEN NULL WHEN s.certified THEN 'pass' ELSE 'fail' END"
    "   AS certificate,"
    " s.hamiltonian_spread, s.certificate AS certificate_detail,"
    " CASE WHEN s.job_id IS NULL THEN NULL WHEN s.seed = 'guess' THEN 'cold' ELSE 'warm' END"
    "   AS start, s.seed, s.iterations, s.total_iterations, s.solve_seconds, s.total_seconds,"
    " (SELECT o.distinct_optima FROM case_optima o WHERE o.job_id = j.job_id) AS optima_found,"
    " (SELECT o.J_spread FROM case_optima o WHERE o.job_id = j.job_id) AS optima_J_spread,"
    " j.optimum_check,"
    " j.wall_seconds, s.segments, s.mesh_nodes, s.mesh_passes, s.mesh_max_error,"
    " CASE WHEN s.mesh_passes > 1 THEN j.mesh_tolerance END AS mesh_tolerance_used,"
    " g.e_pos_m AS miss_m, g.downtrack_miss_km, g.crosstrack_miss_km, g.impacted,"
    " g.t_closed_loop_s, g.dtf_s, g.cycles, g.converged_cycles, g.median_solve_s,"
    " g.max_solve_s, g.real_time_margin,"
    " CASE WHEN g.job_id IS NOT NULL THEN j.guidance_cycle_s END AS cycle_length_s";
}  // namespace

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
  sql += std::string(", ") + kCaseColumns +
         " FROM study_job sj JOIN job j USING (job_id)"
         " LEFT JOIN solution s USING (job_id) LEFT JOIN guidance_run g USING (job_id)"
         " WHERE sj.study_id = ?1 ORDER BY sj.position, j.job_id";
  return QueryTable(db, sql, {study_id});
}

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
      const std::string path = (std::filesystem::path(options.log_folder) / relative).string();
      bool found = false;
      const std::string text = LogExcerpt(path, options.max_log_lines, &found);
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
