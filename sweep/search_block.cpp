#include "sweep/search_block.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "sweep/job_kind.hpp"
#include "sweep/start_kind.hpp"

namespace cavopt {

using study_toml::Context;
using study_toml::Ordered;
using study_toml::SplitWhy;

namespace {

bool AsNumber(const toml::value& v, double* out) {
  if (v.is_integer()) *out = double(v.as_integer());
  else if (v.is_floating()) *out = v.as_floating();
  else return false;
  return true;
}

// A block's parse: its values, and whether all of them were good.
struct BlockParse {
  const Context& cx;
  const toml::value& block;
  std::string table = "search";  // the block's table, as keys are named
  bool ok = true;
  void Error(const toml::value& at, const std::string& key, const std::string& m) {
    cx.Error(at, table + "." + key, m);
    ok = false;
  }
  bool Number(const toml::value& v, const std::string& key, double* out) {
    if (AsNumber(v, out) && std::isfinite(*out)) return true;
    Error(v, key, "must be a number");
    return false;
  }
  bool Integer(const toml::value& v, const std::string& key, int* out) {
    if (v.is_integer() && v.as_integer() >= 0 && v.as_integer() <= 100000) {
      *out = static_cast<int>(v.as_integer());
      return true;
    }
    Error(v, key, "must be a whole number");
    return false;
  }
  bool Boolean(const toml::value& v, const std::string& key, bool* out) {
    if (v.is_boolean()) {
      *out = v.as_boolean();
      return true;
    }
    Error(v, key, "must be true or false");
    return false;
  }
  bool Text(const toml::value& v, const std::string& key, std::string* out) {
    if (v.is_string()) {
      *out = v.as_string();
      return true;
    }
    Error(v, key, "must be a text");
    return false;
  }
};

bool IsSearchName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

// A variable's table { min, max, start, tolerance } for case parameter `key`.
bool ParseVariable(BlockParse& p, const std::string& field, const std::string& key,
                   const toml::value& v, design::SearchVariable* out) {
  const std::string at = field + "." + key;
  const ParamInfo* info = FindCaseParameter(key);
  if (!info) {
    p.Error(v, at, "no case parameter has this name");
    return false;
  }
  if (info->kind != ParamKind::kReal && info->kind != ParamKind::kOptionalReal) {
    p.Error(v, at, "only real-valued parameters can be searched (sweep the others)");
    return false;
  }
  if (!v.is_table()) {
    p.Error(v, at, "must be a table { min = ..., max = ... }");
    return false;
  }
  out->name = key;
  bool have_min = false, have_max = false;
  for (const auto& [k, x] : Ordered(v)) {
    double d = 0;
    if (k != "min" && k != "max" && k != "start" && k != "tolerance") {
      p.Error(*x, at + "." + k, "unknown key (min, max, start, tolerance)");
      continue;
    }
    // A bad end is reported once, as itself (not again as a missing one).
    have_min = have_min || k == "min";
    have_max = have_max || k == "max";
    if (!p.Number(*x, at + "." + k, &d)) continue;
    if (k == "min" || k == "max" || k == "start") {
      // Each end and the start a value the parameter takes.
      ParamValue value = d;
      std::string why;
      if (!CheckParamValue(*info, &value, &why)) {
        p.Error(*x, at + "." + k, "outside the parameter's range: " + SplitWhy(why).second);
        continue;
      }
    }
    if (k == "min") out->min = d;
    if (k == "max") out->max = d;
    if (k == "start") out->start = d;
    if (k == "tolerance") out->tolerance = d;
  }
  if (!have_min || !have_max) {
    p.Error(v, at, "needs min and max");
    return false;
  }
  if (!p.ok) return false;
  std::string why;
  if (!out->IsValid(&why)) {
    p.Error(v, field + "." + SplitWhy(why).first, SplitWhy(why).second);
    return false;
  }
  return true;
}

// A table of exactly one parameter (over, searched), or false after reporting.
const std::pair<std::string, const toml::value*>* OneEntry(
    BlockParse& p, const std::string& field, const toml::value& v,
    std::vector<std::pair<std::string, const toml::value*>>* entries) {
  if (!v.is_table() || v.as_table().size() != 1) {
    p.Error(v, field, "must be a table of one case parameter");
    return nullptr;
  }
  *entries = Ordered(v);
  return &entries->front();
}

// The keys both kinds share; true if `k` was one of them.
bool CommonKey(BlockParse& p, const std::string& k, const toml::value& x, StudySearch* s,
               std::vector<std::pair<std::string, const toml::value*>>* fixed) {
  if (k == "name") {
    if (p.Text(x, k, &s->name) && !IsSearchName(s->name))
      p.Error(x, k, "must be 1-64 letters, digits, _ or -");
  } else if (k == "kind") {
    // read before the block's other keys
  } else if (k == "extra_starts") {
    if (!x.is_array()) {
      p.Error(x, k, "must be a list of start names");
      return true;
    }
    for (const toml::value& e : x.as_array()) {
      std::string name;
      if (!p.Text(e, k, &name)) continue;
      const std::optional<Start> start = StartFromString(name);
      if (!start || start->kind == StartKind::kPlanned || start->kind == StartKind::kPolish ||
          start->kind == StartKind::kImported)
        p.Error(e, k, "\"" + name + "\" is no extra start (guess, bank_low, bank_high, reversal_early,"
                      " reversal_late)");
      else s->extra_starts.push_back(name);
    }
  } else if (k == "fixed") {
    if (!x.is_table()) p.Error(x, k, "must be a table of case parameters");
    else *fixed = Ordered(x);
  } else {
    return false;
  }
  return true;
}

void ParseOptimizeKey(BlockParse& p, const std::string& k, const toml::value& x,
                      design::OptimizeSearch* o, bool* have_objective) {
  if (k == "algorithm") {
    if (p.Text(x, k, &o->algorithm) && !design::IsNloptAlgorithm(o->algorithm))
      p.Error(x, k, "NLopt has no algorithm \"" + o->algorithm + "\" (LD_SLSQP, LD_MMA, LD_CCSAQ,"
                    " LN_COBYLA, LN_BOBYQA, ...)");
  } else if (k == "minimize" || k == "maximize") {
    if (*have_objective) p.Error(x, k, "a search has one objective (minimize or maximize)");
    if (p.Text(x, k, &o->objective)) o->maximize = k == "maximize";
    *have_objective = true;
  } else if (k == "variables") {
    if (!x.is_table() || x.as_table().empty()) {
      p.Error(x, k, "must be a table of case parameters, each { min = ..., max = ... }");
      return;
    }
    for (const auto& [name, v] : Ordered(x)) {
      design::SearchVariable var;
      if (ParseVariable(p, k, name, *v, &var)) o->variables.push_back(var);
    }
  } else if (k == "constraints") {
    if (!x.is_array()) {
      p.Error(x, k, "must be a list of texts such as \"J <= 0.01\"");
      return;
    }
    for (const toml::value& c : x.as_array()) {
      std::string text, why;
      design::OutputConstraint oc;
      if (!p.Text(c, k, &text)) continue;
      if (!design::OutputConstraint::Parse(text, &oc, &why)) p.Error(c, k, why);
      else o->constraints.push_back(oc);
    }
  } else if (k == "max_evaluations") {
    p.Integer(x, k, &o->max_evaluations);
  } else if (k == "f_tolerance") {
    p.Number(x, k, &o->f_tolerance);
  } else if (k == "constraint_tolerance") {
    p.Number(x, k, &o->constraint_tolerance);
  } else if (k == "difference_step") {
    p.Number(x, k, &o->difference_step);
  } else {
    p.Error(x, k, "unknown key of an optimize search (name, kind, algorithm, minimize, maximize,"
                  " variables, constraints, max_evaluations, f_tolerance, constraint_tolerance,"
                  " difference_step, extra_starts, fixed)");
  }
}

void ParseFrontierKey(BlockParse& p, const std::string& k, const toml::value& x,
                      design::FrontierSearch* f) {
  std::vector<std::pair<std::string, const toml::value*>> entries;
  if (k == "over") {
    const auto* e = OneEntry(p, k, x, &entries);
    if (!e) return;
    const ParamInfo* info = FindCaseParameter(e->first);
    if (!info || (info->kind != ParamKind::kReal && info->kind != ParamKind::kOptionalReal)) {
      p.Error(*e->second, k + "." + e->first, "must be a real-valued case parameter");
      return;
    }
    if (!e->second->is_array() || e->second->as_array().empty()) {
      p.Error(*e->second, k + "." + e->first, "must be a list of values");
      return;
    }
    f->swept = e->first;
    for (const toml::value& v : e->second->as_array()) {
      double d = 0;
      if (!p.Number(v, k + "." + e->first, &d)) continue;
      ParamValue value = d;
      std::string why;
      if (!CheckParamValue(*info, &value, &why))
        p.Error(v, k + "." + e->first, "outside the parameter's range: " + SplitWhy(why).second);
      else f->values.push_back(d);
    }
  } else if (k == "searched") {
    const auto* e = OneEntry(p, k, x, &entries);
    if (e) ParseVariable(p, k, e->first, *e->second, &f->searched);
  } else if (k == "feasible") {
    std::string side;
    if (p.Text(x, k, &side)) {
      if (side != "above" && side != "below") p.Error(x, k, "must be \"above\" or \"below\"");
      f->feasible_above = side == "above";
    }
  } else if (k == "max_evaluations") {
    p.Integer(x, k, &f->max_evaluations);
  } else {
    p.Error(x, k, "unknown key of a frontier (name, kind, over, searched, feasible,"
                  " max_evaluations, extra_starts, fixed)");
  }
}

void ParseAdaptiveKey(BlockParse& p, const std::string& k, const toml::value& x, design::AdaptiveSweep* a) {
  std::vector<std::pair<std::string, const toml::value*>> entries;
  if (k == "parameter") {
    const auto* e = OneEntry(p, k, x, &entries);
    if (!e || !ParseVariable(p, k, e->first, *e->second, &a->parameter)) return;
    if (a->parameter.start || a->parameter.tolerance)
      p.Error(*e->second, k + "." + e->first, "takes min and max only (the sweep's tolerance and resolution"
                                              " are keys of the block)");
  } else if (k == "scale") {
    std::string scale;
    if (p.Text(x, k, &scale)) {
      if (scale != "linear" && scale != "log") p.Error(x, k, "must be \"linear\" or \"log\"");
      a->log_scale = scale == "log";
    }
  } else if (k == "start_points") {
    p.Integer(x, k, &a->start_points);
  } else if (k == "max_evaluations") {
    p.Integer(x, k, &a->max_evaluations);
  } else if (k == "tolerance") {
    p.Number(x, k, &a->tolerance);
  } else if (k == "absolute_tolerance") {
    p.Number(x, k, &a->absolute_tolerance);
  } else if (k == "resolution") {
    double d = 0;
    if (p.Number(x, k, &d)) a->resolution = d;
  } else if (k == "bounds") {
    const std::vector<std::string>& known = InequalityBounds();
    std::string names;
    for (const std::string& b : known) names += (names.empty() ? "" : ", ") + b;
    if (!x.is_array() || x.as_array().empty()) {
      p.Error(x, k, "must be a list of bounds (" + names + ")");
      return;
    }
    a->bounds.clear();
    for (const toml::value& e : x.as_array()) {
      std::string name;
      if (!p.Text(e, k, &name)) continue;
      if (std::find(known.begin(), known.end(), name) == known.end())
        p.Error(e, k, "\"" + name + "\" is no bound of the case (" + names + ")");
      else if (std::find(a->bounds.begin(), a->bounds.end(), name) == a->bounds.end()) a->bounds.push_back(name);
    }
  } else {
    p.Error(x, k, "unknown key of an adaptive sweep (name, kind, parameter, scale, start_points, tolerance,"
                  " absolute_tolerance, resolution, bounds, max_evaluations, extra_starts, fixed)");
  }
}

// A footprint block's own keys (study_search.hpp): its rays and ranges.
struct FootprintKeys {
  std::vector<double> azimuths;
  double min = NAN, max = NAN, tolerance = NAN;
  std::optional<double> reference;
  int max_evaluations = 20;
  // How the rays are probed (issue 37; off by default, as studies/footprint.toml ran).
  bool start_on_seed_mesh = false, retry_failed_end = false;
  std::optional<double> march_step;  // km
};

void ParseFootprintKey(BlockParse& p, const std::string& k, const toml::value& x, FootprintKeys* f) {
  if (k == "azimuths_deg") {
    if (!x.is_array() || x.as_array().empty()) {
      p.Error(x, k, "must be a list of bearings from the entry heading [deg]");
      return;
    }
    for (const toml::value& v : x.as_array()) {
      double d = 0;
      if (!p.Number(v, k, &d)) continue;
      if (!(d > -180 && d <= 180)) p.Error(v, k, "each bearing must lie in (-180, 180] deg");
      else if (std::count(f->azimuths.begin(), f->azimuths.end(), d)) p.Error(v, k, "a bearing given twice");
      else f->azimuths.push_back(d);
    }
  } else if (k == "range_km") {
    if (!x.is_table()) {
      p.Error(x, k, "must be a table { min = ..., max = ..., tolerance = ... } [km]");
      return;
    }
    for (const auto& [key, v] : Ordered(x)) {
      double d = 0;
      if (key != "min" && key != "max" && key != "tolerance") p.Error(*v, k + "." + key, "unknown key (min, max, tolerance)");
      else if (p.Number(*v, k + "." + key, &d)) (key == "min" ? f->min : key == "max" ? f->max : f->tolerance) = d;
    }
  } else if (k == "reference_km") {
    double d = 0;
    if (p.Number(x, k, &d)) f->reference = d;
  } else if (k == "max_evaluations") {
    p.Integer(x, k, &f->max_evaluations);
  } else if (k == "start_on_seed_mesh") {
    p.Boolean(x, k, &f->start_on_seed_mesh);
  } else if (k == "retry_failed_end") {
    p.Boolean(x, k, &f->retry_failed_end);
  } else if (k == "march_step_km") {
    double d = 0;
    if (!p.Number(x, k, &d)) return;
    if (d > 0) f->march_step = d;
    else p.Error(x, k, "must be > 0 [km]");
  } else {
    p.Error(x, k, "unknown key of a footprint (name, kind, azimuths_deg, range_km, reference_km,"
                  " max_evaluations, start_on_seed_mesh, retry_failed_end, march_step_km, extra_starts,"
                  " fixed)");
  }
}

// The footprint's two frontiers (farthest, nearest), or none after reporting.
std::vector<StudySearch> FootprintHalves(BlockParse& p, const StudySearch& s, const FootprintKeys& f) {
  if (f.azimuths.empty()) p.Error(p.block, "azimuths_deg", "a footprint needs its rays");
  const double km = FindCaseParameter("target_downrange_km")->unit.si_per_unit;
  const double half_earth = M_PI * s.base.Parameters().model.re / km;
  if (!(f.min > 0 && f.max > f.min && f.max <= half_earth))
    p.Error(p.block, "range_km", "needs 0 < min < max <= half the Earth's circumference (" +
                                     FormatParamValue(half_earth) + " km)");
  else if (!(f.tolerance > 0 && f.tolerance < f.max - f.min))
    p.Error(p.block, "range_km.tolerance", "must be > 0 and below max - min");
  const double reference = f.reference.value_or(s.base.Target().downrange / km);
  if (p.ok && !(reference > f.min && reference < f.max))
    p.Error(p.block, "reference_km", "must lie inside range_km (is " + FormatParamValue(reference) + ")");
  if (!p.ok) return {};
  std::vector<StudySearch> halves;
  for (const bool far : {true, false}) {
    StudySearch h = s;
    h.kind = StudySearch::Kind::kFrontier;
    h.footprint = s.name;
    h.name = s.name + (far ? "-far" : "-near");
    h.frontier.swept = kRayAzimuthKey;
    h.frontier.values = f.azimuths;
    h.frontier.searched.name = kRayRangeKey;
    h.frontier.searched.min = far ? reference : f.min;
    h.frontier.searched.max = far ? f.max : reference;
    h.frontier.searched.tolerance = f.tolerance;
    h.frontier.feasible_above = !far;  // the reference end
    h.frontier.max_evaluations = f.max_evaluations;
    h.frontier.retry_failed_end = f.retry_failed_end;
    h.frontier.march = f.march_step.has_value();
    h.frontier.march_max_step = f.march_step.value_or(0.0);
    h.start_on_seed_mesh = f.start_on_seed_mesh;
    std::string why;
    if (!h.frontier.IsValid(&why)) {
      p.Error(p.block, SplitWhy(why).first, SplitWhy(why).second);
      return {};
    }
    halves.push_back(std::move(h));
  }
  return halves;
}

// The outputs and variables the objective and constraints name exist, and
// the cases at the box's corners are valid cases.
void CheckNames(BlockParse& p, const StudySearch& s) {
  const std::vector<std::string> vars = s.Variables();
  const bool flies = JobKinds().For(s.base).Name() == "guidance";
  std::vector<std::string> out = SearchOutputs();
  const std::vector<std::string>& guided = GuidedFlightOutputs();
  if (flies) out.insert(out.end(), guided.begin(), guided.end());
  auto has = [](const std::vector<std::string>& list, const std::string& n) {
    return std::count(list.begin(), list.end(), n) > 0;
  };
  std::string outputs;
  for (const std::string& o : out) outputs += (outputs.empty() ? "" : ", ") + o;
  // A name that is neither an output nor a variable: what is wrong with it.
  auto unknown = [&](const std::string& n, const std::string& otherwise) {
    if (has(guided, n)) return "\"" + n + "\" is an output of guided flights (fixed = { mode = \"guidance\" })";
    return otherwise;
  };
  if (s.kind == StudySearch::Kind::kOptimize) {
    const design::OptimizeSearch& o = s.optimize;
    if (!o.objective.empty() && !has(vars, o.objective) && !has(out, o.objective))
      p.Error(p.block, o.maximize ? "maximize" : "minimize",
              unknown(o.objective, "\"" + o.objective + "\" is neither an output (" + outputs + ") nor a variable"));
    for (const design::OutputConstraint& c : o.constraints)
      if (!has(vars, c.output) && !has(out, c.output))
        p.Error(p.block, "constraints",
                unknown(c.output, "\"" + c.output + "\" is not an output (" + outputs + ")"));
  }
  if (!p.ok || vars.empty()) return;  // the corners of a box that parsed
  std::vector<design::Point> corners;
  for (bool upper : {false, true}) {
    if (s.kind == StudySearch::Kind::kAdaptive) {
      corners.push_back({upper ? s.adaptive.parameter.max : s.adaptive.parameter.min});
      continue;
    }
    if (s.kind == StudySearch::Kind::kOptimize) {
      design::Point x;
      for (const design::SearchVariable& v : s.optimize.variables) x.push_back(upper ? v.max : v.min);
      corners.push_back(x);
      continue;
    }
    const design::FrontierSearch& f = s.frontier;
    const double y = upper ? f.searched.max : f.searched.min;
    if (f.values.empty()) corners.push_back(f.At(std::nullopt, y));
    for (double v : f.values) corners.push_back(f.At(v, y));
  }
  for (const design::Point& x : corners) {
    std::string why;
    if (s.CaseAt(x).IsValid(&why))
      continue;
    p.Error(p.block, SplitWhy(why).first, "a case of the search: " + SplitWhy(why).second);
    return;  // once: the other corners say the same
  }
}

// A parsed search joins the study if its names check and its name is new.
void AddSearch(BlockParse& p, StudySearch s, std::vector<StudySearch>* out) {
  CheckNames(p, s);
  for (const StudySearch& other : *out)
    if (other.name == s.name) p.Error(p.block, "name", "two searches are named " + s.name);
  if (p.ok) out->push_back(std::move(s));
}

// A [[search]] block, or (adaptive_sweep) a [[sweep]] kind = "adaptive".
void ParseBlock(const Context& cx, const toml::value& block, const CaseSpec& base,
                const KeysGiven& base_given, bool adaptive_sweep, std::vector<StudySearch>* out) {
  BlockParse p{cx, block};
  if (!block.is_table()) {
    cx.Error(block, "search", "each [[search]] must be a table");
    return;
  }
  StudySearch s;
  s.line = cx.Line(block);
  bool footprint = false;
  FootprintKeys keys;
  const auto& t = block.as_table();
  if (adaptive_sweep) {
    p.table = "sweep";
    s.kind = StudySearch::Kind::kAdaptive;
    s.adaptive.bounds = InequalityBounds();
  } else if (const auto it = t.find("kind"); it != t.end()) {
    std::string kind;
    if (p.Text(it->second, "kind", &kind)) {
      if (kind == "frontier") s.kind = StudySearch::Kind::kFrontier;
      else if (kind == "footprint") footprint = true;
      else if (kind != "optimize")
        p.Error(it->second, "kind", "must be \"optimize\", \"frontier\" or \"footprint\"");
    }
  }
  std::vector<std::pair<std::string, const toml::value*>> fixed;
  bool have_objective = false;
  for (const auto& [k, x] : Ordered(block)) {
    if (CommonKey(p, k, *x, &s, &fixed)) continue;
    if (adaptive_sweep) ParseAdaptiveKey(p, k, *x, &s.adaptive);
    else if (footprint) ParseFootprintKey(p, k, *x, &keys);
    else if (s.kind == StudySearch::Kind::kOptimize) ParseOptimizeKey(p, k, *x, &s.optimize, &have_objective);
    else ParseFrontierKey(p, k, *x, &s.frontier);
  }
  if (s.name.empty()) p.Error(block, "name", adaptive_sweep ? "each adaptive sweep needs a name" : "each search needs a name");
  if (adaptive_sweep && s.adaptive.parameter.name.empty())
    p.Error(block, "parameter", "an adaptive sweep needs parameter = { <case parameter> = { min = ..., max = ... } }");
  s.base = base;
  KeysGiven given = base_given;
  for (const auto& [k, x] : fixed) {
    ParamValue v;
    std::string why;
    if (!study_toml::ToParamValue(cx, k, *x, &v)) p.ok = false;
    else if (!s.base.Set(k, v, &why)) p.Error(*x, "fixed." + k, SplitWhy(why).second);
    given.Note(k);
  }
  ApplyMeshDependentDefaults(given, &s.base);
  // An optimizing search may fly its cases (mode = "guidance"): its
  // outputs then include the flight's (GuidedFlightOutputs). A frontier's
  // and an adaptive sweep's classify or interpolate optimizations.
  const std::string_view mode = JobKinds().For(s.base).Name();
  const bool flies = mode == "guidance" && s.kind == StudySearch::Kind::kOptimize && !footprint;
  if (mode != "optimize" && !flies)
    p.Error(block, "fixed.mode",
            s.kind == StudySearch::Kind::kOptimize && !footprint
                ? "a search's cases are optimizations or guided flights (mode = \"optimize\" or \"guidance\")"
                : "a frontier's and an adaptive sweep's cases are optimizations (mode = \"optimize\")");
  if (footprint) {
    for (StudySearch& h : FootprintHalves(p, s, keys)) AddSearch(p, std::move(h), out);
    return;
  }
  std::string why;
  const bool valid = s.kind == StudySearch::Kind::kOptimize   ? s.optimize.IsValid(&why)
                     : s.kind == StudySearch::Kind::kAdaptive ? s.adaptive.parameter.name.empty() ||
                                                                    s.adaptive.IsValid(&why)
                                                              : s.frontier.IsValid(&why);
  if (!valid && p.ok) p.Error(block, SplitWhy(why).first, SplitWhy(why).second);
  AddSearch(p, std::move(s), out);
}

}  // namespace

void ParseSearchBlocks(const Context& cx, const toml::value& v, const CaseSpec& base,
                       const KeysGiven& given, std::vector<StudySearch>* out) {
  if (!v.is_array()) {
    cx.Error(v, "search", "write search blocks as [[search]]");
    return;
  }
  for (const toml::value& b : v.as_array()) ParseBlock(cx, b, base, given, false, out);
}

bool IsAdaptiveSweep(const toml::value& block) {
  if (!block.is_table()) return false;
  const auto it = block.as_table().find("kind");
  return it != block.as_table().end() && it->second.is_string() && it->second.as_string() == "adaptive";
}

void ParseAdaptiveSweeps(const Context& cx, const toml::value& v, const CaseSpec& base, const KeysGiven& given,
                         std::vector<StudySearch>* out) {
  if (!v.is_array()) return;  // reported by the sweep parser
  for (const toml::value& b : v.as_array())
    if (IsAdaptiveSweep(b)) ParseBlock(cx, b, base, given, true, out);
}

}  // namespace cavopt
