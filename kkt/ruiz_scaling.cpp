#include "kkt/ruiz_scaling.hpp"

#include <algorithm>
#include <cmath>

namespace cavopt::kkt {

void RuizScale(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
               const std::vector<double>& values, int sweeps, std::vector<double>* scale,
               std::vector<double>* scaled, std::vector<double>* row_max) {
  scale->assign(n, 1.0);
  scaled->assign(values.begin(), values.end());
  row_max->assign(2 * static_cast<size_t>(n), 0.0);
  double* m = row_max->data();  // this sweep's row maxima
  double* d = m + n;            // this sweep's factors
  double* v = scaled->data();
  // Column j's own maximum in a register; rows i > j scattered. (Row j
  // gets its entries of earlier columns before column j is reached.)
  for (int j = 0; j < n; ++j) {
    double cmax = 0;
    for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
      const int i = row_idx[p];
      const double x = std::abs(v[p]);
      m[i] = std::max(m[i], x);
      cmax = std::max(cmax, x);
    }
    m[j] = std::max(m[j], cmax);
  }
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
    // One pass: scale the values and take the next sweep's row maxima.
    const bool last = sweep + 1 == sweeps;
    for (int j = 0; j < n; ++j) {
      const double dj = d[j];
      double cmax = 0;
      for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
        const int i = row_idx[p];
        v[p] *= d[i] * dj;
        if (last) continue;
        const double x = std::abs(v[p]);
        m[i] = std::max(m[i], x);
        cmax = std::max(cmax, x);
      }
      m[j] = std::max(m[j], cmax);
    }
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
