#include "core/solution_report.hpp"

#include <cmath>
#include <cstdio>

#include "core/csv_format.hpp"

namespace cavopt {

nlohmann::json StagesJson(const CaseResult& r) {
  nlohmann::json stages = nlohmann::json::array();
  for (const StageRecord& s : r.stages)
    stages.push_back({{"nodes", s.nodes},
                      {"status", ToString(s.status)},
                      {"iterations", s.iterations},
                      {"seconds", s.seconds},
                      {"cost_J", s.cost}});
  return stages;
}

nlohmann::json SummaryJson(const CavParameters& p, const CaseResult& r) {
  using nlohmann::json;
  const SolutionMetrics& m = r.metrics;
  json j;
  j["converged"] = r.Converged();
  j["status"] = ToString(r.summary.status);
  j["ipopt_status"] = r.summary.ipopt_status;
  j["nodes"] = r.nodes;
  j["seed"] = r.seed_source;
  j["parameters"] = {
      {"k1", p.k1},
      {"k2", p.k2},
      {"k3", p.k3},
      {"q_min_kpa", p.q_min / 1e3},
      {"heat_load_max_mj_m2", p.heat_load_max ? json(*p.heat_load_max / 1e6) : json(nullptr)},
      {"ld_max", p.model.LdMax()},
      {"cd0", p.model.cd0},
      {"k_polar", p.model.k_polar},
      {"branch", p.branch == BankBranch::kNegative ? "negative" : "positive"}};
  j["cost_J"] = m.cost_J;
  j["term1"] = m.term1;
  j["term2"] = m.term2;
  j["term3"] = m.term3;
  j["total"] = m.total;
  j["tf_s"] = m.tf_s;
  j["alpha_max_deg"] = m.alpha_max_deg;
  j["heat_load_mj_m2"] = m.heat_load_mj_m2;
  j["max_crosstrack_km"] = m.max_crosstrack_km;
  j["max_q_kpa"] = m.max_q_kpa;
  j["min_q_kpa"] = m.min_q_kpa;
  j["max_accel_g"] = m.max_accel_g;
  j["max_heat_rate_w_m2"] = m.max_heat_rate_w_m2;
  j["iterations"] = r.summary.iterations;
  j["total_iterations"] = r.TotalIterations();
  j["solve_seconds"] = r.summary.solve_seconds;
  j["total_seconds"] = r.total_seconds;
  j["max_violation"] = r.summary.max_violation;
  j["scaled_violation"] = r.summary.scaled_violation;
  j["stages"] = StagesJson(r);
  if (r.guess)
    j["guess"] = {{"miss_km", r.guess->miss_m / 1e3},
                  {"impact_speed_mps", r.guess->impact_speed},
                  {"impact_gamma_deg", r.guess->impact_gamma * 180 / M_PI},
                  {"impact_time_s", r.guess->impact_time},
                  {"evaluations", r.guess->evaluations}};
  if (r.verification) {
    j["e_pos_m"] = r.verification->e_pos_m;
    j["e_speed_mps"] = r.verification->e_speed_mps;
    j["impact_time_s"] = r.verification->impact_time_s;
    j["impacted"] = r.verification->impacted;
  }
  return j;
}

void WriteCsv(std::ostream& out, const NodeTable& t) {
  for (size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << CsvField(t.columns[c]);
  out << "\n";
  for (int r = 0; r < t.rows.rows(); ++r) {
    for (int c = 0; c < t.rows.cols(); ++c) out << (c ? "," : "") << ExactDouble(t.rows(r, c));
    out << "\n";
  }
}

}  // namespace cavopt
