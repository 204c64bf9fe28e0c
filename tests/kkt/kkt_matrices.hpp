// KKT-shaped test matrices for the factorization tests: a block-banded
// Hessian (segments of nodes, each coupled within its segment), a Jacobian
// whose rows couple a segment's nodes densely (the differentiation matrix),
// a border column (the final time) and a border row (an integral), and a
// (possibly zero) constraint-block diagonal.
#pragma once

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "kkt/sparse_symmetric.hpp"

namespace cavopt::kkt::testing {

struct KktShape {
  int segments = 4, nodes = 5, vars_per_node = 3;
  double hessian_shift = 1.0;  // added to H's diagonal (negative: indefinite)
  double constraint_diagonal = 0.0;  // -delta_c
  bool border = true;
  unsigned seed = 1;
};

struct KktMatrix {
  SparseSymmetric a;
  int primal = 0, constraints = 0;
};

inline KktMatrix MakeKkt(const KktShape& s) {
  std::mt19937 rng(s.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nodes_total = s.segments * (s.nodes - 1) + 1;  // shared boundary nodes
  const int nv = nodes_total * s.vars_per_node + (s.border ? 1 : 0);
  const int per_node_rows = s.vars_per_node - 1;  // defects per node (one control)
  const int nc = s.segments * (s.nodes - 1) * per_node_rows + (s.border ? 1 : 0);
  std::vector<int> rows, cols;
  std::vector<double> vals;
  auto add = [&](int i, int j, double v) {
    rows.push_back(i);
    cols.push_back(j);
    vals.push_back(v);
  };
  auto var = [&](int node, int k) { return node * s.vars_per_node + k; };
  // Hessian: within each node dense, plus neighbours in the segment.
  for (int node = 0; node < nodes_total; ++node)
    for (int a = 0; a < s.vars_per_node; ++a) {
      add(var(node, a), var(node, a), s.hessian_shift + 0.5 * u(rng));
      for (int b = 0; b < a; ++b) add(var(node, a), var(node, b), 0.3 * u(rng));
    }
  if (s.border) add(nv - 1, nv - 1, 0.1 + 0.05 * u(rng));
  // Jacobian: a segment's defect rows couple the states of all its nodes.
  int row = nv;
  for (int g = 0; g < s.segments; ++g) {
    const int n0 = g * (s.nodes - 1);
    for (int i = 1; i < s.nodes; ++i)
      for (int k = 0; k < per_node_rows; ++k) {
        for (int j = 0; j < s.nodes; ++j) add(row, var(n0 + j, k), u(rng) + (j == i ? 2.0 : 0.0));
        add(row, var(n0 + i, s.vars_per_node - 1), u(rng));  // the control
        if (s.border) add(row, nv - 1, 0.2 * u(rng));         // tf
        add(row, row, s.constraint_diagonal);
        ++row;
      }
  }
  if (s.border) {  // an integral over every node
    for (int node = 0; node < nodes_total; ++node) add(row, var(node, 0), 0.5 + 0.1 * u(rng));
    add(row, row, s.constraint_diagonal);
    ++row;
  }
  KktMatrix k;
  k.primal = nv;
  k.constraints = nc;
  SparseSymmetric::FromTriplets(nv + nc, rows, cols, vals, &k.a, nullptr, nullptr);
  return k;
}

/// Eigenvalue signs of a dense symmetric matrix, |lambda| <= tol counted as zero.
inline void DenseInertia(const Eigen::MatrixXd& a, double tol, int* pos, int* neg, int* zero,
                         double* smallest = nullptr) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
  *pos = *neg = *zero = 0;
  double sm = 1e300;
  for (int i = 0; i < a.rows(); ++i) {
    const double l = es.eigenvalues()(i);
    if (l > tol) ++*pos;
    else if (l < -tol) ++*neg;
    else ++*zero;
    sm = std::min(sm, std::abs(l));
  }
  if (smallest) *smallest = sm;
}

}  // namespace cavopt::kkt::testing
