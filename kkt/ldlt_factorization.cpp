#include "kkt/ldlt_factorization.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

#include "kkt/analysis_cache.hpp"
#include "kkt/ruiz_scaling.hpp"

namespace cavopt::kkt {

namespace {
constexpr int kRuizSweeps = 3;
constexpr int kAnalysisSweeps = 5;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

bool LdltOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(pivot_threshold > 0 && pivot_threshold <= 0.5))
    return fail("pivot_threshold: must be in (0, 0.5]");
  if (!(zero_pivot_tolerance >= 0 && std::isfinite(zero_pivot_tolerance)))
    return fail("zero_pivot_tolerance: must be finite and >= 0");
  if (threads < 1 || threads > 64) return fail("threads: must be in [1, 64]");
  return symbolic.IsValid(why);
}

std::string FactorizationSummary::Report() const {
  char s[512];
  std::snprintf(s, sizeof s,
                "%-22s %.4g (predicted %.4g)\n%-22s %lld\n%-22s %d (largest %d)\n"
                "%-22s %d\n%-22s %d\n%-22s +%d -%d 0:%d\n%-22s %.3f ms (analysis %.3f ms)\n",
                "Flops", flops, predicted_flops, "Factor nonzeros", factor_nonzeros, "Fronts", fronts,
                largest_front, "Delayed pivots", delayed_pivots, "2x2 pivots", two_by_two,
                "Inertia", inertia.positive, inertia.negative, inertia.zero, "Factorization",
                factor_seconds * 1e3, analysis_seconds * 1e3);
  return s;
}

bool LdltFactorization::AnalyzeSymbolic(const SparseSymmetric& pattern,
                                        const ZeroDiagonalPairing& pairing, std::string* why) {
  analysis_reused_ = false;
  if (cache_ != nullptr)
    return cache_->Analyze(pattern, options_.symbolic, pairing, &symbolic_, &analysis_reused_, why);
  return SymbolicAnalysis::Analyze(pattern, options_.symbolic, pairing, &symbolic_, why);
}

bool LdltFactorization::Analyze(const SparseSymmetric& pattern, const LdltOptions& options,
                                std::string* why) {
  analyzed_ = factored_ = false;
  if (!options.IsValid(why)) return false;
  const auto t0 = std::chrono::steady_clock::now();
  options_ = options;
  // The zero-diagonal pairs are chosen on the matrix the threshold test
  // will see: S A S when scaling.
  SparseSymmetric scaled;
  if (options.scaling && !pattern.values.empty()) RuizScale(pattern, kAnalysisSweeps, &scale_, &scaled);
  const SparseSymmetric& seen = options.scaling && !pattern.values.empty() ? scaled : pattern;
  std::optional<ZeroDiagonalPairing> pairing;
  if (cache_ != nullptr && cache_->Reuse() == PairReuse::kWhileTheyHold) {
    pairing = cache_->Pairs(pattern, options.symbolic);
    if (pairing && !SymbolicAnalysis::PairsStillHold(seen, options.symbolic, *pairing)) pairing.reset();
  }
  if (!pairing) pairing = SymbolicAnalysis::ChoosePairs(seen, options.symbolic);
  if (!AnalyzeSymbolic(pattern, *pairing, why)) return false;
  pattern_col_ptr_ = pattern.col_ptr;
  pattern_row_ = pattern.row_idx;
  const int nf = symbolic_.NumFronts();
  if (external_workers_ != nullptr) {
    own_workers_.reset();
    workers_ = external_workers_;
  } else if (options.threads == 1) {
    own_workers_.reset();
    workers_ = nullptr;
  } else {
    if (!own_workers_ || own_workers_->Helpers() != options.threads - 1)
      own_workers_ = std::make_unique<WorkerThreads>(options.threads - 1);
    workers_ = own_workers_.get();
  }
  partition_ = PartitionSubtrees(symbolic_, workers_ ? workers_->Helpers() + 1 : 1);
  const int threads = partition_.threads;
  parts_.resize(threads + 1);
  for (int t = 0; t <= threads; ++t) {
    parts_[t].index = t;
    parts_[t].map.assign(symbolic_.n, -1);
  }
  front_part_.assign(nf, threads);
  front_m_.assign(nf, 0);
  pivots_.assign(nf, 0);
  rows_off_.assign(nf, 0);
  l_off_.assign(nf, 0);
  cb_offset_.assign(nf, 0);
  results_.assign(nf, FrontResult{});
  summary_ = FactorizationSummary{};
  summary_.predicted_flops = symbolic_.flops;
  summary_.fronts = nf;
  summary_.analysis_seconds = Seconds(t0);
  summary_.analysis_reused = analysis_reused_;
  analyzed_ = true;
  return true;
}

// The rows of front f (own columns, the children's delayed ones, the
// struct rows) into part->front_rows and part->map; returns the delayed
// count. A child's rows are in its own part (the top's children may be in
// any: the top runs after every part).
int LdltFactorization::FrontRows(int f, Part* part) const {
  const SymbolicAnalysis& s = symbolic_;
  const int k = s.Columns(f), t = s.StructSize(f);
  std::vector<int>& rows = part->front_rows;
  rows.resize(k);
  for (int i = 0; i < k; ++i) rows[i] = s.first[f] + i;
  for (int c = s.child_ptr[f]; c < s.child_ptr[f + 1]; ++c) {
    const int ch = s.children[c];
    const int d = front_m_[ch] - pivots_[ch] - s.StructSize(ch);
    const int* delayed = &parts_[front_part_[ch]].rows[rows_off_[ch] + pivots_[ch]];
    rows.insert(rows.end(), delayed, delayed + d);
  }
  const int nd = static_cast<int>(rows.size()) - k;
  rows.insert(rows.end(), s.struct_rows.begin() + s.struct_ptr[f],
              s.struct_rows.begin() + s.struct_ptr[f] + t);
  const int m = static_cast<int>(rows.size());
  for (int i = 0; i < m; ++i) part->map[rows[i]] = i;
  return nd;
}

// Front f's lower triangle (m rows, leading dimension m, at `a`): zeroed,
// its matrix entries, then the children's contribution blocks added.
void LdltFactorization::AssembleFront(int f, int nd, double* a, Part* part) const {
  const SymbolicAnalysis& s = symbolic_;
  const int k = s.Columns(f), m = static_cast<int>(part->front_rows.size());
  for (int j = 0; j < m; ++j) std::fill(a + j + static_cast<size_t>(j) * m, a + static_cast<size_t>(j + 1) * m, 0.0);
  for (int q = s.entry_ptr[f]; q < s.entry_ptr[f + 1]; ++q) {
    const int r = s.entry_row[q] < k ? s.entry_row[q] : s.entry_row[q] + nd;
    a[r + static_cast<size_t>(s.entry_col[q]) * m] += scaled_[s.entry_pos[q]];
  }
  std::vector<int>& local = part->local;
  for (int c = s.child_ptr[f]; c < s.child_ptr[f + 1]; ++c) {
    const int ch = s.children[c];
    const Part& from = parts_[front_part_[ch]];
    const int cm = front_m_[ch] - pivots_[ch];
    const int* crow = &from.rows[rows_off_[ch] + pivots_[ch]];
    const double* cb = from.cb.data() + cb_offset_[ch];
    local.resize(cm);
    for (int i = 0; i < cm; ++i) local[i] = part->map[crow[i]];
    const int* li = local.data();
    for (int j = 0; j < cm; ++j) {
      const int lj = li[j];
      const double* col = cb + static_cast<size_t>(j) * cm;
      for (int i = j; i < cm; ++i) {
        const int r = li[i];
        if (r >= lj) a[r + static_cast<size_t>(lj) * m] += col[i];
        else a[lj + static_cast<size_t>(r) * m] += col[i];
      }
    }
  }
}

// Assembles and factorizes front f in `part`, where its L columns stay
// (part->l grows only when delays make fronts grow: no allocation, copy or
// clearing of L per factorization), and pushes its contribution block on
// the part's stack, over its children's there (consumed by now).
void LdltFactorization::FactorOne(int f, Part* part) {
  const SymbolicAnalysis& s = symbolic_;
  const int nd = FrontRows(f, part);
  const int k = s.Columns(f), m = static_cast<int>(part->front_rows.size()), nfs = k + nd;
  const size_t mm = static_cast<size_t>(m) * m;
  if (part->l.size() < part->l_used + mm)
    part->l.resize(std::max(part->l_used + mm, part->l.size() + part->l.size() / 4));
  if (part->rows.size() < part->rows_used + m) {
    part->rows.resize(std::max(part->rows_used + m, part->rows.size() + part->rows.size() / 4));
    part->kinds.resize(part->rows.size(), PivotKind::kOne);
  }
  double* a = part->l.data() + part->l_used;
  AssembleFront(f, nd, a, part);
  for (int c = s.child_ptr[f]; c < s.child_ptr[f + 1]; ++c)
    if (front_part_[s.children[c]] == part->index) {  // the lowest of them on this stack
      part->cb_top = cb_offset_[s.children[c]];
      break;
    }
  const bool root = s.parent[f] == -1;
  part->order.resize(m);
  const FrontResult res =
      FactorFront(a, m, m, nfs, root, options_.pivot_threshold, options_.zero_pivot_tolerance,
                  part->order.data(), part->kinds.data() + part->rows_used, &part->work);
  for (int i = 0; i < m; ++i) part->rows[part->rows_used + i] = part->front_rows[part->order[i]];
  front_part_[f] = part->index;
  front_m_[f] = m;
  rows_off_[f] = part->rows_used;
  l_off_[f] = part->l_used;
  part->rows_used += m;
  const int p = res.eliminated;
  pivots_[f] = p;
  const int cm = m - p;
  if (!root) {  // push the contribution block (its lower triangle, packed square)
    cb_offset_[f] = part->cb_top;
    const size_t need = part->cb_top + static_cast<size_t>(cm) * cm;
    if (part->cb.size() < need) part->cb.resize(need);
    for (int j = 0; j < cm; ++j)
      std::copy(a + (p + j) + static_cast<size_t>(p + j) * m, a + m + static_cast<size_t>(p + j) * m,
                part->cb.begin() + part->cb_top + j + static_cast<size_t>(j) * cm);
    part->cb_top = need;
  }
  part->l_used += static_cast<size_t>(m) * p;
  results_[f] = res;
}

bool LdltFactorization::Factorize(const std::vector<double>& values) {
  factored_ = false;
  const SymbolicAnalysis& s = symbolic_;
  if (!analyzed_ || values.size() != s.entry_pos.size()) return false;
  const auto t0 = std::chrono::steady_clock::now();
  for (double v : values)
    if (!std::isfinite(v)) return false;
  Equilibrate(values);
  for (Part& part : parts_) part.l_used = part.rows_used = part.cb_top = 0;
  const int threads = partition_.threads;
  // The subtrees, each taken by the next free thread (the same bits
  // wherever a front is factorized); then the fronts above them. (A
  // schedule that starts a top front as soon as its children are done
  // measured 5 % slower here: 1.42 against 1.35 ms at 155 nodes; the two
  // threads' work grows by a third when both run, so little is idle.)
  std::atomic<size_t> next{0};
  const std::function<void(int)> subtrees = [&](int t) {
    for (size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < partition_.roots.size();) {
      const int root = partition_.roots[i];
      for (int f = root - partition_.subtree_size[root] + 1; f <= root; ++f) FactorOne(f, &parts_[t]);
    }
  };
  if (!partition_.roots.empty()) workers_->Run(subtrees);
  for (int f : partition_.top) FactorOne(f, &parts_[threads]);

  const int nf = s.NumFronts();
  FactorizationSummary sum;
  sum.predicted_flops = s.flops;
  sum.analysis_seconds = summary_.analysis_seconds;
  sum.analysis_reused = summary_.analysis_reused;
  sum.fronts = nf;
  for (int f = 0; f < nf; ++f) {  // in front order: the same sums for any threads
    const FrontResult& res = results_[f];
    const int m = front_m_[f], p = res.eliminated, nfs = m - s.StructSize(f);
    sum.largest_front = std::max(sum.largest_front, m);
    if (s.parent[f] != -1) sum.delayed_pivots += nfs - p;
    sum.flops += res.flops;
    sum.two_by_two += res.two_by_two;
    sum.inertia.positive += res.positive;
    sum.inertia.negative += res.negative;
    sum.inertia.zero += res.zero;
    sum.factor_nonzeros += static_cast<long long>(p) * (p - 1) / 2 + static_cast<long long>(p) * (m - p) + p;
  }
  sum.factor_seconds = Seconds(t0);
  summary_ = sum;
  factored_ = true;
  return true;
}

void LdltFactorization::Equilibrate(const std::vector<double>& values) {
  if (!options_.scaling) {
    scale_.assign(symbolic_.n, 1.0);
    scaled_.assign(values.begin(), values.end());
    return;
  }
  RuizScale(symbolic_.n, pattern_col_ptr_, pattern_row_, values, kRuizSweeps, &scale_, &scaled_,
            &solve_work_, partition_.roots.empty() ? nullptr : workers_);
}

void LdltFactorization::Solve(Eigen::VectorXd* x) const { Solve(x->data()); }

void LdltFactorization::Solve(double* x) const {
  const SymbolicAnalysis& s = symbolic_;
  const int n = s.n, nf = s.NumFronts();
  solve_work_.resize(n);
  double* w = solve_work_.data();
  for (int k = 0; k < n; ++k) w[k] = x[s.perm[k]] * scale_[s.perm[k]];
  // Each front works on its rows gathered into a contiguous vector g (the
  // same operations, in the same order, as on w in place: the same bits,
  // with loops that vectorize).
  front_work_.resize(static_cast<size_t>(summary_.largest_front));
  double* g = front_work_.data();
  // L: forward, fronts in order.
  for (int f = 0; f < nf; ++f) {
    const auto [m, p, r, kind, l] = Factors(f);
    if (p == 0) continue;
    for (int i = 0; i < m; ++i) g[i] = w[r[i]];
    for (int t = 0; t < p; ++t) {
      const double* c1 = l + static_cast<size_t>(t) * m;
      if (kind[t] == PivotKind::kTwoFirst) {
        const double* c2 = c1 + m;
        const double x1 = g[t], x2 = g[t + 1];
        for (int i = t + 2; i < m; ++i) g[i] -= c1[i] * x1 + c2[i] * x2;
        ++t;
      } else {
        const double x1 = g[t];
        if (x1 != 0.0)
          for (int i = t + 1; i < m; ++i) g[i] -= c1[i] * x1;
      }
    }
    for (int i = 0; i < m; ++i) w[r[i]] = g[i];
  }
  // D.
  for (int f = 0; f < nf; ++f) {
    const auto [m, p, r, kind, l] = Factors(f);
    for (int t = 0; t < p; ++t) {
      const size_t d = static_cast<size_t>(t) * m + t;
      if (kind[t] == PivotKind::kOne) {
        w[r[t]] /= l[d];
      } else if (kind[t] == PivotKind::kZero) {
        w[r[t]] = 0.0;
      } else if (kind[t] == PivotKind::kTwoFirst) {
        const double a11 = l[d], a21 = l[d + 1], a22 = l[d + m + 1];
        const double det = a11 * a22 - a21 * a21;
        const double x1 = w[r[t]], x2 = w[r[t + 1]];
        w[r[t]] = (a22 * x1 - a21 * x2) / det;
        w[r[t + 1]] = (a11 * x2 - a21 * x1) / det;
        ++t;
      }
    }
  }
  // L^T: backward, fronts in reverse.
  for (int f = nf - 1; f >= 0; --f) {
    const auto [m, p, r, kind, l] = Factors(f);
    if (p == 0) continue;
    for (int i = 0; i < m; ++i) g[i] = w[r[i]];
    for (int t = p - 1; t >= 0; --t) {
      const double* c = l + static_cast<size_t>(t) * m;
      if (kind[t] == PivotKind::kTwoSecond) {
        const double* c0 = c - m;
        double s0 = 0, s1 = 0;
        for (int i = t + 1; i < m; ++i) {
          const double v = g[i];
          s0 += c0[i] * v;
          s1 += c[i] * v;
        }
        g[t - 1] -= s0;
        g[t] -= s1;
        --t;
      } else {
        double s1 = 0;
        for (int i = t + 1; i < m; ++i) s1 += c[i] * g[i];
        g[t] -= s1;
      }
    }
    for (int i = 0; i < p; ++i) w[r[i]] = g[i];  // only the pivots' rows changed
  }
  for (int k = 0; k < n; ++k) x[s.perm[k]] = w[k] * scale_[s.perm[k]];
}

double SolveRefined(const SparseSymmetric& a, const LdltFactorization& f, const Eigen::VectorXd& b,
                    Eigen::VectorXd* x, double tolerance, int max_steps) {
  double norm_a = 0;
  {
    Eigen::VectorXd row_sums = Eigen::VectorXd::Zero(a.n);
    for (int j = 0; j < a.n; ++j)
      for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
        row_sums(a.row_idx[p]) += std::abs(a.values[p]);
        if (a.row_idx[p] != j) row_sums(j) += std::abs(a.values[p]);
      }
    norm_a = row_sums.size() ? row_sums.maxCoeff() : 0.0;
  }
  *x = b;
  f.Solve(x);
  Eigen::VectorXd ax, r;
  double rel = 0;
  for (int step = 0;; ++step) {
    a.Multiply(*x, &ax);
    r = b - ax;
    const double denom = norm_a * x->lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>();
    rel = denom > 0 ? r.lpNorm<Eigen::Infinity>() / denom : 0.0;
    if (rel <= tolerance || step >= max_steps) break;
    f.Solve(&r);
    *x += r;
  }
  return rel;
}

}  // namespace cavopt::kkt
