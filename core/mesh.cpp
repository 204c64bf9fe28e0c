#include "core/mesh.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace cavopt {

Mesh Mesh::Single(int degree) { return Mesh({0.0, 1.0}, {degree}, false); }

Mesh Mesh::Uniform(int segments, int total_nodes, bool zero_mode) {
  if (segments < 1) throw std::invalid_argument("Mesh: segments must be >= 1");
  const int total_degree = total_nodes - 1;
  if (total_degree < segments)
    throw std::invalid_argument("Mesh: " + std::to_string(total_nodes) + " nodes cannot make " +
                                std::to_string(segments) + " segments");
  if (segments == 1) return Mesh({0.0, 1.0}, {total_degree}, zero_mode);
  std::vector<double> breaks(segments + 1);
  std::vector<int> degrees(segments, total_degree / segments);
  for (int s = 0; s < total_degree % segments; ++s) ++degrees[s];
  for (int s = 0; s <= segments; ++s) breaks[s] = double(s) / segments;
  breaks.back() = 1.0;
  return Mesh(std::move(breaks), std::move(degrees), zero_mode);
}

Mesh::Mesh(std::vector<double> breaks, std::vector<int> degrees, bool zero_mode)
    : breaks_(std::move(breaks)), degrees_(std::move(degrees)), zero_mode_(zero_mode) {
  std::string why;
  if (!IsValid(&why)) throw std::invalid_argument("Mesh: " + why);
  offsets_.assign(degrees_.size(), 0);
  for (size_t s = 1; s < degrees_.size(); ++s) offsets_[s] = offsets_[s - 1] + degrees_[s - 1];
  nodes_ = offsets_.back() + degrees_.back() + 1;
}

bool Mesh::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (degrees_.empty()) return fail("a mesh needs at least one segment");
  if (breaks_.size() != degrees_.size() + 1) return fail("breaks: need one more than segments");
  if (breaks_.front() != 0.0 || breaks_.back() != 1.0) return fail("breaks: must run from 0 to 1");
  for (size_t s = 0; s < degrees_.size(); ++s) {
    if (!(breaks_[s + 1] > breaks_[s])) return fail("breaks: must increase strictly");
    if (degrees_[s] < 1) return fail("degrees: must be >= 1");
  }
  return true;
}

double Mesh::GlobalTau(int s, double local_tau) const {
  if (NumSegments() == 1) return local_tau;
  const double a = 2.0 * breaks_[s] - 1.0, b = 2.0 * breaks_[s + 1] - 1.0;
  return a + 0.5 * (local_tau + 1.0) * (b - a);
}

double Mesh::LocalTau(int s, double global_tau) const {
  if (NumSegments() == 1) return global_tau;
  const double a = 2.0 * breaks_[s] - 1.0, b = 2.0 * breaks_[s + 1] - 1.0;
  return std::clamp(2.0 * (global_tau - a) / (b - a) - 1.0, -1.0, 1.0);
}

int Mesh::SegmentAt(double global_tau) const {
  const double s = 0.5 * (global_tau + 1.0);
  const auto it = std::upper_bound(breaks_.begin() + 1, breaks_.end() - 1, s);
  return static_cast<int>(it - breaks_.begin()) - 1;
}

int Mesh::SegmentOfNode(int node) const {
  for (int s = 0; s < NumSegments(); ++s)
    if (node <= offsets_[s] + degrees_[s]) return s;
  return NumSegments() - 1;
}

std::string Mesh::Describe() const {
  std::ostringstream out;
  out << "K=" << NumSegments() << " M=" << nodes_ << " [";
  for (size_t s = 0; s < breaks_.size(); ++s) out << (s ? " " : "") << breaks_[s];
  out << "] N=(";
  for (size_t s = 0; s < degrees_.size(); ++s) out << (s ? " " : "") << degrees_[s];
  out << ")";
  if (zero_mode_) out << " +zero-mode";
  return out.str();
}

Mesh RemainingMesh(const Mesh& mesh, double fraction) {
  if (!(fraction >= 0.0 && fraction < 1.0))
    throw std::invalid_argument("RemainingMesh: fraction must lie in [0, 1)");
  const int first = std::min(mesh.SegmentAt(2.0 * fraction - 1.0), mesh.NumSegments() - 1);
  std::vector<double> breaks = {0.0};
  std::vector<int> degrees = {mesh.Degree(first)};
  int next = first + 1;
  // Less than half of the segment holding `fraction` is left: it joins the next.
  if (next < mesh.NumSegments() &&
      mesh.Break(next) - fraction < 0.5 * mesh.Fraction(first)) {
    degrees[0] = std::max(degrees[0], mesh.Degree(next));
    ++next;
  }
  for (int s = next; s < mesh.NumSegments(); ++s) {
    breaks.push_back((mesh.Break(s) - fraction) / (1.0 - fraction));
    degrees.push_back(mesh.Degree(s));
  }
  breaks.push_back(1.0);
  return Mesh(std::move(breaks), std::move(degrees), mesh.zero_mode());
}

}  // namespace cavopt
