// The result records, each declared once as a table of named fields: the
// `solution` row of a solved case, the `guidance_run` row of a flight and the
// `guidance_cycle` rows of its re-solves. The same declaration drives the
// store's INSERT and SELECT (results_schema/record_io.hpp), the reader's
// records and `cavopt solve --json`, so a new output is one line here (plus
// the schema migration that adds its column; test
// tests/results_schema/record_io_test.cpp checks that every declared field
// is a column of the schema). Per-node and per-sample tables are declared by
// their column lists in core/derived_outputs.hpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <type_traits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "case/case_spec.hpp"
#include "core/case_solver.hpp"
#include "core/guidance_simulation.hpp"

namespace cavopt {

/// One stored value: NULL, INTEGER, REAL or TEXT.
using FieldValue = std::variant<std::monostate, int64_t, double, std::string>;

/// One field of a record: its column (and JSON key) name, unit in the name.
template <class Record>
struct Field {
  std::string name;
  std::function<FieldValue(const Record&)> get;
  std::function<void(Record*, const FieldValue&)> set;
  bool in_json = true;  // part of `cavopt solve --json`
};
template <class Record>
using FieldTable = std::vector<Field<Record>>;

/// A `solution` row: how the solve of a case ended and its figures (SI, degrees).
struct SolutionRecord {
  bool converged = false;
  std::string status, ipopt_status, seed;
  SolutionMetrics metrics;
  int iterations = 0, total_iterations = 0;
  double solve_seconds = 0, total_seconds = 0, objective = 0;
  double max_violation = 0, scaled_violation = 0, dual_infeasibility = 0;
  std::optional<double> e_pos_m, e_speed_mps, impact_time_s;  // with verification
  std::optional<bool> impacted;
  std::string stages_json;  // the continuation record (JSON text)
  // The final mesh (schema v5).
  int segments = 1;
  bool zero_mode = false;
  double mesh_max_error = 0;
  bool mesh_tolerance_met = true;
  int mesh_passes = 1;
  int mesh_nodes = 0;
  // The certificate (schema v8, issue 15); NULL without one.
  std::optional<bool> certified;
  std::string certificate;  // the verdict: "pass" or "fail: ..." ("" = none)
  std::optional<double> hamiltonian_spread, hamiltonian_deviation, hamiltonian_scale_per_s;
  std::optional<double> transversality_sigma_f, transversality_v_f, transversality_initial;
  std::optional<double> breakpoint_jump;
  // The factorization (schema v10, issue 32): "" / NULL before v10.
  std::string linear_solver;
  std::optional<int> factorizations;
  std::optional<double> factorization_seconds;
  int fallbacks = 0;
  std::string fallback_reason, watchdog_reason;  // "" = none (NULL)
};
const FieldTable<SolutionRecord>& SolutionFields();
SolutionRecord SolutionRecordOf(const CaseResult& result);

/// The factorization's figures of a solve (schema v10), as the `solution`
/// and `attempt` rows hold them: what SolutionRecordOf puts in its
/// linear_solver ... watchdog_reason, without building the rest.
struct FactorizationRecord {
  std::string linear_solver;
  std::optional<int> factorizations;  // ours only: MUMPS's are not counted
  std::optional<double> factorization_seconds;
  int fallbacks = 0;
  std::string fallback_reason, watchdog_reason;  // "" = none (NULL)
};
FactorizationRecord FactorizationRecordOf(const CaseResult& result);

/// A `mesh_segment` row: one segment of a solution's final mesh (the
/// segment number is the row's index).
struct SegmentRecord {
  double break_start = 0, break_end = 0, t_start_s = 0, t_end_s = 0;
  int degree = 0, first_node = 0;
  double max_error = 0;
};
const FieldTable<SegmentRecord>& SegmentFields();
std::vector<SegmentRecord> SegmentRecordsOf(const CaseResult& result);
/// The mesh the records describe (throws std::invalid_argument if they do not make one).
Mesh MeshOf(const std::vector<SegmentRecord>& segments, bool zero_mode);

/// A `mesh_pass` row: one solve of the refinement loop (the pass number is
/// the row's index).
struct MeshPassRecord {
  int segments = 0, nodes = 0;
  std::string status;
  int iterations = 0;
  double seconds = 0, cost_J = 0, max_error = 0;
  std::string breaks_json, degrees_json;
  std::string start;  // schema v11: "" (NULL) = from the pass before; else how it started
};
const FieldTable<MeshPassRecord>& MeshPassFields();
std::vector<MeshPassRecord> MeshPassRecordsOf(const CaseResult& result);

/// A `solution_sensitivity` row: dJ/dp for one case parameter, under its
/// study-file name and per unit of it (dJ/dq_min per kPa for q_min_kpa).
struct SensitivityRecord {
  std::string parameter;
  double dj_dp = 0;
  int active = 0;             // constraints of this bound that hold
  double multiplier_sum = 0;  // their share of dj_dp
};
const FieldTable<SensitivityRecord>& SensitivityFields();
std::vector<SensitivityRecord> SensitivityRecordsOf(const CaseResult& result);

/// A `guidance_run` row: how a closed-loop flight ended (SI; NULL reads as NaN).
struct FlightRecord {
  double mass_offset = 0, ld_offset = 0, density_offset = 0, speed_window_mps = 0;
  bool impacted = false;
  double impact_time_s = 0, e_pos_m = 0, e_speed_mps = 0;
  double downtrack_miss_km = 0, crosstrack_miss_km = 0;
  double t_closed_loop_s = 0, t_open_loop_s = 0, dtf_s = 0;
  double predicted_tf_s = 0, initial_tf_s = 0;
  int cycles = 0, converged_cycles = 0;
  double median_solve_s = 0, max_solve_s = 0, real_time_margin = 0;
  // The path constraints flown, true environment (schema v15; NaN before).
  double min_q_kpa = 0, max_q_kpa = 0, max_accel_g = 0, max_heat_rate_w_m2 = 0;
  double heat_load_mj_m2 = 0;
};
const FieldTable<FlightRecord>& FlightFields();
FlightRecord FlightRecordOf(const CaseSpec& spec, const GuidanceResult& result);

/// A `guidance_cycle` row: one re-solve (its true state in SI, angles in degrees).
struct CycleRecord {
  int cycle = 0;
  double t_s = 0, x_m = 0, y_m = 0, z_m = 0, vx_mps = 0, vy_mps = 0, vz_mps = 0;
  double alpha_deg = 0, sigma_deg = 0, altitude_km = 0;
  std::string status;
  int iterations = 0;
  double solve_seconds = 0;
  std::optional<double> predicted_tf_s;  // only for a converged re-solve
  bool q_min_relieved = false;           // its fallback relieved q_min (schema v14)
  bool adaptive_fallback = false;        // monotone, then the adaptive barrier (schema v14)
  double drag_scale = 1, lift_scale = 1;  // the sensed scales it planned with (schema v17)
};
const FieldTable<CycleRecord>& CycleFields();
std::vector<CycleRecord> CycleRecordsOf(const CavParameters& params, const GuidanceResult& result);

/// A field bound to a member (bool, int, double, string, optional double,
/// bool or int); `path` reaches a nested member (SolutionRecord::metrics).
template <class Record, class T>
Field<Record> MemberField(std::string name, T Record::*member, bool in_json = true);
template <class Record, class Sub, class T>
Field<Record> MemberField(std::string name, Sub Record::*path, T Sub::*member,
                          bool in_json = true);

// ---- implementation of the member-field helpers ----
namespace record_detail {
template <class T>
FieldValue ToField(const T& v) {
  if constexpr (std::is_same_v<T, bool>) return int64_t{v ? 1 : 0};
  else if constexpr (std::is_integral_v<T>) return static_cast<int64_t>(v);
  else if constexpr (std::is_same_v<T, double>) return v;
  else if constexpr (std::is_same_v<T, std::string>) return v;
  else if constexpr (std::is_same_v<T, std::optional<double>> ||
                     std::is_same_v<T, std::optional<bool>> ||
                     std::is_same_v<T, std::optional<int>>) {
    if (!v) return std::monostate{};
    return ToField(*v);
  }
}
/// NULL reads as NaN for doubles, 0 for integers, "" for text, empty for optionals.
template <class T>
void FromField(const FieldValue& f, T* out) {
  const auto number = [&]() -> double {
    if (const int64_t* i = std::get_if<int64_t>(&f)) return static_cast<double>(*i);
    if (const double* d = std::get_if<double>(&f)) return *d;
    return std::numeric_limits<double>::quiet_NaN();
  };
  if constexpr (std::is_same_v<T, bool>) *out = std::holds_alternative<int64_t>(f) && std::get<int64_t>(f) != 0;
  else if constexpr (std::is_integral_v<T>) {
    const double x = number();
    *out = std::isnan(x) ? T{0} : static_cast<T>(x);
  } else if constexpr (std::is_same_v<T, double>) *out = number();
  else if constexpr (std::is_same_v<T, std::string>)
    *out = std::holds_alternative<std::string>(f) ? std::get<std::string>(f) : std::string();
  else if constexpr (std::is_same_v<T, std::optional<double>>) {
    if (std::holds_alternative<std::monostate>(f)) *out = std::nullopt;
    else *out = number();
  } else if constexpr (std::is_same_v<T, std::optional<bool>>) {
    if (std::holds_alternative<std::monostate>(f)) *out = std::nullopt;
    else *out = number() != 0.0;
  } else if constexpr (std::is_same_v<T, std::optional<int>>) {
    if (std::holds_alternative<std::monostate>(f)) *out = std::nullopt;
    else *out = static_cast<int>(number());
  }
}
}  // namespace record_detail

template <class Record, class T>
Field<Record> MemberField(std::string name, T Record::*member, bool in_json) {
  return {std::move(name),
          [member](const Record& r) { return record_detail::ToField(r.*member); },
          [member](Record* r, const FieldValue& f) { record_detail::FromField(f, &(r->*member)); },
          in_json};
}
template <class Record, class Sub, class T>
Field<Record> MemberField(std::string name, Sub Record::*path, T Sub::*member, bool in_json) {
  return {std::move(name),
          [path, member](const Record& r) { return record_detail::ToField(r.*path.*member); },
          [path, member](Record* r, const FieldValue& f) {
            record_detail::FromField(f, &((r->*path).*member));
          },
          in_json};
}

}  // namespace cavopt
