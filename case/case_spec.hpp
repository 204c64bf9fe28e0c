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
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/boundary_geometry.hpp"
#include "core/case_solver.hpp"
#include "core/cost_sensitivity.hpp"
#include "core/guidance_simulation.hpp"

namespace cavopt {

enum class ParamKind { kReal, kOptionalReal, kInteger, kBoolean, kText };

/// A parameter value; monostate means "not set" (only for kOptionalReal).
using ParamValue = std::variant<std::monostate, bool, int64_t, double, std::string>;

/// A key's unit: how the name spells it, how a label shows it, and how many
/// SI units one unit of the key is (value in SI = key value x si_per_unit).
/// The one place a unit factor is written (tests/architecture/layering_test.sh).
struct ParamUnit {
  std::string_view suffix;    // "_kpa" of q_min_kpa; empty when the name has none
  std::string_view text;      // "kPa"; empty: dimensionless or a count
  double si_per_unit = 1.0;   // 1e3 for kPa
};

/// What a parameter is to the problem. The seed planner measures distances
/// between cases along every numeric parameter but the solver's.
enum class ParamRole { kMesh, kWeight, kBound, kVehicle, kTerminal, kBranch, kSolver, kJobKind, kGuidance };

/// One user-facing parameter: one row of the case table.
struct ParamInfo {
  std::string_view name;   // study-file key, CLI flag, job and CSV column, unit in the name
  ParamKind kind;
  ParamValue default_value;
  double min = 0, max = 0;            // inclusive range of numbers
  bool min_exclusive = false;         // (min, max] instead of [min, max]
  std::vector<std::string_view> choices = {};  // allowed texts (kText)
  ParamUnit unit = {};
  ParamRole role = ParamRole::kSolver;
  /// The model parameter the key sets (in SI, by `unit`), whose cost
  /// sensitivity is stored under the key's name; none for the solver's,
  /// the mesh's and the flight's keys.
  std::optional<CaseParameter> model = std::nullopt;
  /// The expected sign of dJ/d(value) (trend checks): +1 weights and floors
  /// cost, -1 ceilings and a better vehicle help, 0 no expectation.
  int trend = 0;
  double distance_weight = 1.0;       // of its axis in the seed planner's distance
  bool in_csv = false;                // a case column of every long-format CSV row
  std::string_view help = {};
  /// Parameters added after the first schema leave the identity text when
  /// at their default, so the cases stored before keep their hashes.
  bool added_later = false;
  /// Non-empty: the parameter belongs to that job kind (`mode`) and must stay
  /// at its default in any other.
  std::string_view only_mode = {};
  /// A parameter added later whose default is not what the program did
  /// before it existed (a new behaviour by default): that earlier value.
  /// In its job kind (only_mode) it, not the default, is what leaves the
  /// identity text and what a stored case without the key is read as, so
  /// the cases stored before keep their hashes and say how they were run,
  /// and a case at the new default is a new case.
  std::optional<ParamValue> stored_before = std::nullopt;
};

/// Every case parameter, in the canonical order (the order of the hash text
/// and of the `job` table's columns).
const std::vector<ParamInfo>& CaseParameterTable();
/// nullptr if no parameter has this name.
const ParamInfo* FindCaseParameter(std::string_view name);

/// The row whose model parameter is `p` (every CaseParameter has one).
const ParamInfo& CaseParameterOf(CaseParameter p);
/// "q min [kPa]": the name without its unit suffix, and the unit's text.
std::string ParamLabel(const ParamInfo& info);
/// The user's key for a field CavParameters::IsValid names ("mass" ->
/// "mass_kg"); the field itself if no key sets it.
std::string KeyOfModelField(std::string_view field);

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
  /// The target the case flies to (an unset key: the spec target's value).
  TargetPoint Target() const;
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
  /// The identity of the problem a case poses, whatever it is solved on or
  /// with: Hash() with every mesh and solver key (ParamRole kMesh, kSolver)
  /// at its default. Equal ProblemHash, the same optimal control problem
  /// (issue 34: a solution on one mesh is a start on another).
  std::string ProblemHash() const;
  /// One-line description of the parameters that differ from the defaults.
  std::string Label() const;

  nlohmann::json ToJson() const;  // {name: value}, null for unset optionals
  static bool FromJson(const nlohmann::json& j, CaseSpec* spec, std::string* why);

  const std::vector<ParamValue>& values() const { return values_; }

 private:
  void ApplyEnds(CavParameters* p) const;
  std::vector<ParamValue> values_;  // in CaseParameterTable() order
};

/// The starting mesh of an adaptive case that names neither its node count
/// nor its segments (issue 32 item 6): 81 nodes in 10 segments, the start the
/// benchmarks show fastest (BM_MeshColdNominalAdaptive, the README's
/// command: 4.4 s against 15.3 s from one global segment of 100 nodes, the
/// fixed mesh's defaults, whose dense front costs ~95 ms an iteration).
inline constexpr int kAdaptiveStartNodes = 81;
inline constexpr int kAdaptiveStartSegments = 10;

/// Which of a case's keys its user gave (in a study file's base or sweep
/// block, or as CLI flags): the defaults that depend on the mesh apply only
/// to the keys not given.
struct KeysGiven {
  bool mesh_size = false;      // nodes or segments
  bool linear_solver = false;
  /// Notes that `key` was given.
  void Note(std::string_view key);
};

/// The defaults that depend on the mesh, set in the spec so that they are
/// part of the case's identity like any other value:
/// * an adaptive case that chose no mesh size starts from
///   kAdaptiveStartNodes in kAdaptiveStartSegments (issue 32 item 6);
/// * a case on a segmented or adaptive mesh that chose no linear solver uses
///   ours (kKktLinearSolver, issue 32): the cold nominal on an adaptive
///   mesh 1.68 s against 2.26 s with MUMPS, the same J
///   (BM_MeshColdNominalAdaptive); studies/thesis_adaptive.toml 116.7 s
///   against 197.2 s; a guidance re-solve on 10 segments 14.6 ms against
///   182 ms. A case on one global
///   segment keeps MUMPS: there ours factorizes one dense front no faster
///   (a guidance re-solve on 51 nodes 199 ms against 55 ms), and the
///   thesis study with ours ends 6 cases above their best known J.
void ApplyMeshDependentDefaults(const KeysGiven& given, CaseSpec* spec);

}  // namespace cavopt
