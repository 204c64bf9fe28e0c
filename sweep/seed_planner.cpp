#include "sweep/seed_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace cavopt {

namespace {
// The value the physics sees: ld_max unset is the vehicle's own (L/D)max.
std::optional<double> Effective(const CaseSpec& c, const std::string& name) {
  if (name == "ld_max") return c.Parameters().model.LdMax();
  // An unset target key: the spec target's downrange or crossrange.
  if (name == "target_downrange_km" || name == "target_crossrange_km") {
    const TargetPoint t = c.Target();
    return (name == "target_downrange_km" ? t.downrange : t.crossrange) /
           FindCaseParameter(name)->unit.si_per_unit;
  }
  if (!c.IsSet(name)) return std::nullopt;
  return c.Real(name);
}

double CostScale(const CaseSpec& c) { return std::pow(c.Nodes() / 100.0, 1.5); }
}  // namespace

CaseDistance::CaseDistance(const std::vector<CaseSpec>& cases) {
  for (const ParamInfo& p : CaseParameterTable()) {
    // The solver's options change the answer but not the problem's neighbourhood.
    if (p.role == ParamRole::kSolver || p.kind == ParamKind::kText || p.kind == ParamKind::kBoolean)
      continue;
    Axis a;
    a.name = std::string(p.name);
    a.lo = std::numeric_limits<double>::infinity();
    a.hi = -a.lo;
    for (const CaseSpec& c : cases)
      if (const auto v = Effective(c, a.name)) {
        a.lo = std::min(a.lo, *v);
        a.hi = std::max(a.hi, *v);
      }
    if (!(a.hi > a.lo)) {
      // Constant (or absent) over the set: only set/unset can differ.
      a.lo = a.hi = std::isfinite(a.lo) ? a.lo : 0.0;
    }
    a.log = a.lo > 0 && a.hi >= 10 * a.lo;
    a.weight = p.distance_weight;
    if (a.name == "nodes") nodes_axis_ = axes_.size();
    axes_.push_back(a);
  }
}

double CaseDistance::Coordinate(const Axis& a, const CaseSpec& c) const {
  const auto v = Effective(c, a.name);
  if (!v) return 1.25;  // no limit: beyond the loosest limit
  if (a.hi == a.lo) return 0.0;
  if (a.log) return (std::log(*v) - std::log(a.lo)) / (std::log(a.hi) - std::log(a.lo));
  return (*v - a.lo) / (a.hi - a.lo);
}

CaseDistance::Point CaseDistance::At(const CaseSpec& c) const {
  Point p;
  for (const Axis& a : axes_) p.coords.push_back(a.weight * Coordinate(a, c));
  p.branch = c.Get("branch");
  return p;
}

double CaseDistance::Between(const Point& x, const Point& y, bool with_nodes) const {
  double d2 = 0.0;
  for (size_t i = 0; i < axes_.size(); ++i) {
    if (!with_nodes && i == nodes_axis_) continue;
    const double dx = x.coords[i] - y.coords[i];
    d2 += dx * dx;
  }
  if (x.branch != y.branch) d2 += 1e12;  // mirror images: out of reach
  return std::sqrt(d2);
}

double CaseDistance::operator()(const CaseSpec& a, const CaseSpec& b) const {
  return Between(At(a), At(b), true);
}
double CaseDistance::Physical(const CaseSpec& a, const CaseSpec& b) const {
  return Between(At(a), At(b), false);
}

bool SeedPlanner::Options::IsValid(std::string* why) const {
  if (workers < 1) {
    if (why) *why = "workers: must be >= 1";
    return false;
  }
  if (!(cold_cost > 0 && warm_cost > 0 && warm_cost_per_distance >= 0)) {
    if (why) *why = "cold_cost, warm_cost: must be > 0";
    return false;
  }
  return true;
}

std::vector<PlannedJob> PlanSeeds(const SeedPlanner::Options& o, const CaseSpec& base,
                                  const std::vector<PlanInput>& todo,
                                  const std::vector<PlanInput>& solved) {
  std::vector<CaseSpec> all = {base};
  for (const auto& j : todo) all.push_back(j.spec);
  for (const auto& j : solved) all.push_back(j.spec);
  const CaseDistance dist(all);

  std::vector<CaseDistance::Point> points;  // of todo, in its order
  for (const auto& j : todo) points.push_back(dist.At(j.spec));
  const CaseDistance::Point base_point = dist.At(base);
  struct Seed {
    int64_t job_id;
    CaseDistance::Point point;
    double finish;
  };
  std::vector<Seed> seeds;
  for (const auto& j : solved) seeds.push_back({j.job_id, dist.At(j.spec), 0.0});
  std::vector<double> free_at(static_cast<size_t>(o.workers), 0.0);
  std::vector<bool> planned(todo.size(), false);
  std::vector<PlannedJob> plan;

  // In nearest mode only cases at the base's physical point start cold, and
  // the one nearest the base when nothing can seed anything yet.
  size_t nearest_base = 0;
  for (size_t i = 1; i < todo.size(); ++i)
    if (dist.Between(points[i], base_point, false) <
        dist.Between(points[nearest_base], base_point, false))
      nearest_base = i;

  for (size_t n = 0; n < todo.size(); ++n) {
    const auto w = static_cast<size_t>(std::min_element(free_at.begin(), free_at.end()) - free_at.begin());
    const double t = free_at[w];
    PlannedJob best;
    best.est_finish = std::numeric_limits<double>::infinity();
    size_t best_i = 0;
    for (size_t i = 0; i < todo.size(); ++i) {
      if (planned[i]) continue;
      const CaseSpec& c = todo[i].spec;
      const double scale = CostScale(c);
      const bool cold_only = o.mode == SeedingMode::kCold || todo[i].cold;
      const bool cold_ok = cold_only ||
                           dist.Between(points[i], base_point, false) == 0.0 ||
                           (seeds.empty() && i == nearest_base);
      auto consider = [&](std::optional<int64_t> seed, double d, double start, double cost) {
        const double finish = start + cost;
        if (finish < best.est_finish - 1e-12) {
          best = {todo[i].job_id, seed, d, static_cast<int>(w), start, finish};
          best_i = i;
        }
      };
      if (cold_ok) consider(std::nullopt, 0.0, t, scale * o.cold_cost);
      if (cold_only) continue;
      for (const Seed& s : seeds) {
        const double d = dist.Between(points[i], s.point);
        if (d >= 1e3) continue;  // another branch
        consider(s.job_id, d, std::max(t, s.finish),
                 scale * (o.warm_cost + o.warm_cost_per_distance * d));
      }
    }
    if (!std::isfinite(best.est_finish)) {
      // Only other-branch seeds exist for what is left: start the nearest cold.
      for (size_t i = 0; i < todo.size(); ++i)
        if (!planned[i]) {
          best = {todo[i].job_id, std::nullopt, 0.0, static_cast<int>(w), t,
                  t + CostScale(todo[i].spec) * o.cold_cost};
          best_i = i;
          break;
        }
    }
    planned[best_i] = true;
    free_at[w] = best.est_finish;
    seeds.push_back({best.job_id, points[best_i], best.est_finish});
    plan.push_back(best);
  }
  return plan;
}

std::vector<std::vector<int64_t>> PolishNeighbours(const std::vector<PlanInput>& cases, double reach,
                                                   int max_neighbours, const std::vector<bool>& polished) {
  std::vector<CaseSpec> specs;
  for (const PlanInput& c : cases) specs.push_back(c.spec);
  const CaseDistance dist(specs);
  std::vector<CaseDistance::Point> points;
  for (const CaseSpec& c : specs) points.push_back(dist.At(c));
  // The axis along which j differs from i alone (same branch), or -1.
  const auto along = [&](size_t i, size_t j) -> int {
    if (!(points[i].branch == points[j].branch)) return -1;
    int axis = -1;
    for (size_t a = 0; a < points[i].coords.size(); ++a)
      if (std::abs(points[i].coords[a] - points[j].coords[a]) > 1e-9) {
        if (axis >= 0) return -1;
        axis = static_cast<int>(a);
      }
    return axis;
  };
  std::vector<std::vector<int64_t>> out(cases.size());
  for (size_t i = 0; i < cases.size(); ++i) {
    if (!polished.empty() && !polished.at(i)) continue;
    std::vector<std::pair<double, size_t>> by;
    // The nearest case on each side of i along each axis: always a
    // neighbour, however unevenly the sweep is spaced (Q_max 1700, 1600,
    // 1400: by distance alone 1600 and 1400 were never each other's).
    std::map<std::pair<int, bool>, std::pair<double, size_t>> side;
    for (size_t j = 0; j < cases.size(); ++j) {
      if (j == i) continue;
      const double d = dist.Between(points[i], points[j]);
      if (!(d < 1e3 && d > 0)) continue;  // another branch, or the same case
      by.emplace_back(d, j);
      const int a = along(i, j);
      if (a < 0) continue;
      const auto key = std::make_pair(a, points[j].coords[a] > points[i].coords[a]);
      const auto it = side.find(key);
      if (it == side.end() || d < it->second.first) side[key] = {d, j};
    }
    std::set<size_t> adjacent;
    for (const auto& [key, dj] : side) adjacent.insert(dj.second);
    // Distances equal but for rounding (both sides of an even sweep) tie.
    std::stable_sort(by.begin(), by.end(), [](const auto& a, const auto& b) {
      return std::llround(a.first * 1e9) < std::llround(b.first * 1e9);
    });
    for (const auto& [d, j] : by) {
      if (static_cast<int>(out[i].size()) >= max_neighbours) break;
      if (d <= reach * by.front().first * (1 + 1e-12) || adjacent.count(j))
        out[i].push_back(cases[j].job_id);
    }
  }
  return out;
}

std::vector<int64_t> NearestFirst(const CaseDistance& distance, const CaseSpec& spec,
                                  const std::vector<PlanInput>& candidates) {
  std::vector<std::pair<double, int64_t>> v;
  const CaseDistance::Point at = distance.At(spec);
  for (const auto& c : candidates) {
    const double d = distance.Between(at, distance.At(c.spec));
    if (d < 1e3) v.emplace_back(d, c.job_id);
  }
  std::sort(v.begin(), v.end());
  std::vector<int64_t> ids;
  for (const auto& [d, id] : v) ids.push_back(id);
  return ids;
}

}  // namespace cavopt
