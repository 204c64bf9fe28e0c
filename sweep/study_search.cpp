#include "sweep/study_search.hpp"

#include <sstream>

namespace cavopt {

std::vector<std::string> StudySearch::Variables() const {
  if (kind == Kind::kFrontier) return frontier.Names();
  std::vector<std::string> names;
  for (const design::SearchVariable& v : optimize.variables) names.push_back(v.name);
  return names;
}

CaseSpec StudySearch::CaseAt(const design::Point& x) const {
  CaseSpec spec = base;
  const std::vector<std::string> names = Variables();
  std::string why;
  for (size_t i = 0; i < names.size() && i < x.size(); ++i) spec.Set(names[i], x[i], &why);
  return spec;
}

std::string StudySearch::Describe() const {
  std::ostringstream s;
  s.precision(10);
  if (kind == Kind::kFrontier) {
    const design::FrontierSearch& f = frontier;
    s << "feasibility frontier of " << f.searched.name << " in [" << f.searched.min << ", "
      << f.searched.max << "] to " << f.searched.Tolerance() << ", feasible "
      << (f.feasible_above ? "above" : "below");
    if (!f.swept.empty()) s << ", for " << f.values.size() << " value(s) of " << f.swept;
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
  return k == StudySearch::Kind::kFrontier ? "frontier" : "optimize";
}

const std::vector<std::string>& SearchOutputs() {
  static const std::vector<std::string> names = {
      "J",           "tf_s",         "heat_load_mj_m2",   "max_q_kpa",
      "min_q_kpa",   "alpha_max_deg", "max_crosstrack_km", "max_accel_g",
      "max_heat_rate_w_m2", "e_pos_m", "e_speed_mps"};
  return names;
}

}  // namespace cavopt
