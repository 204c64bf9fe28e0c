#include "core/mesh_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cavopt {

bool MeshRefinement::Options::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(tolerance > 0 && tolerance < 1)) return fail("mesh_tolerance: must lie in (0, 1)");
  if (max_passes < 0 || max_passes > 100) return fail("mesh_max_passes: must lie in [0, 100]");
  if (min_degree < 2) return fail("mesh_min_degree: must be >= 2");
  if (max_degree < min_degree || max_degree > 60)
    return fail("mesh_max_degree: must lie in [mesh_min_degree, 60]");
  if (max_nodes < 3) return fail("mesh_max_nodes: must be >= 3");
  if (pass_max_iterations < 1) return fail("pass_max_iterations: must be >= 1");
  return true;
}

namespace {
// Breaks strictly inside (lo, hi) making `pieces` segments: even, or with one
// break at `at` and the sides divided evenly in proportion to their length.
std::vector<double> SplitPoints(double lo, double hi, int pieces, const double* at) {
  std::vector<double> out;
  const double x = at ? 0.5 * (*at + 1.0) : -1.0;  // fraction of the segment
  if (!at || x < 0.05 || x > 0.95) {
    for (int b = 1; b < pieces; ++b) out.push_back(lo + (hi - lo) * b / pieces);
    return out;
  }
  const double p = lo + x * (hi - lo);
  const int left = std::clamp(static_cast<int>(std::lround(pieces * x)), 1, pieces - 1);
  const int right = pieces - left;
  for (int b = 1; b < left; ++b) out.push_back(lo + (p - lo) * b / left);
  out.push_back(p);
  for (int b = 1; b < right; ++b) out.push_back(p + (hi - p) * b / right);
  return out;
}
}  // namespace

Mesh RefineMesh(const Mesh& mesh, const std::vector<double>& errors,
                const MeshRefinement::Options& o, const std::vector<double>* peaks) {
  if (static_cast<int>(errors.size()) != mesh.NumSegments())
    throw std::invalid_argument("RefineMesh: one error per segment needed");
  std::vector<double> breaks = {0.0};
  std::vector<int> degrees;
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const int n = mesh.Degree(s);
    const double lo = mesh.Break(s), hi = mesh.Break(s + 1);
    if (errors[s] <= o.tolerance) {  // a NaN error (no usable solution) refines
      breaks.push_back(hi);
      degrees.push_back(n);
      continue;
    }
    const double ratio = std::isfinite(errors[s]) ? errors[s] / o.tolerance : 1e6;
    const int p = std::max(1, static_cast<int>(std::ceil(std::log(ratio) / std::log(n + 1.0))));
    if (n + p <= o.max_degree) {
      breaks.push_back(hi);
      degrees.push_back(n + p);
      continue;
    }
    const int pieces =
        std::max(2, static_cast<int>(std::ceil(double(n + 1 + p) / (o.min_degree + 1))));
    const double* at = peaks && static_cast<int>(peaks->size()) == mesh.NumSegments() ? &(*peaks)[s] : nullptr;
    for (double b : SplitPoints(lo, hi, pieces, at)) breaks.push_back(b);
    breaks.push_back(hi);
    degrees.insert(degrees.end(), pieces, o.min_degree);
  }
  breaks.back() = 1.0;
  return Mesh(std::move(breaks), std::move(degrees), mesh.zero_mode());
}

}  // namespace cavopt
