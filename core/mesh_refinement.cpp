#include "core/mesh_refinement.hpp"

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
  return true;
}

Mesh RefineMesh(const Mesh& mesh, const std::vector<double>& errors,
                const MeshRefinement::Options& o) {
  if (static_cast<int>(errors.size()) != mesh.NumSegments())
    throw std::invalid_argument("RefineMesh: one error per segment needed");
  std::vector<double> breaks = {0.0};
  std::vector<int> degrees;
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const int n = mesh.Degree(s);
    const double lo = mesh.Break(s), hi = mesh.Break(s + 1);
    if (!(errors[s] > o.tolerance)) {  // a NaN error refines too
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
    for (int b = 1; b <= pieces; ++b) {
      breaks.push_back(b == pieces ? hi : lo + (hi - lo) * b / pieces);
      degrees.push_back(o.min_degree);
    }
  }
  breaks.back() = 1.0;
  return Mesh(std::move(breaks), std::move(degrees), mesh.zero_mode());
}

}  // namespace cavopt
