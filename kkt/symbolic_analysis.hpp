// The symbolic phase of the multifrontal LDL^T: ordering, elimination tree,
// postorder, supernodes (fronts) with amalgamation, and the map from each
// matrix entry to its place in a front. Done once per sparsity pattern and
// reused by every numeric factorization of that pattern.
//
// Ordering: AMD (Eigen's, from CSparse's algorithm), which puts dense rows
// such as the final-time column and the heat-load-integral row last, where
// they belong in the border; then a postorder of the elimination tree so
// that every front's columns are contiguous and children precede parents.
// Amalgamation: a front is merged into its parent when the parent's first
// column follows its last and both eliminate fewer than `amalgamation`
// columns (MA57's ICNTL(12) rule): fewer, larger fronts for dense kernels, at
// the price of some explicit zeros.
#pragma once

#include <string>
#include <vector>

#include "kkt/sparse_symmetric.hpp"

namespace cavopt::kkt {

struct SymbolicOptions {
  enum class Ordering { kAmd, kNatural };
  Ordering ordering = Ordering::kAmd;
  /// Merge a front into its parent while both eliminate fewer columns.
  int amalgamation = 16;
  /// Pair each column with a (near) zero diagonal in the analyzed matrix's
  /// values (a constraint row of a KKT matrix) with a neighbour, order the
  /// pair as one node (AMD on the compressed graph) and keep it in one
  /// front, so that the 2x2 pivot it needs is fully summed together.
  /// Without it AMD eliminates such rows before any of their variables,
  /// they cannot be pivoted and are delayed, front after front (Ipopt's KKT
  /// at M = 25: 1472 delays, 6x the predicted flops). The pairs are a
  /// matching: first every neighbour whose only zero-diagonal neighbour is
  /// this column (a slack, a control rate in its one defect row), then the
  /// largest entries first, then augmenting paths until every zero column
  /// that can have a partner has one. Give the analysis the equilibrated
  /// values (LdltFactorization does): "largest" then means what the
  /// threshold test will see.
  bool pair_zero_diagonals = true;
  /// A diagonal at most this times its column's largest entry is "zero".
  double zero_diagonal_ratio = 1e-10;

  bool IsValid(std::string* why) const;
};

/// The zero-diagonal pairs of a matrix (SymbolicOptions::pair_zero_diagonals):
/// partner[j] the column paired with j (-1: none), zero_side[j] = 1 for a
/// pair's zero-diagonal member.
struct ZeroDiagonalPairing {
  std::vector<int> partner;
  std::vector<char> zero_side;
  int pairs = 0;
  bool operator==(const ZeroDiagonalPairing&) const = default;
};

/// The fronts of a pattern, in postorder (children before parents).
/// Columns are numbered in the pivot order: new index k is old `perm[k]`.
struct SymbolicAnalysis {
  int n = 0;
  std::vector<int> perm;     // perm[new] = old
  std::vector<int> inverse;  // inverse[old] = new
  int pairs = 0;             // zero-diagonal pairs kept together

  // Front s eliminates columns first[s] .. first[s+1]-1 (new numbering); its
  // other rows are struct_rows[struct_ptr[s] .. struct_ptr[s+1]), ascending.
  std::vector<int> first;      // number of fronts + 1
  std::vector<int> parent;     // -1 at a root
  std::vector<int> child_ptr;  // children of s: children[child_ptr[s] .. child_ptr[s+1])
  std::vector<int> children;
  std::vector<int> struct_ptr, struct_rows;

  // The matrix entries of front s (CSC positions of the input pattern):
  // entry_pos[entry_ptr[s] .. entry_ptr[s+1]), at local column entry_col and
  // local row entry_row, counted over [own columns, struct rows] (a delayed
  // pivot from a child shifts the struct rows; the numeric phase adds it).
  std::vector<int> entry_ptr, entry_pos, entry_col, entry_row;

  // Predicted without delayed pivots.
  double flops = 0;            // multiply-adds counted as 2
  long long factor_nonzeros = 0;  // strictly lower L plus the diagonal
  int max_front = 0;

  int NumFronts() const { return static_cast<int>(first.size()) - 1; }
  int Columns(int s) const { return first[s + 1] - first[s]; }
  int StructSize(int s) const { return struct_ptr[s + 1] - struct_ptr[s]; }

  /// Analyzes the pattern of `a`; its values are read only to choose the
  /// zero-diagonal pairs (options.pair_zero_diagonals).
  static bool Analyze(const SparseSymmetric& a, const SymbolicOptions& options,
                      SymbolicAnalysis* out, std::string* why);
  /// The pairs Analyze chooses for `a` (cheap beside the rest of the
  /// analysis, which depends on the values only through them).
  static ZeroDiagonalPairing ChoosePairs(const SparseSymmetric& a, const SymbolicOptions& options);
  /// Whether `pairing` (chosen on earlier values of a's pattern) still
  /// serves a's values: every zero diagonal is paired, and every pair's
  /// entry can carry a pivot (not negligible beside its columns' largest).
  /// Other pairs than ChoosePairs' would make only cost delays, never a
  /// wrong inertia: the numeric phase pivots on the values.
  static bool PairsStillHold(const SparseSymmetric& a, const SymbolicOptions& options,
                             const ZeroDiagonalPairing& pairing);
  /// Analyze with the pairs given (ChoosePairs' for the same matrix: the
  /// same result as Analyze).
  static bool Analyze(const SparseSymmetric& a, const SymbolicOptions& options,
                      const ZeroDiagonalPairing& pairing, SymbolicAnalysis* out, std::string* why);
};

/// The flops of eliminating `pivots` columns of a dense front of `rows`
/// rows (LDL^T of the lower triangle), the count both phases report.
double FrontFlops(int rows, int pivots);

}  // namespace cavopt::kkt
