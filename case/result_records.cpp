#include "case/result_records.hpp"

#include "case/solution_json.hpp"
#include "core/derived_outputs.hpp"
#include "core/kkt_linear_solver.hpp"

namespace cavopt {

namespace {
// A text column that is NULL, not '', when the member is empty.
template <class R>
Field<R> TextOrNull(std::string name, std::string R::*member) {
  return {std::move(name),
          [member](const R& r) -> FieldValue {
            if ((r.*member).empty()) return std::monostate{};
            return r.*member;
          },
          [member](R* r, const FieldValue& f) { record_detail::FromField(f, &(r->*member)); }};
}
}  // namespace

const FieldTable<SolutionRecord>& SolutionFields() {
  using R = SolutionRecord;
  using M = SolutionMetrics;
  // In the `solution` table's column order.
  static const FieldTable<R> fields = {
      MemberField("converged", &R::converged),
      MemberField("status", &R::status),
      MemberField("ipopt_status", &R::ipopt_status),
      MemberField("seed", &R::seed),
      MemberField("cost_J", &R::metrics, &M::cost_J),
      MemberField("term1", &R::metrics, &M::term1),
      MemberField("term2", &R::metrics, &M::term2),
      MemberField("term3", &R::metrics, &M::term3),
      MemberField("total", &R::metrics, &M::total),
      MemberField("tf_s", &R::metrics, &M::tf_s),
      MemberField("alpha_max_deg", &R::metrics, &M::alpha_max_deg),
      MemberField("heat_load_mj_m2", &R::metrics, &M::heat_load_mj_m2),
      MemberField("max_crosstrack_km", &R::metrics, &M::max_crosstrack_km),
      MemberField("max_q_kpa", &R::metrics, &M::max_q_kpa),
      MemberField("min_q_kpa", &R::metrics, &M::min_q_kpa),
      MemberField("max_accel_g", &R::metrics, &M::max_accel_g),
      MemberField("max_heat_rate_w_m2", &R::metrics, &M::max_heat_rate_w_m2),
      MemberField("iterations", &R::iterations),
      MemberField("total_iterations", &R::total_iterations),
      MemberField("solve_seconds", &R::solve_seconds),
      MemberField("total_seconds", &R::total_seconds),
      MemberField("objective", &R::objective),
      MemberField("max_violation", &R::max_violation),
      MemberField("scaled_violation", &R::scaled_violation),
      MemberField("dual_infeasibility", &R::dual_infeasibility),
      MemberField("e_pos_m", &R::e_pos_m),
      MemberField("e_speed_mps", &R::e_speed_mps),
      MemberField("impact_time_s", &R::impact_time_s),
      MemberField("impacted", &R::impacted),
      MemberField("stages_json", &R::stages_json, /*in_json=*/false),  // JSON has `stages`
      MemberField("segments", &R::segments),
      MemberField("zero_mode", &R::zero_mode),
      MemberField("mesh_max_error", &R::mesh_max_error),
      MemberField("mesh_tolerance_met", &R::mesh_tolerance_met),
      MemberField("mesh_passes", &R::mesh_passes),
      MemberField("mesh_nodes", &R::mesh_nodes),
      MemberField("certified", &R::certified),
      TextOrNull("certificate", &R::certificate),
      MemberField("hamiltonian_spread", &R::hamiltonian_spread),
      MemberField("hamiltonian_deviation", &R::hamiltonian_deviation),
      MemberField("hamiltonian_scale_per_s", &R::hamiltonian_scale_per_s),
      MemberField("transversality_sigma_f", &R::transversality_sigma_f),
      MemberField("transversality_v_f", &R::transversality_v_f),
      MemberField("transversality_initial", &R::transversality_initial),
      MemberField("breakpoint_jump", &R::breakpoint_jump),
      TextOrNull("linear_solver", &R::linear_solver),
      MemberField("factorizations", &R::factorizations),
      MemberField("factorization_seconds", &R::factorization_seconds),
      MemberField("fallbacks", &R::fallbacks),
      TextOrNull("fallback_reason", &R::fallback_reason),
      TextOrNull("watchdog_reason", &R::watchdog_reason),
  };
  return fields;
}

const FieldTable<SensitivityRecord>& SensitivityFields() {
  using R = SensitivityRecord;
  static const FieldTable<R> fields = {
      MemberField("parameter", &R::parameter),
      MemberField("dj_dp", &R::dj_dp),
      MemberField("active", &R::active),
      MemberField("multiplier_sum", &R::multiplier_sum),
  };
  return fields;
}

std::vector<SensitivityRecord> SensitivityRecordsOf(const CaseResult& r) {
  std::vector<SensitivityRecord> out;
  for (const CostSensitivity& s : r.sensitivities) {
    const StudyKeyUnit key = StudyKeyOf(s.parameter);
    out.push_back({key.name, s.dj_dp * key.si_per_unit, s.active, s.multiplier_sum * key.si_per_unit});
  }
  return out;
}

FactorizationRecord FactorizationRecordOf(const CaseResult& r) {
  FactorizationRecord f;
  f.linear_solver = r.given.linear_solver;
  if (f.linear_solver == kKktLinearSolver) {  // MUMPS's are not counted
    f.factorizations = r.TotalFactorizations();
    f.factorization_seconds = r.TotalFactorizationSeconds();
  }
  f.fallbacks = r.Fallbacks();
  f.fallback_reason = r.FirstFallbackReason();
  f.watchdog_reason = r.WatchdogReason();
  return f;
}

SolutionRecord SolutionRecordOf(const CaseResult& r) {
  SolutionRecord s;
  const IpoptSolver::Summary& su = r.summary;
  s.converged = r.Converged();
  s.status = ToString(su.status);
  // The column keeps its name; it holds the solve's message: Ipopt's name
  // for its return code, qualified by ours, or why Ipopt did not run.
  s.ipopt_status = su.message;
  s.seed = r.seed_source;
  s.metrics = r.metrics;
  if (!r.IsSolutionUsable()) {
    // No trajectory, no figures: NULL in the store, not zeros that read as values.
    s.metrics = SolutionMetrics::Unknown();
  }
  s.iterations = su.iterations;
  s.total_iterations = r.TotalIterations();
  s.solve_seconds = su.solve_seconds;
  s.total_seconds = r.total_seconds;
  s.objective = su.objective;
  s.max_violation = su.max_violation;
  s.scaled_violation = su.scaled_violation;
  s.dual_infeasibility = su.dual_infeasibility;
  if (r.verification) {
    s.e_pos_m = r.verification->e_pos_m;
    s.e_speed_mps = r.verification->e_speed_mps;
    s.impact_time_s = r.verification->impact_time_s;
    s.impacted = r.verification->impacted;
  }
  s.stages_json = StagesJson(r).dump();
  FactorizationRecord f = FactorizationRecordOf(r);
  s.linear_solver = std::move(f.linear_solver);
  s.factorizations = f.factorizations;
  s.factorization_seconds = f.factorization_seconds;
  s.fallbacks = f.fallbacks;
  s.fallback_reason = std::move(f.fallback_reason);
  s.watchdog_reason = std::move(f.watchdog_reason);
  s.segments = r.mesh.NumSegments();
  s.zero_mode = r.mesh.zero_mode();
  s.mesh_max_error = r.IsSolutionUsable() ? r.MaxMeshError() : std::numeric_limits<double>::quiet_NaN();
  s.mesh_tolerance_met = r.mesh_tolerance_met;
  s.mesh_passes = static_cast<int>(r.passes.size());
  s.mesh_nodes = r.IsSolutionUsable() ? r.mesh.NumNodes() : r.nodes;
  if (const auto& c = r.certificate) {
    s.certified = c->passed;
    s.certificate = c->verdict;
    s.hamiltonian_spread = c->hamiltonian_spread;
    s.hamiltonian_deviation = c->hamiltonian_deviation;
    s.hamiltonian_scale_per_s = c->hamiltonian_scale;
    s.transversality_sigma_f = c->transversality_sigma_f;
    s.transversality_v_f = c->transversality_v_f;
    s.transversality_initial = c->transversality_initial;
    s.breakpoint_jump = c->breakpoint_jump;
  }
  return s;
}

const FieldTable<SegmentRecord>& SegmentFields() {
  using R = SegmentRecord;
  static const FieldTable<R> fields = {
      MemberField("break_start", &R::break_start), MemberField("break_end", &R::break_end),
      MemberField("t_start_s", &R::t_start_s),     MemberField("t_end_s", &R::t_end_s),
      MemberField("degree", &R::degree),           MemberField("first_node", &R::first_node),
      MemberField("max_error", &R::max_error),
  };
  return fields;
}

std::vector<SegmentRecord> SegmentRecordsOf(const CaseResult& r) {
  std::vector<SegmentRecord> rows;
  if (!r.decoded) return rows;
  const Mesh& m = r.mesh;
  const double tf = r.decoded->FinalTime();
  for (int s = 0; s < m.NumSegments(); ++s) {
    SegmentRecord x;
    x.break_start = m.Break(s);
    x.break_end = m.Break(s + 1);
    x.t_start_s = x.break_start * tf;
    x.t_end_s = x.break_end * tf;
    x.degree = m.Degree(s);
    x.first_node = m.Offset(s);
    x.max_error = s < int(r.mesh_errors.size()) ? r.mesh_errors[s]
                                                : std::numeric_limits<double>::quiet_NaN();
    rows.push_back(x);
  }
  return rows;
}

Mesh MeshOf(const std::vector<SegmentRecord>& segments, bool zero_mode) {
  if (segments.empty()) throw std::invalid_argument("a mesh needs at least one segment");
  std::vector<double> breaks = {segments.front().break_start};
  std::vector<int> degrees;
  for (const SegmentRecord& s : segments) {
    breaks.push_back(s.break_end);
    degrees.push_back(s.degree);
  }
  return Mesh(std::move(breaks), std::move(degrees), zero_mode);
}

const FieldTable<MeshPassRecord>& MeshPassFields() {
  using R = MeshPassRecord;
  static const FieldTable<R> fields = {
      MemberField("segments", &R::segments),       MemberField("nodes", &R::nodes),
      MemberField("status", &R::status),           MemberField("iterations", &R::iterations),
      MemberField("seconds", &R::seconds),         MemberField("cost_J", &R::cost_J),
      MemberField("max_error", &R::max_error),     MemberField("breaks_json", &R::breaks_json),
      MemberField("degrees_json", &R::degrees_json), TextOrNull("start", &R::start),
  };
  return fields;
}

std::vector<MeshPassRecord> MeshPassRecordsOf(const CaseResult& r) {
  std::vector<MeshPassRecord> rows;
  for (const MeshPass& p : r.passes) {
    MeshPassRecord x;
    x.segments = p.mesh.NumSegments();
    x.nodes = p.mesh.NumNodes();
    x.status = ToString(p.status);
    x.iterations = p.iterations;
    x.seconds = p.seconds;
    x.cost_J = p.cost;
    x.max_error = p.errors.empty() ? std::numeric_limits<double>::quiet_NaN() : p.max_error;
    x.breaks_json = nlohmann::json(p.mesh.breaks()).dump();
    x.degrees_json = nlohmann::json(p.mesh.degrees()).dump();
    x.start = p.start;
    rows.push_back(std::move(x));
  }
  return rows;
}

const FieldTable<FlightRecord>& FlightFields() {
  using R = FlightRecord;
  static const FieldTable<R> fields = {
      MemberField("mass_offset", &R::mass_offset),
      MemberField("ld_offset", &R::ld_offset),
      MemberField("density_offset", &R::density_offset),
      MemberField("speed_window_mps", &R::speed_window_mps),
      MemberField("impacted", &R::impacted),
      MemberField("impact_time_s", &R::impact_time_s),
      MemberField("e_pos_m", &R::e_pos_m),
      MemberField("e_speed_mps", &R::e_speed_mps),
      MemberField("downtrack_miss_km", &R::downtrack_miss_km),
      MemberField("crosstrack_miss_km", &R::crosstrack_miss_km),
      MemberField("t_closed_loop_s", &R::t_closed_loop_s),
      MemberField("t_open_loop_s", &R::t_open_loop_s),
      MemberField("dtf_s", &R::dtf_s),
      MemberField("predicted_tf_s", &R::predicted_tf_s),
      MemberField("initial_tf_s", &R::initial_tf_s),
      MemberField("cycles", &R::cycles),
      MemberField("converged_cycles", &R::converged_cycles),
      MemberField("median_solve_s", &R::median_solve_s),
      MemberField("max_solve_s", &R::max_solve_s),
      MemberField("real_time_margin", &R::real_time_margin),
      MemberField("min_q_kpa", &R::min_q_kpa),
      MemberField("max_q_kpa", &R::max_q_kpa),
      MemberField("max_accel_g", &R::max_accel_g),
      MemberField("max_heat_rate_w_m2", &R::max_heat_rate_w_m2),
      MemberField("heat_load_mj_m2", &R::heat_load_mj_m2),
  };
  return fields;
}

FlightRecord FlightRecordOf(const CaseSpec& spec, const GuidanceResult& g) {
  FlightRecord f;
  f.mass_offset = spec.Real("mass_offset");
  f.ld_offset = spec.Real("ld_offset");
  f.density_offset = spec.Real("density_offset");
  f.speed_window_mps = spec.Real("speed_window_mps");
  f.impacted = g.impacted;
  f.impact_time_s = g.impact_time_s;
  f.e_pos_m = g.e_pos_m;
  f.e_speed_mps = g.e_speed_mps;
  f.downtrack_miss_km = g.downtrack_miss_km;
  f.crosstrack_miss_km = g.crosstrack_miss_km;
  f.t_closed_loop_s = g.t_closed_loop_s;
  f.t_open_loop_s = g.t_open_loop_s;
  f.dtf_s = g.dtf_s;
  f.predicted_tf_s = g.predicted_tf_s;
  f.initial_tf_s = g.initial_tf_s;
  f.cycles = static_cast<int>(g.cycles.size());
  f.converged_cycles = g.ConvergedCycles();
  f.median_solve_s = g.MedianSolveSeconds();
  f.max_solve_s = g.MaxSolveSeconds();
  f.real_time_margin = g.RealTimeMargin(spec.Real("guidance_cycle_s"));
  const FlownPathValues& p = g.flown_path;  // in the units of the case keys q_min, Q_max
  const double pa_per_kpa = FindCaseParameter("q_min_kpa")->unit.si_per_unit;
  f.min_q_kpa = p.min_q_pa / pa_per_kpa;
  f.max_q_kpa = p.max_q_pa / pa_per_kpa;
  f.max_accel_g = p.max_accel_mps2 / spec.Parameters().model.g0;
  f.max_heat_rate_w_m2 = p.max_heat_rate_w_m2;
  f.heat_load_mj_m2 = p.heat_load_j_m2 / FindCaseParameter("heat_load_max_mj_m2")->unit.si_per_unit;
  return f;
}

const FieldTable<CycleRecord>& CycleFields() {
  using R = CycleRecord;
  static const FieldTable<R> fields = {
      MemberField("cycle", &R::cycle),
      MemberField("t_s", &R::t_s),
      MemberField("x_m", &R::x_m),
      MemberField("y_m", &R::y_m),
      MemberField("z_m", &R::z_m),
      MemberField("vx_mps", &R::vx_mps),
      MemberField("vy_mps", &R::vy_mps),
      MemberField("vz_mps", &R::vz_mps),
      MemberField("alpha_deg", &R::alpha_deg),
      MemberField("sigma_deg", &R::sigma_deg),
      MemberField("altitude_km", &R::altitude_km),
      MemberField("status", &R::status),
      MemberField("iterations", &R::iterations),
      MemberField("solve_seconds", &R::solve_seconds),
      MemberField("predicted_tf_s", &R::predicted_tf_s),
      MemberField("q_min_relieved", &R::q_min_relieved),
      MemberField("adaptive_fallback", &R::adaptive_fallback),
      MemberField("drag_scale", &R::drag_scale),
      MemberField("lift_scale", &R::lift_scale),
  };
  return fields;
}

std::vector<CycleRecord> CycleRecordsOf(const CavParameters& params, const GuidanceResult& g) {
  constexpr double kDeg = 180.0 / M_PI;
  std::vector<CycleRecord> rows;
  for (const GuidanceCycle& gc : g.cycles) {
    CycleRecord c;
    c.cycle = gc.index;
    c.t_s = gc.t_s;
    c.x_m = gc.state[kX];
    c.y_m = gc.state[kY];
    c.z_m = gc.state[kZ];
    c.vx_mps = gc.state[kVx];
    c.vy_mps = gc.state[kVy];
    c.vz_mps = gc.state[kVz];
    c.alpha_deg = gc.state[kAlpha] * kDeg;
    c.sigma_deg = gc.state[kSigma] * kDeg;
    c.altitude_km = AltitudeM(gc.state, params.model) / 1e3;
    c.status = ToString(gc.status);
    c.iterations = gc.iterations;
    c.solve_seconds = gc.solve_seconds;
    if (gc.status == SolveStatus::kConverged) c.predicted_tf_s = gc.predicted_tf_s;
    c.q_min_relieved = gc.q_min_relieved;
    c.adaptive_fallback = gc.adaptive_fallback;
    c.drag_scale = gc.scales.drag;
    c.lift_scale = gc.scales.lift;
    rows.push_back(std::move(c));
  }
  return rows;
}

}  // namespace cavopt
