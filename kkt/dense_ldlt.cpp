#include "kkt/dense_ldlt.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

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
ColumnMax Scan(const Front& f, int k, int nfs, int j, int skip) {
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
  for (int i = j + 1; i < f.m; ++i) {
    if (i == skip) continue;
    const double v = std::abs(f(i, j));
    c.all = std::max(c.all, v);
    if (i < nfs && v > c.fs) {
      c.fs = v;
      c.fs_row = i;
    }
  }
  return c;
}

// Eliminates the 1x1 pivot at k: updates the fully summed columns to its
// right (all rows) and scales its column to L's.
void Eliminate1(const Front& f, int k, int nfs) {
  const double d = f(k, k);
  for (int c = k + 1; c < nfs; ++c) {
    const double l = f(c, k) / d;
    if (l == 0.0) continue;
    double* col = &f(0, c);
    const double* piv = &f(0, k);
    for (int i = c; i < f.m; ++i) col[i] -= piv[i] * l;
  }
  for (int i = k + 1; i < f.m; ++i) f(i, k) /= d;
}

void Eliminate2(const Front& f, int k, int nfs) {
  const double a11 = f(k, k), a21 = f(k + 1, k), a22 = f(k + 1, k + 1);
  const double det = a11 * a22 - a21 * a21;
  const double i11 = a22 / det, i21 = -a21 / det, i22 = a11 / det;
  for (int c = k + 2; c < nfs; ++c) {
    const double x = f(c, k), y = f(c, k + 1);
    const double l1 = x * i11 + y * i21, l2 = x * i21 + y * i22;
    if (l1 == 0.0 && l2 == 0.0) continue;
    double* col = &f(0, c);
    const double* p1 = &f(0, k);
    const double* p2 = &f(0, k + 1);
    for (int i = c; i < f.m; ++i) col[i] -= p1[i] * l1 + p2[i] * l2;
  }
  for (int i = k + 2; i < f.m; ++i) {
    const double x = f(i, k), y = f(i, k + 1);
    f(i, k) = x * i11 + y * i21;
    f(i, k + 1) = x * i21 + y * i22;
  }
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
  int k = 0;
  while (k < nfs) {
    // Threshold search over the remaining fully summed columns, in order.
    int kind = 0, j1 = -1, j2 = -1;
    for (int j = k; j < nfs && kind == 0; ++j) {
      const ColumnMax cj = Scan(f, k, nfs, j, -1);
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
      Eliminate1(f, k, nfs);
      k += 1;
    } else {
      // j1 < j2: move j1 to k first (j2 > j1 >= k does not move), then j2.
      Swap(f, k, j1, order);
      Swap(f, k + 1, j2, order);
      Count2(f(k, k), f(k + 1, k), f(k + 1, k + 1), &res);
      kinds[k] = PivotKind::kTwoFirst;
      kinds[k + 1] = PivotKind::kTwoSecond;
      Eliminate2(f, k, nfs);
      k += 2;
    }
  }
  res.eliminated = k;
  res.flops = FrontFlops(m, k);

  // The contribution block: C -= L21 D L21^T, one BLAS-3 product.
  const int nc = m - nfs;
  if (k > 0 && nc > 0) {
    work->resize(static_cast<size_t>(nc) * k);
    Eigen::Map<Eigen::MatrixXd> w(work->data(), nc, k);
    using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
    Block l21(&f(nfs, 0), nc, k, Eigen::OuterStride<>(ld));
    for (int t = 0; t < k; ++t) {
      if (kinds[t] == PivotKind::kOne) {
        w.col(t) = l21.col(t) * f(t, t);
      } else if (kinds[t] == PivotKind::kTwoFirst) {
        const double a11 = f(t, t), a21 = f(t + 1, t), a22 = f(t + 1, t + 1);
        w.col(t) = l21.col(t) * a11 + l21.col(t + 1) * a21;
        w.col(t + 1) = l21.col(t) * a21 + l21.col(t + 1) * a22;
      } else if (kinds[t] == PivotKind::kZero) {
        w.col(t).setZero();
      }
    }
    Block c(&f(nfs, nfs), nc, nc, Eigen::OuterStride<>(ld));
    c.triangularView<Eigen::Lower>() -= w * l21.transpose();
  }
  return res;
}

}  // namespace cavopt::kkt
