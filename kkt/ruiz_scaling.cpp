#include "kkt/ruiz_scaling.hpp"

#include <algorithm>
#include <cmath>

namespace cavopt::kkt {

namespace {

// Columns [cut[t], cut[t + 1]) go to thread t: about the same number of
// entries each.
std::vector<int> ColumnCuts(int n, const std::vector<int>& col_ptr, int threads) {
  std::vector<int> cut(threads + 1, n);
  cut[0] = 0;
  const long long nnz = col_ptr[n];
  for (int t = 1, j = 0; t < threads; ++t) {
    while (j < n && col_ptr[j] < nnz * t / threads) ++j;
    cut[t] = j;
  }
  return cut;
}

}  // namespace

void RuizScale(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
               const std::vector<double>& values, int sweeps, std::vector<double>* scale,
               std::vector<double>* scaled, std::vector<double>* row_max, WorkerThreads* workers) {
  const int threads = workers ? workers->Helpers() + 1 : 1;
  scale->assign(n, 1.0);
  scaled->assign(values.begin(), values.end());
  // Each thread's row maxima (n each), then this sweep's factors.
  row_max->assign((threads + 1) * static_cast<size_t>(n), 0.0);
  double* d = row_max->data() + static_cast<size_t>(threads) * n;
  double* v = scaled->data();
  const std::vector<int> cut = ColumnCuts(n, col_ptr, threads);
  // One pass over thread t's columns: scale the values by this sweep's
  // factors (not in the first pass) and take their row maxima (not in the
  // last). Column j's own maximum in a register; rows i > j scattered. A
  // maximum is exact, so the threads' maxima combine to the same bits in
  // any order.
  auto pass = [&](int t, bool scale_values, bool take_max) {
    double* m = row_max->data() + static_cast<size_t>(t) * n;
    for (int j = cut[t]; j < cut[t + 1]; ++j) {
      const double dj = d[j];
      double cmax = 0;
      for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
        const int i = row_idx[p];
        if (scale_values) v[p] *= d[i] * dj;
        if (!take_max) continue;
        const double x = std::abs(v[p]);
        m[i] = std::max(m[i], x);
        cmax = std::max(cmax, x);
      }
      m[j] = std::max(m[j], cmax);
    }
  };
  auto run = [&](bool scale_values, bool take_max) {
    if (threads == 1) {
      pass(0, scale_values, take_max);
    } else {
      workers->Run([&](int t) { pass(t, scale_values, take_max); });
      double* m = row_max->data();  // thread 0's array gets the maxima
      for (int t = 1; t < threads; ++t) {
        double* mt = row_max->data() + static_cast<size_t>(t) * n;
        for (int i = 0; i < n; ++i) {
          m[i] = std::max(m[i], mt[i]);
          mt[i] = 0.0;
        }
      }
    }
  };
  run(false, true);
  double* m = row_max->data();
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    bool done = true;
    for (int i = 0; i < n; ++i) {
      if (m[i] > 0) {
        if (std::abs(m[i] - 1.0) > 0.1) done = false;
        d[i] = 1.0 / std::sqrt(m[i]);
      } else {
        d[i] = 1.0;
      }
      m[i] = 0.0;
    }
    if (done) break;  // S A S is already equilibrated: no update needed
    for (int i = 0; i < n; ++i) (*scale)[i] *= d[i];
    run(true, sweep + 1 < sweeps);  // the last sweep's maxima are not needed
  }
}

void RuizScale(const SparseSymmetric& a, int sweeps, std::vector<double>* scale,
               SparseSymmetric* out) {
  std::vector<double> work;
  out->n = a.n;
  out->col_ptr = a.col_ptr;
  out->row_idx = a.row_idx;
  RuizScale(a.n, a.col_ptr, a.row_idx, a.values, sweeps, scale, &out->values, &work);
}

}  // namespace cavopt::kkt
