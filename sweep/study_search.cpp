#include "sweep/study_search.hpp"

#include <sstream>

namespace cavopt {

std::vector<std::string> StudySearch::Variables() const {
  if (kind == Kind::kFrontier) return frontier.Names();
  if (kind == Kind::kAdaptive) return {adaptive.parameter.name};
  std::vector<std::string> names;
  for (const design::SearchVariable& v : optimize.variables) names.push_back(v.name);
  return names;
}

CaseSpec StudySearch::CaseAt(const design::Point& x) const {
  CaseSpec spec = base;
  if (!footprint.empty() && x.size() == 2) {
    // (bearing, range) on the ray: the target there, in the case's keys.
    const ParamInfo* down = FindCaseParameter("target_downrange_km");
    const ParamInfo* cross = FindCaseParameter("target_crossrange_km");
    const ParamInfo* deg = FindCaseParameter("entry_heading_deg");
    const TargetPoint t = TargetOnRay(x[0] * deg->unit.si_per_unit, x[1] * down->unit.si_per_unit,
                                      base.Parameters().model.re);
    std::string why;
    spec.Set(down->name, t.downrange / down->unit.si_per_unit, &why);
    spec.Set(cross->name, t.crossrange / cross->unit.si_per_unit, &why);
    return spec;
  }
  const std::vector<std::string> names = Variables();
  std::string why;
  for (size_t i = 0; i < names.size() && i < x.size(); ++i) spec.Set(names[i], x[i], &why);
  return spec;
}

bool StudySearch::Owns(const CaseSpec& spec) const {
  CaseSpec moved_back = spec;
  std::string why;
  const std::vector<std::string> keys =
      footprint.empty() ? Variables() : std::vector<std::string>{"target_downrange_km", "target_crossrange_km"};
  for (const std::string& k : keys)
    if (!spec.IsSet(k) || !moved_back.Set(k, base.Get(k), &why)) return false;
  return moved_back.Hash() == base.Hash();
}

std::string StudySearch::Describe() const {
  std::ostringstream s;
  s.precision(10);
  if (kind == Kind::kFrontier) {
    const design::FrontierSearch& f = frontier;
    if (!footprint.empty())
      s << "footprint " << footprint << ": the " << (f.feasible_above ? "nearest" : "farthest")
        << " reachable target on " << f.values.size() << " ray(s), range in [" << f.searched.min << ", "
        << f.searched.max << "] km to " << f.searched.Tolerance() << " km";
    if (!footprint.empty()) return s.str();
    s << "feasibility frontier of " << f.searched.name << " in [" << f.searched.min << ", "
      << f.searched.max << "] to " << f.searched.Tolerance() << ", feasible "
      << (f.feasible_above ? "above" : "below");
    if (!f.swept.empty()) s << ", for " << f.values.size() << " value(s) of " << f.swept;
    return s.str();
  }
  if (kind == Kind::kAdaptive) {
    const design::AdaptiveSweep& a = adaptive;
    s << "adaptive sweep of J over " << a.parameter.name << " in [" << a.parameter.min << ", " << a.parameter.max
      << "]" << (a.log_scale ? " (log)" : "") << " from " << a.start_points << " points to " << a.tolerance
      << " of J";
    if (a.absolute_tolerance > 0) s << " + " << a.absolute_tolerance;
    s << ", breakpoints to " << a.Resolution() << (a.log_scale ? " decades" : "") << ", at most "
      << a.max_evaluations << " cases";
    return s.str();
  }
  const design::OptimizeSearch& o = optimize;
  s << (o.maximize ? "maximize " : "minimize ") << o.objective << " over";
  for (size_t i = 0; i < o.variables.size(); ++i)
    s << (i ? ", " : " ") << o.variables[i].name << " in [" << o.variables[i].min << ", "
      << o.variables[i].max << "]";
  for (size_t i = 0; i < o.constraints.size(); ++i)
    s << (i ? ", " : " subject to ") << o.constraints[i].ToString();
  s << " (" << o.algorithm << ")";
  return s.str();
}

const char* ToString(StudySearch::Kind k) {
  switch (k) {
    case StudySearch::Kind::kOptimize: return "optimize";
    case StudySearch::Kind::kFrontier: return "frontier";
    case StudySearch::Kind::kAdaptive: return "adaptive";
  }
  return "unknown";
}

const std::vector<std::string>& InequalityBounds() {
  static const std::vector<std::string> names = {"q_min_kpa",         "heat_load_max_mj_m2", "accel_max_g",
                                                 "alpha_max_deg",     "u_alpha_max_deg_s",   "u_sigma_max_deg_s",
                                                 "tf_max_s"};
  return names;
}

const std::vector<std::string>& SearchOutputs() {
  static const std::vector<std::string> names = {
      "J",           "tf_s",         "heat_load_mj_m2",   "max_q_kpa",
      "min_q_kpa",   "alpha_max_deg", "max_crosstrack_km", "max_accel_g",
      "max_heat_rate_w_m2", "e_pos_m", "e_speed_mps"};
  return names;
}

const std::vector<std::string>& GuidedFlightOutputs() {
  static const std::vector<std::string> names = {"guided_miss_m", "guided_speed_miss_mps",
                                                 "guided_downtrack_miss_km", "guided_crosstrack_miss_km"};
  return names;
}

}  // namespace cavopt
