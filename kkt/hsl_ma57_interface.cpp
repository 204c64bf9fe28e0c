#include "kkt/hsl_ma57_interface.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace cavopt::kkt {

namespace {

// The one piece of per-thread state: which context the entry points serve.
thread_local Ma57Context* current_context = nullptr;

constexpr int kMagic = 0x6b6b7431;  // "kkt1"
constexpr int kInfo = 40;           // Ipopt's wd_info_[40]

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// KEEP / IFACT hold: magic, instance index, the context's address (two halves).
void WriteHandle(int* a, int index, const Ma57Context* c) {
  const auto p = reinterpret_cast<std::uintptr_t>(c);
  a[0] = kMagic;
  a[1] = index;
  a[2] = static_cast<int>(static_cast<std::uint32_t>(p & 0xffffffffu));
  a[3] = static_cast<int>(static_cast<std::uint32_t>(p >> 32));
}
Ma57Context::Instance* ReadHandle(const int* a, int length) {
  Ma57Context* c = Ma57Context::Current();
  if (c == nullptr || length < 4 || a[0] != kMagic) return nullptr;
  const auto p = reinterpret_cast<std::uintptr_t>(c);
  if (a[2] != static_cast<int>(static_cast<std::uint32_t>(p & 0xffffffffu)) ||
      a[3] != static_cast<int>(static_cast<std::uint32_t>(p >> 32)))
    return nullptr;
  return c->Find(a[1]);
}

// Ipopt's pivot tolerance starts at its ma57_pivtol (1e-8) and each
// IncreaseQuality raises it (pivtol^0.75, up to ma57_pivtolmax 1e-4) before
// factorizing the same matrix again. Under our floor those raises would
// change nothing (three identical refactorizations); so the floor is
// scaled by the square root of Ipopt's raise: 1e-8, 1e-6, 3.2e-5, 1e-4 give
// floor x 1, 10, 56, 100 (capped at 0.5).
constexpr double kIpoptInitialPivtol = 1e-8;
double EffectiveThreshold(double requested, double floor) {
  const double raise = std::max(1.0, requested / kIpoptInitialPivtol);
  return std::clamp(floor * std::sqrt(raise), floor, 0.5);
}

// A solve refined on the matrix of the last factorization: Ipopt refines
// with its own residuals too, but stops at a ratio of 1e-10, and a
// threshold-pivoted factorization's first solve can be far from that; so
// the solve it sees is as accurate as the factors allow (a few steps of
// A x = b, each a product and a solve, cheap beside the factorization).
constexpr double kRefineTolerance = 1e-15;
constexpr int kRefineSteps = 4;
// A step is kept only if it lowers the residual (a nearly singular matrix
// can make a correction worse than none).
// The largest row sum of |A| (both triangles), `work` its row sums: once
// per factorization, not per right-hand side (ma57cd is called several
// times on one factorization).
double InfinityNorm(const SparseSymmetric& a, Eigen::VectorXd* work) {
  Eigen::VectorXd& sums = *work;
  sums.setZero(a.n);
  for (int j = 0; j < a.n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      sums(a.row_idx[p]) += std::abs(a.values[p]);
      if (a.row_idx[p] != j) sums(j) += std::abs(a.values[p]);
    }
  return a.n > 0 ? sums.maxCoeff() : 0.0;
}

void RefinedSolve(Ma57Context::Instance& in, double* rhs) {
  const SparseSymmetric& a = in.matrix;
  const int n = a.n;
  Eigen::VectorXd &b = in.b, &x = in.x, &ax = in.ax, &r = in.r, &previous = in.previous;
  b = Eigen::Map<const Eigen::VectorXd>(rhs, n);
  const double norm_a = in.norm;
  x = b;
  in.factorization.Solve(&x);
  double last = std::numeric_limits<double>::infinity();
  for (int step = 0;; ++step) {
    a.Multiply(x, &ax);
    r = b - ax;
    const double res = r.lpNorm<Eigen::Infinity>();
    if (!(res < last)) {  // the last correction did not help: undo it
      x = previous;
      break;
    }
    last = res;
    const double denom = norm_a * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>();
    if ((denom > 0 ? res / denom : 0.0) <= kRefineTolerance || step >= kRefineSteps) break;
    in.factorization.Solve(&r);
    previous = x;
    x += r;
  }
  Eigen::Map<Eigen::VectorXd>(rhs, n) = x;
}

}  // namespace

Ma57Context::Ma57Context(const LdltOptions& options, AnalysisCache* cache)
    : options_(options), cache_(cache), previous_(current_context) {
  current_context = this;
}
Ma57Context::~Ma57Context() { current_context = previous_; }
Ma57Context* Ma57Context::Current() { return current_context; }

Ma57Context::Instance* Ma57Context::Create() {
  instances_.push_back(std::make_unique<Instance>());
  instances_.back()->factorization.SetAnalysisCache(cache_);
  return instances_.back().get();
}
Ma57Context::Instance* Ma57Context::Find(int index) {
  if (index < 0 || index >= static_cast<int>(instances_.size())) return nullptr;
  return instances_[index].get();
}

void Ma57id(double* cntl, int* icntl) {
  std::fill(cntl, cntl + 5, 0.0);
  std::fill(icntl, icntl + 20, 0);
  cntl[0] = LdltOptions{}.pivot_threshold;
  cntl[1] = LdltOptions{}.zero_pivot_tolerance;
}

void Ma57ad(int* n, int* ne, const int* irn, const int* jcn, int* lkeep, int* keep, int*, int*,
            int* info, double*) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fill(info, info + kInfo, 0);
  // Ipopt allocates FACT and IFACT from these even after an error.
  info[8] = 1;
  info[9] = 5;  // IFACT: the 4-int handle (5 * 1.05 rounds down to 5)
  Ma57Context* c = Ma57Context::Current();
  if (c == nullptr || *n < 1 || *ne < 0 || *lkeep < 4) {
    info[0] = -1;
    return;
  }
  std::vector<int> rows(*ne), cols(*ne);
  for (int k = 0; k < *ne; ++k) {
    rows[k] = irn[k] - 1;
    cols[k] = jcn[k] - 1;
  }
  const int index = c->Counts().analyses;  // instances are created one per analysis
  Ma57Context::Instance* in = c->Create();
  std::string why;
  if (!SparseSymmetric::FromTriplets(*n, rows, cols, {}, &in->matrix, &in->position, &why)) {
    info[0] = -1;
    ++c->MutableCounts()->failures;
    ++c->MutableCounts()->analyses;
    return;
  }
  WriteHandle(keep, index, c);
  ++c->MutableCounts()->analyses;
  c->MutableCounts()->analysis_seconds += Seconds(t0);
}

void Ma57bd(int* n, int* ne, double* a, double*, int*, int* ifact, int* lifact, int* lkeep,
            int* keep, int*, int*, double* cntl, int* info, double*) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fill(info, info + kInfo, 0);
  Ma57Context::Instance* in = ReadHandle(keep, *lkeep);
  if (in == nullptr || *lifact < 4 || *n != in->matrix.n ||
      *ne != static_cast<int>(in->position.size())) {
    info[0] = -1;
    if (Ma57Context* c = Ma57Context::Current()) ++c->MutableCounts()->failures;
    return;
  }
  Ma57Context* c = Ma57Context::Current();
  std::fill(in->matrix.values.begin(), in->matrix.values.end(), 0.0);
  for (int k = 0; k < *ne; ++k) in->matrix.values[in->position[k]] += a[k];
  Ma57Counts* counts = c->MutableCounts();
  if (!in->analyzed) {
    // The symbolic phase needs the first values (to pair the zero
    // diagonals: symbolic_analysis.hpp); it is kept for every later matrix.
    const auto ta = std::chrono::steady_clock::now();
    in->factorization.SetWorkers(c->Workers());
    if (!in->factorization.Analyze(in->matrix, c->Options(), nullptr)) {
      info[0] = -1;
      ++counts->failures;
      return;
    }
    in->analyzed = true;
    counts->analysis_seconds += Seconds(ta);
    if (in->factorization.Summary().analysis_reused) ++counts->reused_analyses;
  }
  in->factorization.SetPivotThreshold(EffectiveThreshold(cntl[0], c->Options().pivot_threshold));
  if (c->PlantedFailureNow() || !in->factorization.Factorize(in->matrix.values)) {
    info[0] = -1;  // non-finite values
    ++counts->failures;
    return;
  }
  in->norm = InfinityNorm(in->matrix, &in->ax);
  c->KeepMatrix(in->matrix);
  WriteHandle(ifact, keep[1], c);
  const FactorizationSummary& s = in->factorization.Summary();
  info[13] = *n;                        // INFO(14): entries of D (sizes, informative)
  info[23] = s.inertia.negative;        // INFO(24)
  info[24] = *n - s.inertia.zero;       // INFO(25): rank
  info[21] = s.two_by_two;              // INFO(22): 2x2 pivots
  info[22] = s.delayed_pivots;          // INFO(23)
  if (s.inertia.zero > 0) {
    info[0] = 4;
    ++counts->singular;
  }
  ++counts->factorizations;
  counts->flops += s.flops;
  counts->delayed_pivots += s.delayed_pivots;
  counts->last = s;
  counts->factor_seconds += Seconds(t0);
}

void Ma57cd(int*, int* n, double*, int*, int* ifact, int* lifact, int* nrhs, double* rhs,
            int* lrhs, double*, int*, int*, int*, int* info) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fill(info, info + kInfo, 0);
  Ma57Context::Instance* in = ReadHandle(ifact, *lifact);
  if (in == nullptr || *n != in->matrix.n || *lrhs < *n) {
    info[0] = -1;
    return;
  }
  for (int j = 0; j < *nrhs; ++j) RefinedSolve(*in, rhs + static_cast<size_t>(j) * *lrhs);
  Ma57Counts* counts = Ma57Context::Current()->MutableCounts();
  ++counts->solves;
  counts->solve_seconds += Seconds(t0);
}

void Ma57ed(int*, int* ic, int*, double* fact, int* lfact, double* newfac, int* lnew, int* ifact,
            int* lifact, int* newifc, int* linew, int* info) {
  // Only a copy into the larger array Ipopt allocated (never needed: ma57bd
  // returns no -3 / -4).
  info[0] = 0;
  if (*ic == 0) std::copy(fact, fact + std::min(*lfact, *lnew), newfac);
  else std::copy(ifact, ifact + std::min(*lifact, *linew), newifc);
}

}  // namespace cavopt::kkt
