// LDL^T of the fully summed columns of one dense front, with threshold
// 1x1/2x2 pivoting (Duff-Reid, as MA57 and MA27 do it).
//
// The front is symmetric, its lower triangle stored by columns (leading
// dimension ld, m rows). Its first nfs columns are fully summed: they may
// be eliminated here; the others only receive the update (their Schur
// complement is the contribution block passed to the parent front).
//
// A candidate column j (1x1) is accepted if |a_jj| >= u * max_{i!=j} |a_ij|
// over all remaining rows, fully summed or not; a 2x2 pivot (j, r), r the
// largest fully summed entry of column j, if |P^-1| * (column maxima
// outside P) <= 1/u componentwise. The bound keeps the growth of the
// entries at most 1 + 1/u per pivot, which is what makes the inertia of D
// the inertia of A (Sylvester) and keeps Ipopt's iterative refinement
// working. Candidates are tried in column order, so the result is a
// function of the values alone (deterministic). Columns for which no pivot
// passes are left uneliminated: delayed to the parent front. In a root
// front (nothing above) the rest is eliminated by Bunch-Kaufman pivoting
// (bounded growth without a threshold); a column that is zero there (every
// entry at most zero_tolerance) is a zero pivot: the matrix is singular.
#pragma once

#include <vector>

namespace cavopt::kkt {

/// How pivot k of a front was taken.
enum class PivotKind : signed char { kOne = 1, kTwoFirst = 2, kTwoSecond = 3, kZero = 0 };

struct FrontResult {
  int eliminated = 0;  // pivots taken (a 2x2 counts 2); the first `eliminated` rows after `order`
  int positive = 0, negative = 0, zero = 0;
  int two_by_two = 0;  // 2x2 blocks
  double flops = 0;
};

/// Factorizes in place. On return, for pivots k < eliminated: a(k, k) is
/// D's diagonal, a(k+1, k) D's off-diagonal at a 2x2 pivot's first column
/// (where L's entry is 0), the other a(i, k), i > k, L's (unit lower)
/// entries; columns eliminated..m-1 hold the Schur complement's lower
/// triangle. order[i] is the original local index of row i after the
/// symmetric swaps (rows >= nfs never move). kinds[k] for k < eliminated.
/// `work` is scratch, grown as needed.
FrontResult FactorFront(double* a, int ld, int m, int nfs, bool root, double threshold,
                        double zero_tolerance, int* order, PivotKind* kinds,
                        std::vector<double>* work);

}  // namespace cavopt::kkt
