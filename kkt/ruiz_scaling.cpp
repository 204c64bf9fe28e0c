#include "kkt/ruiz_scaling.hpp"

#include <algorithm>
#include <cmath>

namespace cavopt::kkt {

void RuizScale(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
               const std::vector<double>& values, int sweeps, std::vector<double>* scale,
               std::vector<double>* scaled, std::vector<double>* row_max) {
  scale->assign(n, 1.0);
  scaled->assign(values.begin(), values.end());
  std::vector<double>& m = *row_max;
  double* v = scaled->data();
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    m.assign(n, 0.0);
    for (int j = 0; j < n; ++j)
      for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
        const int i = row_idx[p];
        const double x = std::abs(v[p]);
        m[i] = std::max(m[i], x);
        m[j] = std::max(m[j], x);
      }
    bool done = true;
    for (int i = 0; i < n; ++i) {
      if (m[i] > 0) {
        if (std::abs(m[i] - 1.0) > 0.1) done = false;
        m[i] = 1.0 / std::sqrt(m[i]);
      } else {
        m[i] = 1.0;
      }
    }
    if (done) break;  // S A S is already equilibrated: no update needed
    for (int i = 0; i < n; ++i) (*scale)[i] *= m[i];
    for (int j = 0; j < n; ++j)
      for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) v[p] *= m[row_idx[p]] * m[j];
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
