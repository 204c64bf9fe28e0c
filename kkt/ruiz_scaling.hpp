// Symmetric Ruiz equilibration of a sparse symmetric matrix: a positive
// diagonal S with every row of S A S having its largest entry near 1.
//
// Why: Ipopt's KKT matrices mix entries of 1e-8 and 1e+8 (barrier terms,
// row scales), so a relative pivot threshold on A itself delays thousands of
// pivots; on S A S the test is scale free. The inertia of S A S is A's
// (congruence). The analysis also pairs zero diagonals on S A S, so that
// the pairs it keeps are those the threshold test will accept.
#pragma once

#include <vector>

#include "kkt/sparse_symmetric.hpp"
#include "kkt/worker_threads.hpp"

namespace cavopt::kkt {

/// Computes S (`scale`, n entries) and S A S's values (`scaled`, in the
/// CSC order of `col_ptr`/`row_idx`) from A's lower-triangle values, in at
/// most `sweeps` sweeps (stopping once every row maximum is within 10 % of
/// 1). `row_max` is scratch. Rows that are entirely zero keep scale 1.
/// `workers`: the columns split among its threads (the same bits).
void RuizScale(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
               const std::vector<double>& values, int sweeps, std::vector<double>* scale,
               std::vector<double>* scaled, std::vector<double>* row_max,
               WorkerThreads* workers = nullptr);

/// The same for a SparseSymmetric: `out` gets a's pattern and S A S's values.
void RuizScale(const SparseSymmetric& a, int sweeps, std::vector<double>* scale,
               SparseSymmetric* out);

}  // namespace cavopt::kkt
