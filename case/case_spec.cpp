#include "case/case_spec.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "case/csv_format.hpp"
#include "case/sha256.hpp"

namespace cavopt {

namespace {

// The keys that shape only a guided flight, not its initial plan (PlanHash).
constexpr const char* kFlightKeys[] = {"speed_window_mps", "mass_offset",     "ld_offset",
                                       "density_offset",   "resolve_retries", "guidance_solve_budget_s",
                                       "guidance_cycle_s", "guidance_step_s"};
constexpr double kRad = M_PI / 180.0;

std::vector<ParamInfo> MakeTable() {
  using K = ParamKind;
  const ModelConstants m;
  const CavParameters p;
  const IpoptSolver::Options o;
  const MeshRefinement::Options mr;
  return {
      {"nodes", K::kInteger, int64_t{100}, 4, 400, false, {}, "LGL nodes M = N + 1"},
      {"k1", K::kReal, p.k1, 0, 1e6, false, {}, "weight of the alpha-deviation term (spec §5)"},
      {"k2", K::kReal, p.k2, 0, 1e6, false, {}, "weight of the u_alpha term"},
      {"k3", K::kReal, p.k3, 0, 1e6, false, {}, "weight of the u_sigma term"},
      {"q_min_kpa", K::kReal, p.q_min / 1e3, 0, 1e3, false, {}, "minimum dynamic pressure [kPa]"},
      {"heat_load_max_mj_m2", K::kOptionalReal, std::monostate{}, 0, 1e5, true, {},
       "heat-load limit Q_max [MJ/m^2]; none = unbounded"},
      {"ld_max", K::kOptionalReal, std::monostate{}, 0.1, 10, false, {},
       "(L/D)max by the spec §10 rule (sets cd0 and k_polar); none = the vehicle's"},
      {"mass_kg", K::kReal, m.mass, 1, 1e5, false, {}, "vehicle mass [kg]"},
      {"area_m2", K::kReal, m.area, 1e-3, 100, false, {}, "reference area S [m^2]"},
      {"cd0", K::kReal, m.cd0, 1e-3, 2, false, {}, "zero-lift drag coefficient"},
      {"k_polar", K::kReal, m.k_polar, 1e-3, 10, false, {}, "induced-drag factor K"},
      {"cl_alpha", K::kReal, m.cl_alpha, 1e-2, 20, false, {}, "lift-curve slope [1/rad]"},
      {"rho0_kg_m3", K::kReal, m.rho0, 1e-3, 10, false, {}, "sea-level density [kg/m^3]"},
      {"scale_height_m", K::kReal, m.scale_height, 1e3, 5e4, false, {}, "density scale height [m]"},
      {"accel_max_g", K::kReal, p.accel_max_g, 0, 1e3, true, {}, "load limit [g0]"},
      {"alpha_max_deg", K::kReal, p.alpha_max / kRad, 0, 90, true, {}, "alpha upper bound [deg]"},
      {"u_alpha_max_deg_s", K::kReal, p.u_alpha_max / kRad, 0, 1e3, true, {},
       "|u_alpha| bound [deg/s]"},
      {"u_sigma_max_deg_s", K::kReal, p.u_sigma_max / kRad, 0, 1e3, true, {},
       "|u_sigma| bound [deg/s]"},
      {"speed_f_mps", K::kReal, p.speed_f, 10, 10706.85, false, {}, "terminal speed [m/s]"},
      {"gamma_f_deg", K::kReal, p.gamma_f / kRad, -90, 90, false, {},
       "terminal flight-path angle [deg]"},
      {"tf_max_s", K::kReal, p.tf_max, 0, 1e5, true, {}, "upper bound of tf [s]"},
      {"branch", K::kText, std::string("negative"), 0, 0, false, {"negative", "positive"},
       "mirror optimum branch (spec §11); the thesis flies negative"},
      {"tolerance", K::kReal, o.tolerance, 0, 1, true, {}, "Ipopt tol"},
      {"constraint_tolerance", K::kReal, o.constraint_tolerance, 0, 1, true, {},
       "Ipopt constr_viol_tol (scaled NLP)"},
      {"max_iterations", K::kInteger, int64_t{o.max_iterations}, 0, 1e6, false, {},
       "Ipopt max_iter"},
      {"hessian", K::kText, std::string("exact"), 0, 0, false, {"exact", "limited-memory"},
       "exact Hessian or Ipopt's L-BFGS"},
      {"mu_strategy", K::kText, o.mu_strategy, 0, 0, false, {"adaptive", "monotone"},
       "Ipopt mu_strategy"},
      {"linear_solver", K::kText, o.linear_solver, 0, 0, false, {}, "Ipopt linear_solver"},
      {"verify", K::kBoolean, false, 0, 0, false, {}, "RK4 verification to impact (spec §8)"},
      {"verify_step_s", K::kReal, 0.001, 0, 1, true, {}, "RK4 step h [s] (at most the 1 s sample interval)"},
      // Schema v3: closed-loop guidance (spec §10, Chapter 6).
      {"mode", K::kText, std::string("optimize"), 0, 0, false, {"optimize", "guidance"},
       "optimize: one solve; guidance: fly closed loop, re-solving every cycle", true},
      {"guidance_cycle_s", K::kReal, 10.0, 0, 1000, true, {}, "guidance cycle [s]", true},
      {"guidance_step_s", K::kReal, 1.0, 0, 100, true, {}, "environment RK4 step [s]", true},
      {"speed_window_mps", K::kReal, 0.0, 0, 1000, false, {},
       "re-solves accept V(tf) in V_f -/+ this [m/s] (thesis: 500)", true, "guidance"},
      {"mass_offset", K::kReal, 0.0, -0.5, 0.5, false, {},
       "true mass = (1 + this) x nominal (environment only)", true, "guidance"},
      {"ld_offset", K::kReal, 0.0, -0.5, 0.5, false, {},
       "true lift = (1 + this) x nominal, i.e. L/D (environment only)", true, "guidance"},
      {"density_offset", K::kReal, 0.0, -0.5, 0.5, false, {},
       "true sea-level density = (1 + this) x nominal (environment only)", true, "guidance"},
      {"resolve_retries", K::kInteger, int64_t{0}, 0, 1000, false, {},
       "0: a failed re-solve ends the closed loop (thesis); N: retry next cycle, N times in a row",
       true, "guidance"},
      // Schema v4.
      {"guidance_solve_budget_s", K::kReal, 0.0, 0, 1000, false, {},
       "wall-clock deadline of one re-solve [s] (abandoned past it); 0: one guidance cycle", true,
       "guidance"},
      // Schema v5: the segmented mesh (issue 12).
      {"mesh", K::kText, std::string("fixed"), 0, 0, false, {"fixed", "adaptive"},
       "fixed: `segments` equal LGL segments; adaptive: refined from there to mesh_tolerance",
       true},
      {"segments", K::kInteger, int64_t{1}, 1, 200, false, {},
       "LGL segments sharing the `nodes` (the starting mesh when adaptive); 1 = the thesis's", true},
      {"mesh_tolerance", K::kReal, mr.tolerance, 1e-12, 0.1, false, {},
       "largest estimated relative error per segment (adaptive mesh)", true},
      {"mesh_max_passes", K::kInteger, int64_t{mr.max_passes}, 0, 100, false, {},
       "refinement passes after the first solve (adaptive mesh)", true},
      {"mesh_min_degree", K::kInteger, int64_t{mr.min_degree}, 2, 60, false, {},
       "degree of the segments a split makes (adaptive mesh)", true},
      {"mesh_max_degree", K::kInteger, int64_t{mr.max_degree}, 2, 60, false, {},
       "highest degree before a segment is split (adaptive mesh)", true},
  };
}

std::string KindName(ParamKind k) {
  switch (k) {
    case ParamKind::kReal: return "a number";
    case ParamKind::kOptionalReal: return "a number or \"none\"";
    case ParamKind::kInteger: return "an integer";
    case ParamKind::kBoolean: return "true or false";
    case ParamKind::kText: return "a string";
  }
  return "?";
}

size_t IndexOf(std::string_view name) {
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i].name == name) return i;
  throw std::invalid_argument("no case parameter named '" + std::string(name) + "'");
}
}  // namespace

const std::vector<ParamInfo>& CaseParameterTable() {
  static const std::vector<ParamInfo> table = MakeTable();  // constant data
  return table;
}

const ParamInfo* FindCaseParameter(std::string_view name) {
  for (const ParamInfo& p : CaseParameterTable())
    if (p.name == name) return &p;
  return nullptr;
}

std::string FormatParamValue(const ParamValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "none";
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const int64_t* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", *d);
    return buf;
  }
  return std::get<std::string>(v);
}

bool CheckParamValue(const ParamInfo& info, ParamValue* value, std::string* why) {
  auto fail = [&](const std::string& what) {
    if (why) *why = std::string(info.name) + ": " + what;
    return false;
  };
  if (info.kind == ParamKind::kReal || info.kind == ParamKind::kOptionalReal) {
    if (const int64_t* i = std::get_if<int64_t>(value)) *value = static_cast<double>(*i);
  }
  if (info.kind == ParamKind::kOptionalReal && std::holds_alternative<std::monostate>(*value))
    return true;
  const bool kind_ok =
      ((info.kind == ParamKind::kReal || info.kind == ParamKind::kOptionalReal) &&
       std::holds_alternative<double>(*value)) ||
      (info.kind == ParamKind::kInteger && std::holds_alternative<int64_t>(*value)) ||
      (info.kind == ParamKind::kBoolean && std::holds_alternative<bool>(*value)) ||
      (info.kind == ParamKind::kText && std::holds_alternative<std::string>(*value));
  if (!kind_ok) return fail("must be " + KindName(info.kind));
  if (info.kind == ParamKind::kText) {
    if (info.choices.empty()) return true;
    std::string list;
    for (std::string_view c : info.choices) {
      if (std::get<std::string>(*value) == c) return true;
      list.append(list.empty() ? "" : ", ").append(c);
    }
    return fail("must be one of " + list + " (is \"" + std::get<std::string>(*value) + "\")");
  }
  if (info.kind == ParamKind::kBoolean) return true;
  const double x = info.kind == ParamKind::kInteger ? double(std::get<int64_t>(*value))
                                                    : std::get<double>(*value);
  const bool low_ok = info.min_exclusive ? x > info.min : x >= info.min;
  if (!std::isfinite(x) || !low_ok || x > info.max) {
    std::ostringstream s;
    s << "must lie in " << (info.min_exclusive ? "(" : "[") << info.min << ", " << info.max
      << "] (is " << FormatParamValue(*value) << ")";
    return fail(s.str());
  }
  return true;
}

bool ParseParamValue(const ParamInfo& info, const std::string& text, ParamValue* value,
                     std::string* why) {
  try {
    size_t used = 0;
    switch (info.kind) {
      case ParamKind::kOptionalReal:
        if (text == "none") {
          *value = std::monostate{};
          return true;
        }
        [[fallthrough]];
      case ParamKind::kReal:
        // Decimal only: stod would also take "0x10", "inf" and "nan".
        if (text.find_first_not_of("0123456789+-.eE") != std::string::npos)
          throw std::invalid_argument(text);
        *value = std::stod(text, &used);
        break;
      case ParamKind::kInteger:
        if (text.find_first_not_of("0123456789+-") != std::string::npos)
          throw std::invalid_argument(text);
        *value = static_cast<int64_t>(std::stoll(text, &used));
        break;
      case ParamKind::kBoolean:
        if (text != "true" && text != "false") throw std::invalid_argument(text);
        *value = text == "true";
        used = text.size();
        break;
      case ParamKind::kText:
        *value = text;
        used = text.size();
        break;
    }
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    if (why) *why = std::string(info.name) + ": must be " + KindName(info.kind) + " (is \"" + text + "\")";
    return false;
  }
  return CheckParamValue(info, value, why);
}

StudyKeyUnit StudyKeyOf(CaseParameter p) {
  using C = CaseParameter;
  switch (p) {
    case C::kK1: return {"k1", 1.0};
    case C::kK2: return {"k2", 1.0};
    case C::kK3: return {"k3", 1.0};
    case C::kQMin: return {"q_min_kpa", 1e3};
    case C::kHeatLoadMax: return {"heat_load_max_mj_m2", 1e6};
    case C::kLdMax: return {"ld_max", 1.0};
    case C::kMass: return {"mass_kg", 1.0};
    case C::kArea: return {"area_m2", 1.0};
    case C::kCd0: return {"cd0", 1.0};
    case C::kKPolar: return {"k_polar", 1.0};
    case C::kClAlpha: return {"cl_alpha", 1.0};
    case C::kRho0: return {"rho0_kg_m3", 1.0};
    case C::kScaleHeight: return {"scale_height_m", 1.0};
    case C::kAccelMax: return {"accel_max_g", 1.0};
    case C::kAlphaMax: return {"alpha_max_deg", kRad};
    case C::kUAlphaMax: return {"u_alpha_max_deg_s", kRad};
    case C::kUSigmaMax: return {"u_sigma_max_deg_s", kRad};
    case C::kSpeedF: return {"speed_f_mps", 1.0};
    case C::kGammaF: return {"gamma_f_deg", kRad};
    case C::kTfMax: return {"tf_max_s", 1.0};
    case C::kCount: break;
  }
  return {"?", 1.0};
}

CaseSpec::CaseSpec() {
  for (const ParamInfo& p : CaseParameterTable()) values_.push_back(p.default_value);
}

bool CaseSpec::Set(std::string_view name, ParamValue value, std::string* why) {
  const ParamInfo* info = FindCaseParameter(name);
  if (!info) {
    if (why) *why = std::string(name) + ": unknown parameter";
    return false;
  }
  if (!CheckParamValue(*info, &value, why)) return false;
  values_[IndexOf(name)] = std::move(value);
  return true;
}

const ParamValue& CaseSpec::Get(std::string_view name) const { return values_[IndexOf(name)]; }

bool CaseSpec::IsSet(std::string_view name) const {
  return !std::holds_alternative<std::monostate>(Get(name));
}

double CaseSpec::Real(std::string_view name) const {
  const ParamValue& v = Get(name);
  if (const int64_t* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

int CaseSpec::Nodes() const { return static_cast<int>(std::get<int64_t>(Get("nodes"))); }

CavParameters CaseSpec::Parameters() const {
  CavParameters p = CavParameters::Nominal();
  p.k1 = Real("k1");
  p.k2 = Real("k2");
  p.k3 = Real("k3");
  p.q_min = Real("q_min_kpa") * 1e3;
  if (IsSet("heat_load_max_mj_m2")) p.heat_load_max = Real("heat_load_max_mj_m2") * 1e6;
  p.model.mass = Real("mass_kg");
  p.model.area = Real("area_m2");
  p.model.cd0 = Real("cd0");
  p.model.k_polar = Real("k_polar");
  p.model.cl_alpha = Real("cl_alpha");
  p.model.rho0 = Real("rho0_kg_m3");
  p.model.scale_height = Real("scale_height_m");
  if (IsSet("ld_max")) p.SetLdMax(Real("ld_max"));  // after cd0, k_polar: it overrides them
  p.accel_max_g = Real("accel_max_g");
  p.alpha_max = Real("alpha_max_deg") * kRad;
  p.u_alpha_max = Real("u_alpha_max_deg_s") * kRad;
  p.u_sigma_max = Real("u_sigma_max_deg_s") * kRad;
  p.speed_f = Real("speed_f_mps");
  p.gamma_f = Real("gamma_f_deg") * kRad;
  p.tf_max = Real("tf_max_s");
  p.branch = std::get<std::string>(Get("branch")) == "positive" ? BankBranch::kPositive
                                                                 : BankBranch::kNegative;
  return p;
}

CaseSolver::Options CaseSpec::SolverOptions() const {
  CaseSolver::Options o;
  o.ipopt.tolerance = Real("tolerance");
  o.ipopt.constraint_tolerance = Real("constraint_tolerance");
  o.ipopt.max_iterations = static_cast<int>(std::get<int64_t>(Get("max_iterations")));
  o.ipopt.exact_hessian = std::get<std::string>(Get("hessian")) == "exact";
  o.ipopt.mu_strategy = std::get<std::string>(Get("mu_strategy"));
  o.ipopt.linear_solver = std::get<std::string>(Get("linear_solver"));
  o.verify = std::get<bool>(Get("verify"));
  o.verification.step = Real("verify_step_s");
  o.mesh.kind = Text("mesh") == "adaptive" ? MeshOptions::Kind::kAdaptive : MeshOptions::Kind::kFixed;
  o.mesh.segments = static_cast<int>(std::get<int64_t>(Get("segments")));
  o.mesh.refinement.tolerance = Real("mesh_tolerance");
  o.mesh.refinement.max_passes = static_cast<int>(std::get<int64_t>(Get("mesh_max_passes")));
  o.mesh.refinement.min_degree = static_cast<int>(std::get<int64_t>(Get("mesh_min_degree")));
  o.mesh.refinement.max_degree = static_cast<int>(std::get<int64_t>(Get("mesh_max_degree")));
  return o;
}

const std::string& CaseSpec::Text(std::string_view name) const {
  return std::get<std::string>(Get(name));
}

GuidanceSimulation::Options CaseSpec::GuidanceOptions() const {
  GuidanceSimulation::Options g;
  g.nodes = Nodes();
  g.cycle_s = Real("guidance_cycle_s");
  g.step_s = Real("guidance_step_s");
  g.speed_window_mps = Real("speed_window_mps");
  g.dispersion.mass_scale = 1.0 + Real("mass_offset");
  g.dispersion.lift_scale = 1.0 + Real("ld_offset");
  g.dispersion.density_scale = 1.0 + Real("density_offset");
  g.resolve_retries = static_cast<int>(std::get<int64_t>(Get("resolve_retries")));
  g.max_solve_seconds = Real("guidance_solve_budget_s");
  g.solver = SolverOptions();
  return g;
}

bool CaseSpec::IsValid(std::string* why) const {
  const CaseSpec defaults;
  if (IsSet("ld_max") &&
      (Real("cd0") != defaults.Real("cd0") || Real("k_polar") != defaults.Real("k_polar"))) {
    if (why) *why = "ld_max: sets cd0 and k_polar by the spec §10 rule; do not also set them";
    return false;
  }
  const CavParameters params = Parameters();
  if (params.q_min >= params.EntryDynamicPressure()) {
    std::ostringstream s;
    s << "q_min_kpa: must be below the entry dynamic pressure "
      << params.EntryDynamicPressure() / 1e3 << " kPa (is " << Real("q_min_kpa") << ")";
    if (why) *why = s.str();
    return false;
  }
  std::string inner;
  if (!params.IsValid(&inner)) {
    // Name the user-facing key, not the internal field.
    static const std::vector<std::pair<std::string, std::string>> names = {
        {"heat_load_max", "heat_load_max_mj_m2"},
        {"mass", "mass_kg"},    {"area", "area_m2"},
        {"alpha_f", "alpha_max_deg"}, {"gamma_f", "gamma_f_deg"},
        {"speed_f", "speed_f_mps"}, {"tf_max", "tf_max_s"}};
    for (const auto& [field, key] : names)
      if (inner.rfind(field + ":", 0) == 0) inner = key + inner.substr(field.size());
    if (why) *why = inner;
    return false;
  }
  // A parameter of one job kind only may not leave its default in another.
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i)
    if (!t[i].only_mode.empty() && values_[i] != t[i].default_value &&
        Text("mode") != t[i].only_mode) {
      if (why) *why = std::string(t[i].name) + ": only for mode = \"" + std::string(t[i].only_mode) + "\"";
      return false;
    }
  if (Real("guidance_step_s") > Real("guidance_cycle_s")) {
    if (why) *why = "guidance_step_s: must not exceed guidance_cycle_s";
    return false;
  }
  const int64_t segments = std::get<int64_t>(Get("segments"));
  if (segments > Nodes() - 1) {
    if (why)
      *why = "segments: " + std::to_string(segments) + " segments need at least " +
             std::to_string(segments + 1) + " nodes (nodes is " + std::to_string(Nodes()) + ")";
    return false;
  }
  if (std::get<int64_t>(Get("mesh_min_degree")) > std::get<int64_t>(Get("mesh_max_degree"))) {
    if (why) *why = "mesh_min_degree: must not exceed mesh_max_degree";
    return false;
  }
  const CaseSolver::Options solver = SolverOptions();
  if (!solver.IsValid(&inner)) {
    // The verification's fields under the user's key.
    if (inner.rfind("sample_interval:", 0) == 0 || inner.rfind("step:", 0) == 0) {
      std::ostringstream m;
      m << "verify_step_s: must lie in (0, " << solver.verification.sample_interval
        << "] s, the interval of the stored RK4 samples (is " << Real("verify_step_s") << ")";
      inner = m.str();
    }
    if (why) *why = inner;
    return false;
  }
  return true;
}

std::string CaseSpec::CanonicalText() const {
  std::string s;
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i) {
    const ParamValue& v = values_[i];
    if (t[i].added_later && v == t[i].default_value) continue;
    s += std::string(t[i].name) + "=";
    if (const double* d = std::get_if<double>(&v))
      s += ExactDouble(*d);
    else
      s += FormatParamValue(v);
    s += "\n";
  }
  return s;
}

std::string CaseSpec::Hash() const { return Sha256Hex(CanonicalText()); }

std::string CaseSpec::PlanHash() const {
  const CaseSpec defaults;
  CaseSpec plan = *this;
  std::string why;
  for (const char* k : kFlightKeys) plan.Set(k, defaults.Get(k), &why);
  return plan.Hash();
}

std::string CaseSpec::Label() const {
  const CaseSpec d;
  std::string s;
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i)
    if ((values_[i] != d.values_[i] && t[i].name != "verify" && t[i].name != "verify_step_s") ||
        t[i].name == "nodes")
      s.append(s.empty() ? "" : " ").append(t[i].name).append("=").append(FormatParamValue(values_[i]));
  return s;
}

nlohmann::json CaseSpec::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  const auto& t = CaseParameterTable();
  for (size_t i = 0; i < t.size(); ++i) {
    const std::string key(t[i].name);
    std::visit(
        [&](const auto& x) {
          using X = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<X, std::monostate>)
            j[key] = nullptr;
          else
            j[key] = x;
        },
        values_[i]);
  }
  return j;
}

bool CaseSpec::FromJson(const nlohmann::json& j, CaseSpec* spec, std::string* why) {
  CaseSpec s;
  for (const auto& [key, v] : j.items()) {
    ParamValue value;
    if (v.is_null()) value = std::monostate{};
    else if (v.is_boolean()) value = v.get<bool>();
    else if (v.is_number_integer()) value = v.get<int64_t>();
    else if (v.is_number()) value = v.get<double>();
    else if (v.is_string()) value = v.get<std::string>();
    else {
      if (why) *why = key + ": unsupported JSON value";
      return false;
    }
    if (!s.Set(key, value, why)) return false;
  }
  *spec = std::move(s);
  return true;
}

}  // namespace cavopt
