#include "sweep/trend_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

namespace cavopt {

std::optional<int> ExpectedTrend(const std::string& p) {
  const ParamInfo* info = FindCaseParameter(p);
  if (!info || info->trend == 0) return std::nullopt;
  return info->trend;
}

namespace {
// The value the physics sees, as a number: an unset limit is no limit (+inf),
// an unset (L/D)max the vehicle's own.
std::optional<double> Numeric(const CaseSpec& c, const std::string& name) {
  if (name == "ld_max") return c.Parameters().model.LdMax();
  const ParamValue& v = c.Get(name);
  if (std::holds_alternative<std::monostate>(v)) return std::numeric_limits<double>::infinity();
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<int64_t>(&v)) return double(*i);
  return std::nullopt;
}
}  // namespace

std::string TrendFlag::ToString() const {
  auto value = [](double v) {
    char b[32];
    if (std::isinf(v)) return std::string("none");
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  char b[320];
  std::snprintf(b, sizeof b,
                "%s: %s %s -> %s: J %.6g -> %.6g (jobs %lld -> %lld), against the expected direction",
                study.c_str(), parameter.c_str(), value(from_value).c_str(), value(to_value).c_str(),
                from_J, to_J, (long long)from_job, (long long)to_job);
  return b;
}

std::string SensitivityComparison::ToString() const {
  char b[320];
  std::snprintf(b, sizeof b, "%s: %s = %g (job %lld): dJ/dp %.4g, neighbours' secant %.4g%s",
                study.c_str(), parameter.c_str(), value, (long long)job, dj_dp, secant,
                agrees ? "" : ": disagree");
  return b;
}

int TrendReport::SensitivityDisagreements() const {
  int n = 0;
  for (const SensitivityComparison& s : sensitivities) n += s.agrees ? 0 : 1;
  return n;
}

namespace {
bool Agree(double a, double b, double negligible) {
  if (std::abs(a) <= negligible && std::abs(b) <= negligible) return true;
  if (a * b <= 0.0) return false;
  const double r = a / b;
  return r >= 0.5 && r <= 2.0;
}

// The case's stored dJ/dp for `parameter`, if any.
std::optional<double> StoredSensitivity(const ResultsReader& reader, int64_t job,
                                        const std::string& parameter) {
  for (const SensitivityRecord& s : reader.Sensitivities(job))
    if (s.parameter == parameter && std::isfinite(s.dj_dp)) return s.dj_dp;
  return std::nullopt;
}

// How closely a case's J is resolved, relative: an adaptive mesh is refined
// only until its error estimate meets mesh_tolerance, and two such meshes of
// one optimum gave J 1.3e-5 apart at 1e-5 (the adaptive thesis study, with
// and without the M = 50 rung); a fixed mesh solves its own NLP exactly.
double Resolution(const CaseSpec& spec) {
  const MeshOptions mesh = spec.SolverOptions().mesh;
  return mesh.kind == MeshOptions::Kind::kAdaptive ? mesh.refinement.tolerance : 0.0;
}
}  // namespace

TrendReport CheckTrends(const ResultsReader& reader, double tolerance) {
  TrendReport report;
  std::set<std::tuple<std::string, int64_t, int64_t>> seen;
  std::set<std::pair<std::string, int64_t>> compared;
  Statement studies = reader.db().Prepare("SELECT study_id, name FROM study ORDER BY study_id");
  while (studies.Step()) {
    const std::string name = studies.Text(1);
    Statement q = reader.db().Prepare(
        "SELECT sj.job_id, s.cost_J FROM study_job sj JOIN solution s USING (job_id)"
        " WHERE sj.study_id = ? AND s.converged = 1 ORDER BY sj.position");
    q.Bind(1, studies.Int(0));
    struct Case {
      int64_t job;
      double J;
      CaseSpec spec;
    };
    std::vector<Case> cases;
    while (q.Step()) cases.push_back({q.Int(0), q.Double(1), reader.Job(q.Int(0)).spec});
    if (cases.size() < 2) continue;
    // The study's base: each parameter's most common value among its cases.
    const auto& table = CaseParameterTable();
    std::vector<ParamValue> base;
    for (size_t p = 0; p < table.size(); ++p) {
      std::map<ParamValue, int> count;
      for (const Case& c : cases) ++count[c.spec.values()[p]];
      base.push_back(std::max_element(count.begin(), count.end(), [](const auto& a, const auto& b) {
                       return a.second < b.second;
                     })->first);
    }
    std::map<size_t, std::vector<const Case*>> sweeps;  // parameter -> its cases (the base's too)
    std::vector<const Case*> at_base;
    for (const Case& c : cases) {
      std::vector<size_t> differ;
      for (size_t p = 0; p < table.size(); ++p)
        if (c.spec.values()[p] != base[p]) differ.push_back(p);
      if (differ.empty()) at_base.push_back(&c);
      if (differ.size() == 1) sweeps[differ[0]].push_back(&c);
    }
    for (auto& [p, members] : sweeps) {
      const std::string param(table[p].name);
      const std::optional<int> sign = ExpectedTrend(param);
      if (!sign) continue;
      members.insert(members.end(), at_base.begin(), at_base.end());
      std::vector<std::pair<double, const Case*>> line;
      for (const Case* c : members)
        if (const auto v = Numeric(c->spec, param)) line.emplace_back(*v, c);
      std::sort(line.begin(), line.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      if (line.size() < 2) continue;
      for (size_t i = 0; i < line.size(); ++i) {  // a reader opens only the latest schema
        const size_t lo = i == 0 ? 0 : i - 1, hi = i + 1 == line.size() ? i : i + 1;
        const double plo = line[lo].first, phi = line[hi].first;
        if (!std::isfinite(plo) || !std::isfinite(phi) || !std::isfinite(line[i].first)) continue;
        const Case& c = *line[i].second;
        const std::optional<double> d = StoredSensitivity(reader, c.job, param);
        if (!d || !compared.insert({param, c.job}).second) continue;  // an including study's repeat
        SensitivityComparison cmp{name, param, line[i].first, c.job, c.J, *d, 0.0, false};
        cmp.secant = (line[hi].second->J - line[lo].second->J) / (phi - plo);
        cmp.agrees = Agree(cmp.dj_dp, cmp.secant, 1e-6 * std::abs(c.J) / std::max(std::abs(cmp.value), 1e-300));
        report.sensitivities.push_back(cmp);
      }
      ++report.sweeps;
      for (size_t i = 1; i < line.size(); ++i) {
        const Case& a = *line[i - 1].second;
        const Case& b = *line[i].second;
        ++report.pairs;
        const double change = (b.J - a.J) / std::max(std::abs(a.J), 1e-300);
        const double within = std::max({tolerance, Resolution(a.spec), Resolution(b.spec)});
        if (*sign * change >= -within) continue;
        if (!seen.insert({param, a.job, b.job}).second) continue;  // an including study's repeat
        report.flags.push_back({name, param, line[i - 1].first, line[i].first, a.J, b.J, a.job, b.job});
      }
    }
  }
  return report;
}

}  // namespace cavopt
