#include "case/solution_json.hpp"

#include <cmath>
#include <cstdio>

#include "case/case_spec.hpp"
#include "case/csv_format.hpp"
#include "case/result_records.hpp"
#include "core/kkt_linear_solver.hpp"

namespace cavopt {

nlohmann::json StagesJson(const CaseResult& r) {
  nlohmann::json stages = nlohmann::json::array();
  for (const StageRecord& s : r.stages) {
    nlohmann::json stage = {{"nodes", s.nodes},
                            {"segments", s.segments},
                            {"status", ToString(s.status)},
                            {"iterations", s.iterations},
                            {"seconds", s.seconds},
                            {"cost_J", s.cost},
                            {"stage", s.stage}};
    // The solver of a stage that solved (an adopted plan's stage did not).
    if (!s.used.linear_solver.empty()) stage["linear_solver"] = s.used.linear_solver;
    if (s.heat_load_max)  // a step of the limit path, in the case key's unit
      stage["heat_load_max_mj_m2"] =
          *s.heat_load_max / FindCaseParameter("heat_load_max_mj_m2")->unit.si_per_unit;
    // Ours only (MUMPS's are not counted), and a fallback when there was one.
    if (s.used.linear_solver == kKktLinearSolver) stage["factorizations"] = s.factorizations;
    if (!s.fallback_reason.empty()) stage["fallback_reason"] = s.fallback_reason;
    stages.push_back(std::move(stage));
  }
  return stages;
}

nlohmann::json SummaryJson(const CavParameters& p, const CaseResult& r) {
  using nlohmann::json;
  json j;
  // Every scalar of the declared solution record, under its column name; a
  // NULL (no verification) is left out.
  const SolutionRecord record = SolutionRecordOf(r);
  for (const Field<SolutionRecord>& f : SolutionFields()) {
    if (!f.in_json) continue;
    std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (!std::is_same_v<V, std::monostate>) j[f.name] = v;
        },
        f.get(record));
  }
  j["converged"] = r.Converged();  // JSON booleans, not the stored 0/1
  j["zero_mode"] = r.mesh.zero_mode();
  j["mesh_tolerance_met"] = r.mesh_tolerance_met;
  // The final mesh and every refinement pass, as the store's mesh_segment
  // and mesh_pass tables hold them.
  json segments = json::array();
  for (const SegmentRecord& sr : SegmentRecordsOf(r))
    segments.push_back({{"t_start_s", sr.t_start_s}, {"t_end_s", sr.t_end_s},
                        {"degree", sr.degree}, {"max_error", sr.max_error}});
  j["mesh"] = {{"breaks", r.mesh.breaks()}, {"degrees", r.mesh.degrees()}, {"segments", segments}};
  json passes = json::array();
  for (const MeshPassRecord& pr : MeshPassRecordsOf(r)) {
    passes.push_back({{"segments", pr.segments}, {"nodes", pr.nodes}, {"status", pr.status},
                      {"iterations", pr.iterations}, {"seconds", pr.seconds},
                      {"cost_J", pr.cost_J}, {"max_error", pr.max_error}});
    if (!pr.start.empty()) passes.back()["start"] = pr.start;
  }
  j["passes"] = passes;
  if (r.verification) j["impacted"] = r.verification->impacted;
  j["nodes"] = r.nodes;
  // The headline parameters under their keys, in the keys' units.
  json params = json::object();
  auto put = [&params](CaseParameter c, std::optional<double> si) {
    const ParamInfo& info = CaseParameterOf(c);
    params[std::string(info.name)] = si ? json(*si / info.unit.si_per_unit) : json(nullptr);
  };
  using C = CaseParameter;
  for (const auto& [c, si] : {std::pair<C, std::optional<double>>{C::kK1, p.k1}, {C::kK2, p.k2},
                              {C::kK3, p.k3}, {C::kQMin, p.q_min}, {C::kHeatLoadMax, p.heat_load_max},
                              {C::kLdMax, p.model.LdMax()}, {C::kCd0, p.model.cd0},
                              {C::kKPolar, p.model.k_polar}})
    put(c, si);
  params["branch"] = p.branch == BankBranch::kNegative ? "negative" : "positive";
  j["parameters"] = params;
  j["stages"] = StagesJson(r);
  // dJ/dp per unit of each study-file key (issue 15); with its bound's
  // active constraints where the key is a bound.
  json sens = json::object(), active = json::object();
  for (const SensitivityRecord& sr : SensitivityRecordsOf(r)) {
    sens[sr.parameter] = std::isfinite(sr.dj_dp) ? json(sr.dj_dp) : json(nullptr);
    if (sr.active > 0) active[sr.parameter] = {{"constraints", sr.active}, {"multiplier_sum", sr.multiplier_sum}};
  }
  if (!sens.empty()) {
    j["sensitivities"] = sens;
    j["active_bounds"] = active;
  }
  if (r.guess)
    j["guess"] = {{"miss_km", r.guess->miss_m / 1e3},
                  {"impact_speed_mps", r.guess->impact_speed},
                  {"impact_gamma_deg", r.guess->impact_gamma * 180 / M_PI},
                  {"impact_time_s", r.guess->impact_time},
                  {"evaluations", r.guess->evaluations}};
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
