// A case as users name it: every case parameter and result-affecting solver
// option under one user-facing name that carries its unit (q_min_kpa,
// heat_load_max_mj_m2, nodes, k1, ...). Study files, `cavopt solve` flags and
// the columns of the results store's `job` table all use these names, so the
// table below is the single place a new parameter is added.
//
//   CaseSpec spec;                                // the spec's nominal case
//   spec.Set("q_min_kpa", 23.94, &why);
//   CaseResult r = SolveCase(spec.SolverOptions(), spec.Parameters(), spec.Nodes());
//
// This layer knows names, ranges, identity and serialization; the numerical
// core below it knows none of them.
//   spec.Hash();                                  // the case's stable identity
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/case_solver.hpp"
#include "core/guidance_simulation.hpp"

namespace cavopt {

enum class ParamKind { kReal, kOptionalReal, kInteger, kBoolean, kText };

/// A parameter value; monostate means "not set" (only for kOptionalReal).
using ParamValue = std::variant<std::monostate, bool, int64_t, double, std::string>;

/// One user-facing parameter.
struct ParamInfo {
  std::string_view name;   // study-file key and job column, unit in the name
  ParamKind kind;
  ParamValue default_value;
  double min = 0, max = 0;            // inclusive range of numbers
  bool min_exclusive = false;         // (min, max] instead of [min, max]
  std::vector<std::string_view> choices;  // allowed texts (kText)
  std::string_view help;
  /// Parameters added after the first schema leave the identity text when
  /// at their default, so the cases stored before keep their hashes.
  bool added_later = false;
  /// Non-empty: the parameter belongs to that job kind (`mode`) and must stay
  /// at its default in any other.
  std::string_view only_mode = {};
};

/// Every case parameter, in the canonical order (the order of the hash text
/// and of the `job` table's columns).
const std::vector<ParamInfo>& CaseParameterTable();
/// nullptr if no parameter has this name.
const ParamInfo* FindCaseParameter(std::string_view name);

/// The study-file key of a parameter a sensitivity is given for
/// (core/cost_sensitivity.hpp), and how many SI units one unit of that key is
/// (1e3 for q_min_kpa): dJ per key unit = dJ per SI unit x si_per_unit.
struct StudyKeyUnit {
  const char* name;
  double si_per_unit;
};
StudyKeyUnit StudyKeyOf(CaseParameter p);

/// Human-readable value, as a study file would write it ("none" if unset).
std::string FormatParamValue(const ParamValue& v);
/// Parses text (a CLI flag's value) as a value of the parameter's kind.
bool ParseParamValue(const ParamInfo& info, const std::string& text, ParamValue* value,
                     std::string* why);
/// Checks kind and range; integers are accepted for reals.
bool CheckParamValue(const ParamInfo& info, ParamValue* value, std::string* why);

class CaseSpec {
 public:
  CaseSpec();  // every parameter at its default: the spec's nominal case

  /// Sets one parameter; false, with why, for an unknown name, a value of the
  /// wrong kind or out of range.
  bool Set(std::string_view name, ParamValue value, std::string* why);
  const ParamValue& Get(std::string_view name) const;
  double Real(std::string_view name) const;  // kReal or set kOptionalReal
  bool IsSet(std::string_view name) const;   // false for an unset optional

  int Nodes() const;
  CavParameters Parameters() const;
  CaseSolver::Options SolverOptions() const;
  /// A text parameter's value (`mode`, `branch`, ...). The job kind of a
  /// case is its `mode` (sweep/job_kind.hpp).
  const std::string& Text(std::string_view name) const;
  /// The closed-loop flight of the case (mode = "guidance").
  GuidanceSimulation::Options GuidanceOptions() const;
  /// Cross-parameter checks (entry q above q_min, ld_max with cd0/k_polar, ...).
  bool IsValid(std::string* why) const;

  /// "name=value\n" for every parameter in table order (those added later
  /// only when not at their default), doubles with 17 significant digits:
  /// equal texts mean equal cases.
  std::string CanonicalText() const;
  std::string Hash() const;  // SHA-256 hex of CanonicalText()
  /// The identity of a guidance job's initial plan: Hash() with the keys
  /// that shape only the flight (dispersions, V_f window, cycle, step,
  /// budget, retries) at their defaults. Equal PlanHash, equal plan.
  std::string PlanHash() const;
  /// One-line description of the parameters that differ from the defaults.
  std::string Label() const;

  nlohmann::json ToJson() const;  // {name: value}, null for unset optionals
  static bool FromJson(const nlohmann::json& j, CaseSpec* spec, std::string* why);

  const std::vector<ParamValue>& values() const { return values_; }

 private:
  std::vector<ParamValue> values_;  // in CaseParameterTable() order
};

}  // namespace cavopt
