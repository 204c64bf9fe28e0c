#include "core/continuation.hpp"

#include "core/barycentric_interpolant.hpp"

namespace cavopt {

namespace {

// The segment of `mesh` to read at global tau g for a node of a segment
// spanning [lo, hi]: the one holding g, and at a break the one on the side of
// the node's own segment, so that a segment's end takes the left limit.
int SourceSegment(const Mesh& mesh, double g, double lo, double hi) {
  int s = mesh.SegmentAt(g);
  if (s > 0 && g == 2.0 * mesh.Break(s) - 1.0 && 0.5 * (lo + hi) < g) --s;
  return s;
}

double SegmentLo(const Mesh& m, int s) { return 2.0 * m.Break(s) - 1.0; }
double SegmentHi(const Mesh& m, int s) { return 2.0 * m.Break(s + 1) - 1.0; }

// Multiplier densities (multiplier / quadrature weight: the discrete costates
// of the LGL covector mapping) on each segment of `from`, as one interpolant
// per segment whose columns are the rows `row(s, j, c)` for c < width.
template <class Row, class Weight>
std::vector<BarycentricInterpolant> SegmentDensities(const CavTranscription& from,
                                                     const Eigen::VectorXd& v, int width,
                                                     Row row, Weight weight) {
  std::vector<BarycentricInterpolant> out;
  const Mesh& mesh = from.mesh();
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    const int m = mesh.Degree(s) + 1;
    Eigen::MatrixXd d(m, width);
    for (int j = 0; j < m; ++j)
      for (int c = 0; c < width; ++c) d(j, c) = v(row(s, j, c)) / weight(s, j);
    out.emplace_back(from.Grid(s).tau, std::move(d));
  }
  return out;
}

// Writes the densities, read at every node of `to`, times that node's weight.
template <class Row, class Weight>
void SpreadDensities(const CavTranscription& from, const std::vector<BarycentricInterpolant>& f,
                     const CavTranscription& to, int width, bool per_segment, Row row,
                     Weight weight, Eigen::VectorXd* out) {
  const Mesh& src = from.mesh();
  const Mesh& dst = to.mesh();
  for (int s = 0; s < dst.NumSegments(); ++s)
    for (int j = 0; j <= dst.Degree(s); ++j) {
      if (!per_segment && s > 0 && j == 0) continue;  // a shared node once
      const double g = dst.GlobalTau(s, to.Grid(s).tau(j));
      const int from_s = SourceSegment(src, g, SegmentLo(dst, s), SegmentHi(dst, s));
      const Eigen::VectorXd v = f[from_s](src.LocalTau(from_s, g));
      for (int c = 0; c < width; ++c) (*out)(row(s, j, c)) = v(c) * weight(s, j);
    }
}

}  // namespace

StartPoint TransferSolution(const CavTranscription& from, const StartPoint& solution,
                            const CavTranscription& to) {
  if (from.mesh() == to.mesh()) return solution;
  StartPoint s;
  s.x = to.Sample(from.Decode(solution.x));
  if (!solution.HasMultipliers()) return s;
  s.lambda.resize(to.NumConstraints());
  s.z_lo = Eigen::VectorXd::Zero(to.NumVariables());  // zero modes are free: 0
  s.z_up = Eigen::VectorXd::Zero(to.NumVariables());

  // Defect rows belong to (segment, node) with weight fraction x LGL weight;
  // path rows and bound multipliers to a node, with the node's weight.
  auto defect_row = [](const CavTranscription& t) {
    return [&t](int s, int j, int c) { return t.DefectRow(s, j, c); };
  };
  auto defect_weight = [](const CavTranscription& t) {
    return [&t](int s, int j) { return t.mesh().Fraction(s) * t.Grid(s).weights(j); };
  };
  auto path_row = [](const CavTranscription& t) {
    return [&t](int s, int j, int c) { return t.PathRow(t.mesh().Offset(s) + j, c); };
  };
  auto var_row = [](const CavTranscription& t) {
    return [&t](int s, int j, int c) { return t.Var(t.mesh().Offset(s) + j, c); };
  };
  auto node_weight = [](const CavTranscription& t) {
    return [&t](int s, int j) { return t.NodeWeight(t.mesh().Offset(s) + j); };
  };
  auto transfer = [&](const Eigen::VectorXd& v, int width, bool per_segment, auto row,
                      auto weight, Eigen::VectorXd* out) {
    SpreadDensities(from, SegmentDensities(from, v, width, row(from), weight(from)), to, width,
                    per_segment, row(to), weight(to), out);
  };
  transfer(solution.lambda, kStateDim, true, defect_row, defect_weight, &s.lambda);
  transfer(solution.lambda, kNumPath, false, path_row, node_weight, &s.lambda);
  transfer(solution.z_lo, kNodeDim, false, var_row, node_weight, &s.z_lo);
  transfer(solution.z_up, kNodeDim, false, var_row, node_weight, &s.z_up);
  // Bound multipliers must stay non-negative after interpolation.
  s.z_lo = s.z_lo.cwiseMax(0.0);
  s.z_up = s.z_up.cwiseMax(0.0);
  s.lambda(to.HeatRow()) = solution.lambda(from.HeatRow());
  s.lambda(to.GammaRow()) = solution.lambda(from.GammaRow());
  s.z_lo(to.TfIndex()) = solution.z_lo(from.TfIndex());
  s.z_up(to.TfIndex()) = solution.z_up(from.TfIndex());
  return s;
}

}  // namespace cavopt
