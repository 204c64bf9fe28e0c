#include "report/trajectory_series.hpp"

#include <algorithm>

#include "report/query_table.hpp"

namespace cavopt {

nlohmann::json SolutionSeries(const Database& db, int64_t job_id) {
  nlohmann::json s = QuerySeries(db,
      "SELECT t_s, altitude_km, speed_mps, q_kpa, energy_gj, downtrack_km,"
      " crosstrack_signed_km, alpha_deg, sigma_deg, qdot_w_m2, heat_load_mj_m2, accel_g,"
      " segment FROM node WHERE job_id = ?1 ORDER BY k", {job_id});
  if (s["t_s"].empty()) return nlohmann::json::object();
  return s;
}

nlohmann::json FlownSeries(const Database& db, int64_t job_id, int max_points) {
  Statement n = db.Prepare("SELECT count(*), max(i) FROM guidance_sample WHERE job_id = ?1");
  n.Bind(1, job_id);
  n.Step();
  const int64_t count = n.Int(0), last = n.IsNull(1) ? 0 : n.Int(1);
  if (count == 0) return nlohmann::json::object();
  const int64_t stride = std::max<int64_t>(1, (count + max_points - 1) / std::max(1, max_points));
  return QuerySeries(db,
      "SELECT t_s, altitude_km, speed_mps, downtrack_km, crosstrack_km, alpha_deg, sigma_deg"
      " FROM guidance_sample WHERE job_id = ?1 AND (i % ?2 = 0 OR i = ?3) ORDER BY i",
      {job_id, stride, last});
}

nlohmann::json MeshPassSeries(const Database& db, int64_t job_id) {
  nlohmann::json s = QuerySeries(db,
      "SELECT pass, segments, nodes, iterations, seconds, cost_J, max_error FROM mesh_pass"
      " WHERE job_id = ?1 ORDER BY pass", {job_id});
  if (s["pass"].size() < 2) return nlohmann::json::object();
  return s;
}

nlohmann::json CycleSeries(const Database& db, int64_t job_id) {
  return QuerySeries(db,
      "SELECT cycle, t_s, solve_seconds, iterations, status, predicted_tf_s"
      " FROM guidance_cycle WHERE job_id = ?1 ORDER BY cycle", {job_id});
}

}  // namespace cavopt
