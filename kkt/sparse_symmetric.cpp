#include "kkt/sparse_symmetric.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cavopt::kkt {

bool SparseSymmetric::FromTriplets(int n, const std::vector<int>& rows,
                                   const std::vector<int>& cols, const std::vector<double>& vals,
                                   SparseSymmetric* out, std::vector<int>* position,
                                   std::string* why) {
  const size_t ne = rows.size();
  if (cols.size() != ne || (!vals.empty() && vals.size() != ne) || n < 0) {
    if (why) *why = "triplets: rows, cols and values differ in length";
    return false;
  }
  std::vector<int> lo_row(ne), lo_col(ne);
  for (size_t k = 0; k < ne; ++k) {
    if (rows[k] < 0 || rows[k] >= n || cols[k] < 0 || cols[k] >= n) {
      if (why) *why = "triplets: index out of range at entry " + std::to_string(k);
      return false;
    }
    lo_row[k] = std::max(rows[k], cols[k]);
    lo_col[k] = std::min(rows[k], cols[k]);
  }
  // Sort by (column, row), stable so that duplicates keep their order.
  std::vector<int> order(ne);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return lo_col[a] != lo_col[b] ? lo_col[a] < lo_col[b] : lo_row[a] < lo_row[b];
  });
  SparseSymmetric m;
  m.n = n;
  m.col_ptr.assign(n + 1, 0);
  std::vector<int> pos(ne);
  for (size_t t = 0; t < ne; ++t) {
    const int k = order[t];
    if (t == 0 || lo_col[k] != lo_col[order[t - 1]] || lo_row[k] != lo_row[order[t - 1]]) {
      m.row_idx.push_back(lo_row[k]);
      m.values.push_back(0.0);
      ++m.col_ptr[lo_col[k] + 1];
    }
    pos[k] = static_cast<int>(m.row_idx.size()) - 1;
    if (!vals.empty()) m.values.back() += vals[k];
  }
  for (int j = 0; j < n; ++j) m.col_ptr[j + 1] += m.col_ptr[j];
  *out = std::move(m);
  if (position) *position = std::move(pos);
  return true;
}

void SparseSymmetric::Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const {
  y->setZero(n);
  for (int j = 0; j < n; ++j) {
    for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
      const int i = row_idx[p];
      (*y)(i) += values[p] * x(j);
      if (i != j) (*y)(j) += values[p] * x(i);
    }
  }
}

Eigen::MatrixXd SparseSymmetric::ToDense() const {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
      a(row_idx[p], j) = values[p];
      a(j, row_idx[p]) = values[p];
    }
  return a;
}

double SparseSymmetric::MaxAbs() const {
  double m = 0.0;
  for (double v : values) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace cavopt::kkt
