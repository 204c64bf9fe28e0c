#include "kkt/dense_ldlt.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "kkt/blas_update.hpp"
#include "kkt/front_kernels.hpp"
#include "kkt/symbolic_analysis.hpp"

namespace cavopt::kkt {

namespace {

struct Front {
  double* a;
  int ld, m;
  double& operator()(int i, int j) const { return a[i + static_cast<size_t>(j) * ld]; }
};

// Symmetric exchange of rows and columns p < q, lower triangle stored; the
// already eliminated columns' rows are exchanged too (L follows the order).
void Swap(const Front& f, int p, int q, int* order) {
  if (p == q) return;
  for (int c = 0; c < p; ++c) std::swap(f(p, c), f(q, c));
  std::swap(f(p, p), f(q, q));
  for (int k = p + 1; k < q; ++k) std::swap(f(k, p), f(q, k));
  for (int r = q + 1; r < f.m; ++r) std::swap(f(r, p), f(r, q));
  std::swap(order[p], order[q]);
}

// The largest |entry| of column j among the remaining rows (k..m-1) other
// than j and `skip`; and the largest among the fully summed ones (k..nfs-1),
// with its row.
struct ColumnMax {
  double all = 0, fs = 0;
  int fs_row = -1;
};
ColumnMax Scan(const Front& f, int k, int nfs, int j, int skip) {  // nfs: partners below it
  ColumnMax c;
  for (int i = k; i < j; ++i) {  // row j of earlier columns: entries (j, i)
    if (i == skip) continue;
    const double v = std::abs(f(j, i));
    c.all = std::max(c.all, v);
    if (v > c.fs) {
      c.fs = v;
      c.fs_row = i;
    }
  }
  // Fully summed rows below j (where `skip` is), then the others at once.
  const int fs_end = std::min(nfs, f.m);
  for (int i = j + 1; i < fs_end; ++i) {
    if (i == skip) continue;
    const double v = std::abs(f(i, j));
    c.all = std::max(c.all, v);
    if (v > c.fs) {
      c.fs = v;
      c.fs_row = i;
    }
  }
  const int from = std::max(j + 1, fs_end);
  c.all = std::max(c.all, AbsMax(f.m - from, &f(from, j)));
  return c;
}

// Eliminates the 1x1 pivot at k: updates the fully summed columns to its
// right (all rows) and scales its column to L's.
void Eliminate1(const Front& f, int k, int nfs) {  // nfs: the block's end
  const double d = f(k, k);
  for (int c = k + 1; c < nfs; ++c) {
    const double l = f(c, k) / d;
    if (l == 0.0) continue;
    AxpyMinus(f.m - c, l, &f(c, k), &f(c, c));
  }
  Scale(f.m - k - 1, 1.0 / d, &f(k + 1, k));
}

void Eliminate2(const Front& f, int k, int nfs) {  // nfs: the block's end
  const double a11 = f(k, k), a21 = f(k + 1, k), a22 = f(k + 1, k + 1);
  const double det = a11 * a22 - a21 * a21;
  const double i11 = a22 / det, i21 = -a21 / det, i22 = a11 / det;
  for (int c = k + 2; c < nfs; ++c) {
    const double x = f(c, k), y = f(c, k + 1);
    const double l1 = x * i11 + y * i21, l2 = x * i21 + y * i22;
    if (l1 == 0.0 && l2 == 0.0) continue;
    Axpy2Minus(f.m - c, l1, &f(c, k), l2, &f(c, k + 1), &f(c, c));
  }
  for (int i = k + 2; i < f.m; ++i) {
    const double x = f(i, k), y = f(i, k + 1);
    f(i, k) = x * i11 + y * i21;
    f(i, k + 1) = x * i21 + y * i22;
  }
}

// W = L D for pivots [t0, t1) over rows [r0, m): the update of a later
// column c is -L(:, t) W(c, t)^T.
void LTimesD(const Front& f, const PivotKind* kinds, int t0, int t1, int r0,
             Eigen::Map<Eigen::MatrixXd>* w) {
  using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  const int rows = f.m - r0;
  Block l(&f(r0, t0), rows, t1 - t0, Eigen::OuterStride<>(f.ld));
  for (int t = t0; t < t1; ++t) {
    const int c = t - t0;
    if (kinds[t] == PivotKind::kOne) {
      w->col(c) = l.col(c) * f(t, t);
    } else if (kinds[t] == PivotKind::kTwoFirst) {
      const double a11 = f(t, t), a21 = f(t + 1, t), a22 = f(t + 1, t + 1);
      w->col(c) = l.col(c) * a11 + l.col(c + 1) * a21;
      w->col(c + 1) = l.col(c) * a21 + l.col(c + 1) * a22;
    } else if (kinds[t] == PivotKind::kZero) {
      w->col(c).setZero();
    }
  }
}

// Applies the pivots [t0, t1) to the fully summed columns [c0, c1), all
// their rows from c0 (one BLAS-3 product; the upper part of the square is
// unused storage).
void UpdateColumns(const Front& f, const PivotKind* kinds, int t0, int t1, int c0, int c1,
                   std::vector<double>* work) {
  if (t1 <= t0 || c1 <= c0) return;
  const int rows = f.m - c0;
  work->resize(static_cast<size_t>(rows) * (t1 - t0));
  Eigen::Map<Eigen::MatrixXd> w(work->data(), rows, t1 - t0);
  LTimesD(f, kinds, t0, t1, c0, &w);
  // Rows [c0, m) of columns [c0, c1): the square's upper part is unused storage.
  GemmMinusAbt(rows, c1 - c0, t1 - t0, &f(c0, t0), f.ld, w.data(), rows, &f(c0, c0), f.ld);
}

// The contribution block (rows and columns nfs..m-1) receives the `k`
// pivots: C -= W L21^T with W = L21 D.
void UpdateContribution(const Front& f, const PivotKind* kinds, int k, int nfs,
                        std::vector<double>* work) {
  const int nc = f.m - nfs;
  if (k <= 0 || nc <= 0) return;
  work->resize(static_cast<size_t>(nc) * k);
  Eigen::Map<Eigen::MatrixXd> w(work->data(), nc, k);
  LTimesD(f, kinds, 0, k, nfs, &w);
  GemmMinusAbtLower(nc, nc, k, w.data(), nc, &f(nfs, 0), f.ld, &f(nfs, nfs), f.ld);
}

void Count1(double d, FrontResult* r) { (d > 0 ? r->positive : r->negative)++; }
void Count2(double a11, double a21, double a22, FrontResult* r) {
  const double det = a11 * a22 - a21 * a21;
  if (det < 0) {
    ++r->positive;
    ++r->negative;
  } else if (a11 > 0) {
    r->positive += 2;
  } else {
    r->negative += 2;
  }
  ++r->two_by_two;
}

}  // namespace

FrontResult FactorFront(double* a, int ld, int m, int nfs, bool root, double threshold,
                        double zero_tolerance, int* order, PivotKind* kinds,
                        std::vector<double>* work) {
  const Front f{a, ld, m};
  FrontResult res;
  for (int i = 0; i < m; ++i) order[i] = i;
  const double u = threshold;
  constexpr double kAlpha = 0.6403882032022076;  // (1 + sqrt(17)) / 8, Bunch-Kaufman
  // Blocked: pivots are sought within a block of fully summed columns kept
  // up to date; the rest of the panel receives the block's pivots at once
  // (BLAS-3) when the block is done or has no acceptable pivot left.
  constexpr int kBlock = 32;
  int k = 0, b0 = 0, b1 = std::min(nfs, kBlock);
  while (k < nfs) {
    if (k == b1) {  // block done: update the rest, open the next
      UpdateColumns(f, kinds, b0, k, b1, nfs, work);
      b0 = k;
      b1 = std::min(nfs, k + kBlock);
    }
    // Threshold search over the block's remaining columns, in order.
    int kind = 0, j1 = -1, j2 = -1;
    for (int j = k; j < b1 && kind == 0; ++j) {
      const ColumnMax cj = Scan(f, k, b1, j, -1);
      const double ajj = std::abs(f(j, j));
      if (ajj > zero_tolerance && ajj >= u * cj.all) {
        kind = 1;
        j1 = j;
        break;
      }
      if (cj.fs_row < 0 || cj.fs <= zero_tolerance) continue;
      const int r = cj.fs_row;
      const double ajr = r < j ? f(j, r) : f(r, j), arr = f(r, r), av = f(j, j);
      const double det = av * arr - ajr * ajr;
      if (!(std::abs(det) > zero_tolerance * zero_tolerance) || !std::isfinite(det)) continue;
      const double mj = Scan(f, k, nfs, j, r).all, mr = Scan(f, k, nfs, r, j).all;
      const double bound = std::abs(det) / u;
      if (std::abs(arr) * mj + std::abs(ajr) * mr <= bound &&
          std::abs(ajr) * mj + std::abs(av) * mr <= bound) {
        kind = 2;
        j1 = std::min(j, r);
        j2 = std::max(j, r);
      }
    }
    if (kind == 0 && b1 < nfs) {  // widen the block over fresh columns and retry
      UpdateColumns(f, kinds, b0, k, b1, nfs, work);
      b0 = k;
      b1 = std::min(nfs, std::max(b1, k) + kBlock);
      continue;
    }
    if (kind == 0 && root) {
      // Nothing passes and nothing is above: Bunch-Kaufman on column k.
      const ColumnMax ck = Scan(f, k, nfs, k, -1);
      const double akk = std::abs(f(k, k));
      if (std::max(akk, ck.all) <= zero_tolerance || ck.fs_row < 0) {
        if (std::max(akk, ck.all) > zero_tolerance) {  // only non-fully-summed rows: cannot occur at a root
          kind = 1;
          j1 = k;
        } else {
          for (int i = k; i < m; ++i) f(i, k) = 0.0;
          kinds[k] = PivotKind::kZero;
          ++res.zero;
          ++k;
          continue;
        }
      } else if (akk >= kAlpha * ck.all) {
        kind = 1;
        j1 = k;
      } else {
        const int r = ck.fs_row;
        const double sigma = Scan(f, k, nfs, r, -1).all;
        if (akk * sigma >= kAlpha * ck.all * ck.all) {
          kind = 1;
          j1 = k;
        } else if (std::abs(f(r, r)) >= kAlpha * sigma) {
          kind = 1;
          j1 = r;
        } else {
          kind = 2;
          j1 = k;
          j2 = r;
        }
      }
    }
    if (kind == 0) break;  // the rest is delayed to the parent
    if (kind == 1) {
      Swap(f, k, j1, order);
      Count1(f(k, k), &res);
      kinds[k] = PivotKind::kOne;
      Eliminate1(f, k, b1);
      k += 1;
    } else {
      // j1 < j2: move j1 to k first (j2 > j1 >= k does not move), then j2.
      Swap(f, k, j1, order);
      Swap(f, k + 1, j2, order);
      Count2(f(k, k), f(k + 1, k), f(k + 1, k + 1), &res);
      kinds[k] = PivotKind::kTwoFirst;
      kinds[k + 1] = PivotKind::kTwoSecond;
      Eliminate2(f, k, b1);
      k += 2;
    }
  }
  // Here b1 == nfs (a block only stops early at its end): every
  // uneliminated fully summed column is up to date.
  res.eliminated = k;
  res.flops = FrontFlops(m, k);

  // The contribution block: C -= L21 D L21^T, one BLAS-3 product.
  UpdateContribution(f, kinds, k, nfs, work);
  return res;
}

}  // namespace cavopt::kkt
