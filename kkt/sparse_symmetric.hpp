// A sparse symmetric matrix by its lower triangle in compressed columns
// (CSC): the input of the KKT factorization.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace cavopt::kkt {

/// Lower triangle (row >= column) in CSC, rows sorted within a column, no
/// duplicates. Symmetric: the upper triangle is implied.
struct SparseSymmetric {
  int n = 0;
  std::vector<int> col_ptr;  // n + 1
  std::vector<int> row_idx;  // col_ptr[n]
  std::vector<double> values;

  int NumNonZeros() const { return static_cast<int>(row_idx.size()); }

  /// From 0-based triplets of either triangle (an entry (i, j) and (j, i)
  /// are the same), duplicates summed. `position` (if given) receives for
  /// each triplet the index of its entry in `values`, to scatter later values
  /// of the same pattern. False (with why) on an index out of range.
  static bool FromTriplets(int n, const std::vector<int>& rows, const std::vector<int>& cols,
                           const std::vector<double>& vals, SparseSymmetric* out,
                           std::vector<int>* position, std::string* why);

  /// y = A x (both triangles).
  void Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const;
  Eigen::MatrixXd ToDense() const;
  double MaxAbs() const;
};

}  // namespace cavopt::kkt
