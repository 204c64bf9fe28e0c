// The mesh of a segmented LGL transcription (issue 12): K segments on the
// normalized time s = t / tf in [0, 1], each an LGL grid of its own degree.
// Adjacent segments share their boundary node, so the mesh has
// sum(degree) + 1 nodes. One segment is the thesis's global LGL grid.
#pragma once

#include <string>
#include <vector>

namespace cavopt {

class Mesh {
 public:
  /// One global segment of degree n (the thesis's transcription, spec §6).
  static Mesh Single(int degree);
  /// K equal segments sharing `total_nodes` nodes as evenly as possible
  /// (degrees differ by at most one, the larger ones first), with the zero
  /// mode (see zero_mode()).
  static Mesh Uniform(int segments, int total_nodes, bool zero_mode);

  Mesh() = default;
  /// breaks: K + 1 fractions of tf, 0 = b_0 < b_1 < ... < b_K = 1;
  /// degrees: K entries >= 1. Throws std::invalid_argument if not so.
  Mesh(std::vector<double> breaks, std::vector<int> degrees, bool zero_mode = true);

  int NumSegments() const { return static_cast<int>(degrees_.size()); }
  int NumNodes() const { return nodes_; }
  int Degree(int s) const { return degrees_[s]; }
  /// Global index of segment s's first node.
  int Offset(int s) const { return offsets_[s]; }
  double Break(int s) const { return breaks_[s]; }
  double Fraction(int s) const { return breaks_[s + 1] - breaks_[s]; }
  const std::vector<double>& breaks() const { return breaks_; }
  const std::vector<int>& degrees() const { return degrees_; }
  /// Whether each segment's defects carry one free multiple of L_N(tau_k)
  /// per state (the "zero mode", Abadia-Doyle, Hager & Rao 2025; YAPSS). LGL
  /// collocation at all N + 1 nodes of a degree-N polynomial asks one
  /// condition too many per state and segment (D has rank N); on one long
  /// segment the controls absorb it, on many short ones it starves them. The
  /// thesis's single segment has none.
  bool zero_mode() const { return zero_mode_; }

  /// Global tau in [-1, 1] (tau = 2 s - 1) of local tau in segment s. With one
  /// segment both are the same number, bit for bit.
  double GlobalTau(int s, double local_tau) const;
  double LocalTau(int s, double global_tau) const;
  /// The segment holding global tau (the later one at a shared node).
  int SegmentAt(double global_tau) const;
  /// The segment a node belongs to for tables: the first one holding it.
  int SegmentOfNode(int node) const;

  bool operator==(const Mesh& o) const {
    return breaks_ == o.breaks_ && degrees_ == o.degrees_ && zero_mode_ == o.zero_mode_;
  }
  /// "K=3 [0 0.25 0.6 1] N=(5 7 5)".
  std::string Describe() const;
  bool IsValid(std::string* why) const;

 private:
  std::vector<double> breaks_ = {0.0, 1.0};
  std::vector<int> degrees_ = {1};
  std::vector<int> offsets_ = {0};
  int nodes_ = 2;
  bool zero_mode_ = false;
};

/// The mesh of the rest of a horizon from `fraction` (of tf, in [0, 1)) on,
/// on the rest's own normalized time: the breaks after `fraction` rescaled
/// onto [0, 1], each segment keeping its degree. The segment holding
/// `fraction` keeps what is left of it while that is at least half of it;
/// less, and it joins the next one, at the larger of the two degrees (so a
/// shrinking horizon sheds segments one at a time, never resolution).
/// Guidance re-solves fly the remaining flight on the mesh of the plan they
/// replace (issue 35). Throws std::invalid_argument outside [0, 1).
Mesh RemainingMesh(const Mesh& mesh, double fraction);

}  // namespace cavopt
