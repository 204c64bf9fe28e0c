#include "kkt/symbolic_analysis.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <numeric>

namespace cavopt::kkt {

bool SymbolicOptions::IsValid(std::string* why) const {
  if (amalgamation < 1) {
    if (why) *why = "amalgamation: must be >= 1";
    return false;
  }
  if (!(zero_diagonal_ratio >= 0 && zero_diagonal_ratio < 1)) {
    if (why) *why = "zero_diagonal_ratio: must be in [0, 1)";
    return false;
  }
  return true;
}

double FrontFlops(int rows, int pivots) {
  double f = 0;
  for (int k = 0; k < pivots; ++k) {
    const double r = rows - k - 1;  // rows below the pivot
    f += r * (r + 1) + r;           // rank-1 update of the lower triangle, and the scaling
  }
  return f;
}

namespace {

// Lists of indices in one buffer: list k is idx[ptr[k] .. ptr[k+1]). The
// analysis works on thousands of short lists; one allocation for all of
// them instead of one each (the allocator was a third of its time).
struct Lists {
  std::vector<int> ptr, idx;
  int Size(int k) const { return ptr[k + 1] - ptr[k]; }
  const int* begin(int k) const { return idx.data() + ptr[k]; }
  const int* end(int k) const { return idx.data() + ptr[k + 1]; }
};

// Pattern (strictly lower part) of P A P^T by rows: for each new row i, the
// new columns j < i with a nonzero (i, j), in the order of A's entries. Also
// the diagonal-inclusive lower pattern by columns, each column's rows
// ascending.
void PermutedPattern(const SparseSymmetric& a, const std::vector<int>& inverse, Lists* by_row,
                     Lists* by_col) {
  const int n = a.n;
  by_row->ptr.assign(n + 1, 0);
  by_col->ptr.assign(n + 1, 0);
  std::vector<char> diagonal(n, 0);
  for (int j = 0; j < n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      int r = inverse[a.row_idx[p]], c = inverse[j];
      if (r < c) std::swap(r, c);
      if (r != c) ++by_row->ptr[r + 1];
      else diagonal[c] = 1;
      ++by_col->ptr[c + 1];
    }
  for (int k = 0; k < n; ++k) {
    by_row->ptr[k + 1] += by_row->ptr[k];
    by_col->ptr[k + 1] += by_col->ptr[k];
  }
  by_row->idx.resize(by_row->ptr[n]);
  by_col->idx.resize(by_col->ptr[n]);
  std::vector<int> fill(by_row->ptr.begin(), by_row->ptr.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      int r = inverse[a.row_idx[p]], c = inverse[j];
      if (r < c) std::swap(r, c);
      if (r != c) by_row->idx[fill[r]++] = c;
    }
  // Rows in increasing order: each column's list comes out sorted.
  fill.assign(by_col->ptr.begin(), by_col->ptr.end() - 1);
  for (int r = 0; r < n; ++r) {
    if (diagonal[r]) by_col->idx[fill[r]++] = r;
    for (const int* c = by_row->begin(r); c != by_row->end(r); ++c) by_col->idx[fill[*c]++] = r;
  }
}

// Liu's elimination tree with path compression.
std::vector<int> EliminationTree(const Lists& by_row) {
  const int n = static_cast<int>(by_row.ptr.size()) - 1;
  std::vector<int> parent(n, -1), ancestor(n, -1);
  for (int i = 0; i < n; ++i)
    for (const int* j = by_row.begin(i); j != by_row.end(i); ++j) {
      int k = *j;
      while (k != -1 && k != i) {
        const int next = ancestor[k];
        ancestor[k] = i;
        if (next == -1) parent[k] = i;
        k = next;
      }
    }
  return parent;
}

// Postorder of a forest, children visited in increasing order (deterministic).
std::vector<int> Postorder(const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> head(n, -1), next(n, -1), post;
  post.reserve(n);
  for (int j = n - 1; j >= 0; --j)
    if (parent[j] != -1) {
      next[j] = head[parent[j]];
      head[parent[j]] = j;
    }
  std::vector<int> stack;
  for (int root = 0; root < n; ++root) {
    if (parent[root] != -1) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const int top = stack.back();
      const int child = head[top];
      if (child == -1) {
        post.push_back(top);
        stack.pop_back();
      } else {
        head[top] = next[child];
        stack.push_back(child);
      }
    }
  }
  return post;
}

// Grows the matching `partner` of zero-diagonal columns to their
// neighbours by augmenting paths (an unmatched zero column takes a
// neighbour whose zero partner can move to another free neighbour, and so
// on): a zero column left without a partner cannot be pivoted until a
// parent front sums its neighbours, and is delayed front after front.
template <typename IsZero>
void AugmentPairs(const SparseSymmetric& a, const IsZero& is_zero, std::vector<int>* partner) {
  const int n = a.n;
  std::vector<std::vector<int>> adj(n);
  for (int j = 0; j < n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      const int i = a.row_idx[p];
      if (i == j || (a.values.size() && a.values[p] == 0.0)) continue;
      if (is_zero(j) && !is_zero(i)) adj[j].push_back(i);
      if (is_zero(i) && !is_zero(j)) adj[i].push_back(j);
    }
  std::vector<int>& mate = *partner;
  std::vector<int> seen(n, -1), stack, via(n, -1);
  for (int root = 0; root < n; ++root) {
    if (!is_zero(root) || mate[root] != -1 || adj[root].empty()) continue;
    // Depth-first search over alternating paths from root (iterative).
    stack.assign(1, root);
    seen[root] = root;
    int free_end = -1;
    while (!stack.empty() && free_end == -1) {
      const int z = stack.back();
      stack.pop_back();
      for (int v : adj[z]) {
        if (seen[v] == root) continue;
        seen[v] = root;
        via[v] = z;
        const int w = mate[v];
        if (w == -1) {
          free_end = v;
          break;
        }
        if (is_zero(w) && seen[w] != root) {
          seen[w] = root;
          stack.push_back(w);
        }
      }
    }
    // Flip the path: each v on it takes the zero column it was reached from.
    for (int v = free_end; v != -1;) {
      const int z = via[v], next = mate[z];
      mate[v] = z;
      mate[z] = v;
      v = z == root ? -1 : next;
    }
  }
}

// partner[j] for a column j whose diagonal is (near) zero: a neighbour
// chosen by a greedy matching over the entries of such columns, largest
// |a_ij| first (ties by index: deterministic); -1 elsewhere. Largest first,
// not column by column, because on an equilibrated matrix an entry near 1
// is the largest of both its row and its column, the 2x2 pivot the
// threshold test accepts; taking a column's largest entry in column order
// would hand a later row's only good partner to an earlier row.
// An entry at most this times both its columns' largest cannot carry a pivot.
constexpr double kNegligible = 1e-8;

// |diagonal| and the largest |off-diagonal entry| of each column.
void DiagonalAndColumnMax(const SparseSymmetric& a, std::vector<double>* diag,
                          std::vector<double>* col_max) {
  diag->assign(a.n, 0.0);
  col_max->assign(a.n, 0.0);
  for (int j = 0; j < a.n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      const int i = a.row_idx[p];
      const double v = a.values.empty() ? 0.0 : std::abs(a.values[p]);
      if (i == j) {
        (*diag)[j] = v;
        continue;
      }
      (*col_max)[i] = std::max((*col_max)[i], v);
      (*col_max)[j] = std::max((*col_max)[j], v);
    }
}

std::vector<int> ZeroDiagonalPairs(const SparseSymmetric& a, double ratio,
                                   std::vector<char>* zero_side, int* pairs) {
  const int n = a.n;
  std::vector<double> diag, col_max;
  DiagonalAndColumnMax(a, &diag, &col_max);
  auto is_zero = [&](int j) { return col_max[j] > 0.0 && diag[j] <= ratio * col_max[j]; };
  struct Edge {
    double v;
    int zero, other;
  };
  std::vector<Edge> edges;
  for (int j = 0; j < n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      const int i = a.row_idx[p];
      const double v = a.values.empty() ? 0.0 : std::abs(a.values[p]);
      // An entry negligible beside both columns' largest cannot carry a pivot.
      if (i == j || v <= kNegligible * std::max(col_max[i], col_max[j])) continue;
      if (is_zero(j)) edges.push_back({v, j, i});
      else if (is_zero(i)) edges.push_back({v, i, j});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    if (x.v != y.v) return x.v > y.v;
    if (x.zero != y.zero) return x.zero < y.zero;
    return x.other < y.other;
  });
  std::vector<int> partner(n, -1);
  // A column whose only zero-diagonal neighbour is this one (an
  // inequality's slack, a control rate in its one defect row) can only be
  // pivoted with it: those pairs first, then the rest largest first.
  std::vector<int> zero_degree(n, 0);
  for (const Edge& e : edges) ++zero_degree[e.other];
  for (int pass = 0; pass < 2; ++pass)
    for (const Edge& e : edges) {
      if (partner[e.zero] != -1 || partner[e.other] != -1) continue;
      if (pass == 0 && zero_degree[e.other] != 1) continue;
      partner[e.zero] = e.other;
      partner[e.other] = e.zero;
    }
  AugmentPairs(a, is_zero, &partner);
  *pairs = 0;
  for (int j = 0; j < n; ++j)
    if (partner[j] != -1 && is_zero(j) && (!is_zero(partner[j]) || j < partner[j])) {
      (*zero_side)[j] = 1;
      ++*pairs;
    }
  return partner;
}

// The symmetric pattern of the graph whose node k is the columns
// members[node_ptr[k] .. node_ptr[k + 1]) of `a` (node_of: each column's
// node), diagonal included, rows of each column ascending: what Eigen's
// AMDOrdering would build from it (A^T + A) before calling the same
// routine, built here without the triplets and the copies.
Eigen::SparseMatrix<double, Eigen::ColMajor, int> CompressedGraph(
    const SparseSymmetric& a, const std::vector<int>& node_of, const std::vector<int>& node_ptr,
    const std::vector<int>& members) {
  const int n = a.n, nn = static_cast<int>(node_ptr.size()) - 1;
  std::vector<int> deg(n + 1, 0);  // the full symmetric pattern of `a`, by column
  for (int j = 0; j < n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p)
      if (a.row_idx[p] != j) {
        ++deg[j + 1];
        ++deg[a.row_idx[p] + 1];
      }
  for (int j = 0; j < n; ++j) deg[j + 1] += deg[j];
  std::vector<int> adj(deg[n]), fill(deg.begin(), deg.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p)
      if (const int i = a.row_idx[p]; i != j) {
        adj[fill[j]++] = i;
        adj[fill[i]++] = j;
      }
  std::vector<int> outer = {0}, inner, mark(nn, -1);
  outer.reserve(nn + 1);
  inner.reserve(adj.size() + nn);
  for (int k = 0; k < nn; ++k) {
    const size_t start = inner.size();
    mark[k] = k;
    inner.push_back(k);
    for (int q = node_ptr[k]; q < node_ptr[k + 1]; ++q)
      for (int e = deg[members[q]]; e < deg[members[q] + 1]; ++e)
        if (const int other = node_of[adj[e]]; mark[other] != k) {
          mark[other] = k;
          inner.push_back(other);
        }
    std::sort(inner.begin() + static_cast<std::ptrdiff_t>(start), inner.end());
    outer.push_back(static_cast<int>(inner.size()));
  }
  const std::vector<double> ones(inner.size(), 1.0);
  return Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, int>>(
      nn, nn, static_cast<int>(inner.size()), outer.data(), inner.data(), ones.data());
}

// Step 1 of Analyze: the fill-reducing order (order[new] = old column) of the
// graph with each zero-diagonal pair as one node, a pair expanded as
// (zero-diagonal column, neighbour), consecutive.
std::vector<int> FillReducingOrder(const SparseSymmetric& a, const SymbolicOptions& options,
                                   const std::vector<int>& partner,
                                   const std::vector<char>& zero_side) {
  const int n = a.n;
  std::vector<int> node_of(n), members;  // compressed node of each column
  std::vector<int> node_ptr = {0};
  for (int j = 0; j < n; ++j) {
    if (partner[j] != -1 && partner[j] < j) continue;  // placed with its partner
    const int id = static_cast<int>(node_ptr.size()) - 1;
    if (partner[j] == -1) {
      members.push_back(j);
    } else {  // the zero-diagonal one first: the front tries the 2x2 on it first
      const int z = zero_side[j] ? j : partner[j];
      members.push_back(z);
      members.push_back(partner[z]);
    }
    for (size_t k = node_ptr.back(); k < members.size(); ++k) node_of[members[k]] = id;
    node_ptr.push_back(static_cast<int>(members.size()));
  }
  const int nn = static_cast<int>(node_ptr.size()) - 1;
  std::vector<int> node_order(nn);
  std::iota(node_order.begin(), node_order.end(), 0);
  if (options.ordering == SymbolicOptions::Ordering::kAmd && nn > 0) {
    Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern =
        CompressedGraph(a, node_of, node_ptr, members);
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p;
    Eigen::internal::minimum_degree_ordering(pattern, p);  // AMDOrdering's own routine (Eigen 3.4)
    for (int k = 0; k < nn; ++k) node_order[k] = p.indices()[k];  // node_order[new] = old
  }
  std::vector<int> order;
  order.reserve(n);
  for (int k = 0; k < nn; ++k)
    for (int q = node_ptr[node_order[k]]; q < node_ptr[node_order[k] + 1]; ++q)
      order.push_back(members[q]);
  return order;
}

// Step 3 of Analyze: the row structure of each column of L below its
// diagonal, ascending (children before parents), and each column's number
// of children.
Lists ColumnStructures(const Lists& by_col, const std::vector<int>& parent,
                       std::vector<int>* child_count) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> mark(n, -1), &nchild = *child_count;
  nchild.assign(n, 0);
  std::vector<int> head(n, -1), next(n, -1);  // each column's children, linked
  for (int j = n - 1; j >= 0; --j)
    if (parent[j] != -1) {
      next[j] = head[parent[j]];
      head[parent[j]] = j;
      ++nchild[parent[j]];
    }
  Lists col;
  col.ptr.assign(n + 1, 0);
  col.idx.reserve(static_cast<size_t>(by_col.ptr[n]) * 4);
  for (int j = 0; j < n; ++j) {
    const size_t start = col.idx.size();
    mark[j] = j;
    for (const int* r = by_col.begin(j); r != by_col.end(j); ++r)
      if (mark[*r] != j) {
        mark[*r] = j;
        col.idx.push_back(*r);
      }
    for (int c = head[j]; c != -1; c = next[c])
      for (int q = col.ptr[c]; q < col.ptr[c + 1]; ++q) {
        const int r = col.idx[q];  // by index: the push below may move the buffer
        if (mark[r] != j) {
          mark[r] = j;
          col.idx.push_back(r);
        }
      }
    std::sort(col.idx.begin() + static_cast<std::ptrdiff_t>(start), col.idx.end());  // j was marked first, so never pushed
    col.ptr[j + 1] = static_cast<int>(col.idx.size());
  }
  return col;
}

// Step 6 of Analyze: the front, column and row of every matrix entry, by
// front, once the fronts and their structures are known.
void MapEntries(const SparseSymmetric& a, SymbolicAnalysis* out) {
  SymbolicAnalysis& s = *out;
  const int n = a.n, count = s.NumFronts();
  std::vector<int> front_of(n);
  for (int id = 0; id < count; ++id)
    for (int c = s.first[id]; c < s.first[id + 1]; ++c) front_of[c] = id;
  s.entry_ptr.assign(count + 1, 0);
  const int nnz = a.NumNonZeros();
  std::vector<int> e_front(nnz), e_col(nnz), e_row(nnz);
  for (int j = 0; j < n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      int r = s.inverse[a.row_idx[p]], c = s.inverse[j];
      if (r < c) std::swap(r, c);
      const int f = front_of[c];
      const int k = s.first[f + 1] - s.first[f];
      e_front[p] = f;
      e_col[p] = c - s.first[f];
      if (r < s.first[f + 1]) {
        e_row[p] = r - s.first[f];
      } else {
        const auto b = s.struct_rows.begin() + s.struct_ptr[f];
        const auto e = s.struct_rows.begin() + s.struct_ptr[f + 1];
        e_row[p] = k + static_cast<int>(std::lower_bound(b, e, r) - b);
      }
      ++s.entry_ptr[f + 1];
    }
  for (int id = 0; id < count; ++id) s.entry_ptr[id + 1] += s.entry_ptr[id];
  s.entry_pos.resize(nnz);
  s.entry_col.resize(nnz);
  s.entry_row.resize(nnz);
  {
    std::vector<int> fill(s.entry_ptr.begin(), s.entry_ptr.end() - 1);
    for (int p = 0; p < nnz; ++p) {
      const int q = fill[e_front[p]]++;
      s.entry_pos[q] = p;
      s.entry_col[q] = e_col[p];
      s.entry_row[q] = e_row[p];
    }
  }
}

// Step 7 of Analyze: the predicted flops, factor size and largest front
// (no delays).
void PredictCost(SymbolicAnalysis* out) {
  SymbolicAnalysis& s = *out;
  for (int id = 0; id < s.NumFronts(); ++id) {
    const int k = s.Columns(id), m = k + s.StructSize(id);
    s.flops += FrontFlops(m, k);
    s.factor_nonzeros += static_cast<long long>(k) * (k - 1) / 2 + static_cast<long long>(k) * (m - k) + k;
    s.max_front = std::max(s.max_front, m);
  }
}

}  // namespace

bool SymbolicAnalysis::PairsStillHold(const SparseSymmetric& a, const SymbolicOptions& options,
                                      const ZeroDiagonalPairing& pairing) {
  if (static_cast<int>(pairing.partner.size()) != a.n) return false;
  if (!options.pair_zero_diagonals) return pairing.pairs == 0;
  std::vector<double> diag, col_max;
  DiagonalAndColumnMax(a, &diag, &col_max);
  const double ratio = options.zero_diagonal_ratio;
  // Each pair's entry, for the pairs' zero sides: found column by column.
  std::vector<double> coupling(a.n, 0.0);
  for (int j = 0; j < a.n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      const int i = a.row_idx[p];
      if (i != j && pairing.partner[j] == i && !a.values.empty())
        coupling[pairing.zero_side[j] ? j : i] = std::abs(a.values[p]);
    }
  for (int j = 0; j < a.n; ++j) {
    const int q = pairing.partner[j];
    const bool zero = col_max[j] > 0.0 && diag[j] <= ratio * col_max[j];
    if (q == -1) {
      if (zero) return false;  // a zero diagonal the pairs leave alone
      continue;
    }
    if (pairing.zero_side[j] && !(coupling[j] > kNegligible * std::max(col_max[j], col_max[q])))
      return false;  // the pair's entry can no longer carry its pivot
  }
  return true;
}

ZeroDiagonalPairing SymbolicAnalysis::ChoosePairs(const SparseSymmetric& a,
                                                  const SymbolicOptions& options) {
  ZeroDiagonalPairing p;
  p.partner.assign(a.n, -1);
  p.zero_side.assign(a.n, 0);
  if (options.pair_zero_diagonals)
    p.partner = ZeroDiagonalPairs(a, options.zero_diagonal_ratio, &p.zero_side, &p.pairs);
  return p;
}

bool SymbolicAnalysis::Analyze(const SparseSymmetric& a, const SymbolicOptions& options,
                               SymbolicAnalysis* out, std::string* why) {
  if (!options.IsValid(why)) return false;
  return Analyze(a, options, ChoosePairs(a, options), out, why);
}

bool SymbolicAnalysis::Analyze(const SparseSymmetric& a, const SymbolicOptions& options,
                               const ZeroDiagonalPairing& pairing, SymbolicAnalysis* out,
                               std::string* why) {
  if (!options.IsValid(why)) return false;
  const int n = a.n;
  if (static_cast<int>(pairing.partner.size()) != n ||
      static_cast<int>(pairing.zero_side.size()) != n) {
    if (why) *why = "pairing: not of the matrix's dimension";
    return false;
  }
  SymbolicAnalysis s;
  s.n = n;
  s.pairs = pairing.pairs;

  // 1. Fill-reducing order, of the graph with each pair as one node; a
  // pair is expanded as (zero-diagonal column, neighbour), consecutive.
  const std::vector<int>& partner = pairing.partner;
  const std::vector<char>& zero_side = pairing.zero_side;
  const std::vector<int> order = FillReducingOrder(a, options, partner, zero_side);
  std::vector<int> inverse(n);
  for (int k = 0; k < n; ++k) inverse[order[k]] = k;

  // 2. Elimination tree and its postorder; the final order composes both.
  Lists by_row, by_col;
  PermutedPattern(a, inverse, &by_row, &by_col);
  const std::vector<int> post = Postorder(EliminationTree(by_row));
  s.perm.resize(n);
  for (int k = 0; k < n; ++k) s.perm[k] = order[post[k]];
  s.inverse.resize(n);
  for (int k = 0; k < n; ++k) s.inverse[s.perm[k]] = k;
  PermutedPattern(a, s.inverse, &by_row, &by_col);
  const std::vector<int> parent = EliminationTree(by_row);

  // 3. Column structures of L (rows below the diagonal), children first.
  std::vector<int> nchild;
  const Lists col_struct = ColumnStructures(by_col, parent, &nchild);

  // 4. Fundamental supernodes: j joins j-1's when it is j-1's parent, its
  // only child, and the structures nest exactly.
  std::vector<int> sn_first;
  std::vector<int> sn_of(n);
  for (int j = 0; j < n; ++j) {
    const bool join = j > 0 && parent[j - 1] == j && nchild[j] == 1 &&
                      col_struct.Size(j - 1) == col_struct.Size(j) + 1;
    if (!join) sn_first.push_back(j);
    sn_of[j] = static_cast<int>(sn_first.size()) - 1;
  }
  const int ns = static_cast<int>(sn_first.size());
  sn_first.push_back(n);
  std::vector<int> sn_last(ns), sn_parent(ns, -1), first_col(ns);
  for (int t = 0; t < ns; ++t) {
    sn_last[t] = sn_first[t + 1] - 1;
    first_col[t] = sn_first[t];
    if (parent[sn_last[t]] != -1) sn_parent[t] = sn_of[parent[sn_last[t]]];
  }

  // 5. Amalgamation (children before parents, so a merged child's own
  // children already point at it; `into` redirects them). A pair split
  // between a front's last column and its parent's first is always merged.
  // (The postorder visits children in increasing order, so the pair's
  // first column, the zero one's child with the largest index, comes right
  // before it.)
  std::vector<int> into(ns, -1);
  auto find = [&](int t) {
    while (t != -1 && into[t] != -1) t = into[t];
    return t;
  };
  for (int t = 0; t < ns; ++t) {
    const int p = find(sn_parent[t]);
    if (p == -1) continue;
    const int cols_t = sn_last[t] - first_col[t] + 1, cols_p = sn_last[p] - first_col[p] + 1;
    const int last_old = s.perm[sn_last[t]];
    const bool split_pair = partner[last_old] != -1 && s.inverse[partner[last_old]] == sn_last[t] + 1;
    if (first_col[p] == sn_last[t] + 1 &&
        (split_pair || (cols_t < options.amalgamation && cols_p < options.amalgamation))) {
      first_col[p] = first_col[t];
      into[t] = p;
    }
  }
  std::vector<int> new_id(ns, -1);
  int count = 0;
  for (int t = 0; t < ns; ++t)
    if (into[t] == -1) new_id[t] = count++;
  s.first.assign(count + 1, n);
  s.parent.assign(count, -1);
  s.struct_ptr.assign(count + 1, 0);
  std::vector<int> last_col(count);
  for (int t = 0; t < ns; ++t) {
    if (into[t] != -1) continue;
    const int id = new_id[t];
    s.first[id] = first_col[t];
    last_col[id] = sn_last[t];
    const int p = find(sn_parent[t]);
    s.parent[id] = p == -1 ? -1 : new_id[p];
  }
  for (int id = 0; id < count; ++id) {
    s.struct_rows.insert(s.struct_rows.end(), col_struct.begin(last_col[id]),
                         col_struct.end(last_col[id]));
    s.struct_ptr[id + 1] = static_cast<int>(s.struct_rows.size());
  }
  s.child_ptr.assign(count + 1, 0);
  for (int id = 0; id < count; ++id)
    if (s.parent[id] != -1) ++s.child_ptr[s.parent[id] + 1];
  for (int id = 0; id < count; ++id) s.child_ptr[id + 1] += s.child_ptr[id];
  s.children.resize(s.child_ptr[count]);
  {
    std::vector<int> fill(s.child_ptr.begin(), s.child_ptr.end() - 1);
    for (int id = 0; id < count; ++id)
      if (s.parent[id] != -1) s.children[fill[s.parent[id]]++] = id;
  }

  // 6. Where each matrix entry goes.
  MapEntries(a, &s);

  PredictCost(&s);  // 7.
  *out = std::move(s);
  return true;
}

}  // namespace cavopt::kkt
