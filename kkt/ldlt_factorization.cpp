#include "kkt/ldlt_factorization.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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
  rows_ptr_.assign(nf + 1, 0);
  l_ptr_.assign(nf + 1, 0);
  pivots_.assign(nf, 0);
  cb_offset_.assign(nf, 0);
  map_.assign(symbolic_.n, -1);
  summary_ = FactorizationSummary{};
  summary_.predicted_flops = symbolic_.flops;
  summary_.fronts = nf;
  summary_.analysis_seconds = Seconds(t0);
  summary_.analysis_reused = analysis_reused_;
  analyzed_ = true;
  return true;
}

// The rows of front f (own columns, the children's delayed ones, the
// struct rows) into front_rows_ and map_; returns the delayed count.
int LdltFactorization::FrontRows(int f) {
  const SymbolicAnalysis& s = symbolic_;
  const int k = s.Columns(f), t = s.StructSize(f);
  front_rows_.resize(k);
  for (int i = 0; i < k; ++i) front_rows_[i] = s.first[f] + i;
  for (int c = s.child_ptr[f]; c < s.child_ptr[f + 1]; ++c) {
    const int ch = s.children[c];
    const int d = (rows_ptr_[ch + 1] - rows_ptr_[ch]) - pivots_[ch] - s.StructSize(ch);
    const int* delayed = &rows_[rows_ptr_[ch] + pivots_[ch]];
    front_rows_.insert(front_rows_.end(), delayed, delayed + d);
  }
  const int nd = static_cast<int>(front_rows_.size()) - k;
  front_rows_.insert(front_rows_.end(), s.struct_rows.begin() + s.struct_ptr[f],
                     s.struct_rows.begin() + s.struct_ptr[f] + t);
  const int m = static_cast<int>(front_rows_.size());
  for (int i = 0; i < m; ++i) map_[front_rows_[i]] = i;
  return nd;
}

// Front f's lower triangle (m rows, leading dimension m, at `a`): zeroed,
// its matrix entries, then the children's contribution blocks (the top of
// the stack) added.
void LdltFactorization::AssembleFront(int f, int nd, double* a) {
  const SymbolicAnalysis& s = symbolic_;
  const int k = s.Columns(f), m = static_cast<int>(front_rows_.size());
  for (int j = 0; j < m; ++j) std::fill(a + j + static_cast<size_t>(j) * m, a + static_cast<size_t>(j + 1) * m, 0.0);
  for (int q = s.entry_ptr[f]; q < s.entry_ptr[f + 1]; ++q) {
    const int r = s.entry_row[q] < k ? s.entry_row[q] : s.entry_row[q] + nd;
    a[r + static_cast<size_t>(s.entry_col[q]) * m] += scaled_[s.entry_pos[q]];
  }
  for (int c = s.child_ptr[f]; c < s.child_ptr[f + 1]; ++c) {
    const int ch = s.children[c];
    const int cm = rows_ptr_[ch + 1] - rows_ptr_[ch] - pivots_[ch];
    const int* crow = &rows_[rows_ptr_[ch] + pivots_[ch]];
    const double* cb = cb_stack_.data() + cb_offset_[ch];
    local_.resize(cm);
    for (int i = 0; i < cm; ++i) local_[i] = map_[crow[i]];
    const int* li = local_.data();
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

bool LdltFactorization::Factorize(const std::vector<double>& values) {
  factored_ = false;
  const SymbolicAnalysis& s = symbolic_;
  if (!analyzed_ || values.size() != s.entry_pos.size()) return false;
  const auto t0 = std::chrono::steady_clock::now();
  for (double v : values)
    if (!std::isfinite(v)) return false;
  Equilibrate(values);
  const int nf = s.NumFronts();
  FactorizationSummary sum;
  sum.predicted_flops = s.flops;
  sum.analysis_seconds = summary_.analysis_seconds;
  sum.analysis_reused = summary_.analysis_reused;
  sum.fronts = nf;
  // The factors are written in place: each front is assembled and factored
  // where its L columns stay (l_ grows only when delays make fronts grow;
  // no allocation, copy or clearing of L per factorization).
  size_t cb_top = 0, l_used = 0, rows_used = 0;
  for (int f = 0; f < nf; ++f) {
    const int nd = FrontRows(f);
    const int k = s.Columns(f), m = static_cast<int>(front_rows_.size()), nfs = k + nd;
    sum.largest_front = std::max(sum.largest_front, m);
    const size_t mm = static_cast<size_t>(m) * m;
    if (l_.size() < l_used + mm) l_.resize(std::max(l_used + mm, l_.size() + l_.size() / 4));
    if (rows_.size() < rows_used + m) {
      rows_.resize(std::max(rows_used + m, rows_.size() + rows_.size() / 4));
      kinds_.resize(rows_.size(), PivotKind::kOne);
    }
    double* a = l_.data() + l_used;
    AssembleFront(f, nd, a);
    if (s.child_ptr[f] < s.child_ptr[f + 1]) cb_top = cb_offset_[s.children[s.child_ptr[f]]];

    const bool root = s.parent[f] == -1;
    order_.resize(m);
    const FrontResult res = FactorFront(a, m, m, nfs, root, options_.pivot_threshold,
                                        options_.zero_pivot_tolerance, order_.data(),
                                        kinds_.data() + rows_used, &work_);
    for (int i = 0; i < m; ++i) rows_[rows_used + i] = front_rows_[order_[i]];
    rows_used += m;
    rows_ptr_[f + 1] = static_cast<int>(rows_used);
    const int p = res.eliminated;
    pivots_[f] = p;
    // Push this front's contribution block (its lower triangle, packed
    // square), then keep only the L columns.
    const int cm = m - p;
    if (!root) {
      cb_offset_[f] = static_cast<long long>(cb_top);
      const size_t need = cb_top + static_cast<size_t>(cm) * cm;
      if (cb_stack_.size() < need) cb_stack_.resize(need);
      for (int j = 0; j < cm; ++j)
        std::copy(a + (p + j) + static_cast<size_t>(p + j) * m, a + m + static_cast<size_t>(p + j) * m,
                  cb_stack_.begin() + cb_top + j + static_cast<size_t>(j) * cm);
      cb_top = need;
      sum.delayed_pivots += nfs - p;
    }
    l_used += static_cast<size_t>(m) * p;
    l_ptr_[f + 1] = static_cast<long long>(l_used);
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
            &solve_work_);
}

void LdltFactorization::Solve(Eigen::VectorXd* x) const { Solve(x->data()); }

void LdltFactorization::Solve(double* x) const {
  const SymbolicAnalysis& s = symbolic_;
  const int n = s.n, nf = s.NumFronts();
  solve_work_.resize(n);
  double* w = solve_work_.data();
  for (int k = 0; k < n; ++k) w[k] = x[s.perm[k]] * scale_[s.perm[k]];
  // L: forward, fronts in order.
  for (int f = 0; f < nf; ++f) {
    const int m = rows_ptr_[f + 1] - rows_ptr_[f], p = pivots_[f];
    const int* r = &rows_[rows_ptr_[f]];
    const PivotKind* kind = &kinds_[rows_ptr_[f]];
    const double* l = &l_[l_ptr_[f]];
    for (int t = 0; t < p; ++t) {
      const double* c1 = l + static_cast<size_t>(t) * m;
      if (kind[t] == PivotKind::kTwoFirst) {
        const double* c2 = c1 + m;
        const double x1 = w[r[t]], x2 = w[r[t + 1]];
        for (int i = t + 2; i < m; ++i) w[r[i]] -= c1[i] * x1 + c2[i] * x2;
        ++t;
      } else {
        const double x1 = w[r[t]];
        if (x1 != 0.0)
          for (int i = t + 1; i < m; ++i) w[r[i]] -= c1[i] * x1;
      }
    }
  }
  // D.
  for (int f = 0; f < nf; ++f) {
    const int m = rows_ptr_[f + 1] - rows_ptr_[f], p = pivots_[f];
    const int* r = &rows_[rows_ptr_[f]];
    const PivotKind* kind = &kinds_[rows_ptr_[f]];
    const double* l = &l_[l_ptr_[f]];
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
    const int m = rows_ptr_[f + 1] - rows_ptr_[f], p = pivots_[f];
    const int* r = &rows_[rows_ptr_[f]];
    const PivotKind* kind = &kinds_[rows_ptr_[f]];
    const double* l = &l_[l_ptr_[f]];
    for (int t = p - 1; t >= 0; --t) {
      const double* c = l + static_cast<size_t>(t) * m;
      if (kind[t] == PivotKind::kTwoSecond) {
        const double* c0 = c - m;
        double s0 = 0, s1 = 0;
        for (int i = t + 1; i < m; ++i) {
          const double v = w[r[i]];
          s0 += c0[i] * v;
          s1 += c[i] * v;
        }
        w[r[t - 1]] -= s0;
        w[r[t]] -= s1;
        --t;
      } else {
        double s1 = 0;
        for (int i = t + 1; i < m; ++i) s1 += c[i] * w[r[i]];
        w[r[t]] -= s1;
      }
    }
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
