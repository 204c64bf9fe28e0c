// Sparse symmetric indefinite LDL^T with exact inertia: a multifrontal
// factorization over the fronts of a SymbolicAnalysis.
//
//   kkt::LdltFactorization f;
//   f.Analyze(pattern, {});           // once per sparsity pattern
//   f.Factorize(a.values);            // each new matrix of that pattern
//   f.Solve(&x);                      // x = A^-1 x
//   f.Inertia();                      // (positive, negative, zero)
//
// Why multifrontal with threshold pivoting and delays (no static pivot
// perturbation): Ipopt decides its Hessian shift from the number of
// negative eigenvalues, so the inertia must be that of A itself, not of a
// perturbed matrix. Each front eliminates its fully summed columns with
// threshold 1x1/2x2 pivoting (dense_ldlt.hpp); a column that fails is
// delayed to the parent front, where more of its row is summed; at a root
// everything left is pivoted by Bunch-Kaufman and what is zero there counts
// as zero eigenvalues (singular). D is then congruent to A (Sylvester), so
// its inertia is A's up to rounding of the pivots' signs.
//
// The numeric phase reuses its buffers: after the first factorization of a
// pattern, later ones allocate only when delayed pivots make fronts grow,
// and each front is assembled and factored where its L columns stay.
// Deterministic: a fixed order of operations and pivot choices that depend
// on the values alone (BLAS with one thread). With LdltOptions::threads > 1
// (or SetWorkers) disjoint subtrees of fronts are eliminated on several
// threads, then the fronts above them on one: each front's arithmetic is
// unchanged, so the factors and every solve are the same bits.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "kkt/analysis_cache.hpp"
#include "kkt/dense_ldlt.hpp"
#include "kkt/sparse_symmetric.hpp"
#include "kkt/subtree_partition.hpp"
#include "kkt/symbolic_analysis.hpp"
#include "kkt/worker_threads.hpp"

namespace cavopt::kkt {

struct LdltOptions {
  /// Threshold u of the pivot test (MA57's CNTL(1)); in (0, 0.5]. Larger is
  /// more stable, smaller delays fewer pivots.
  double pivot_threshold = 0.01;
  /// A pivot candidate of magnitude at most this is not taken; at a root
  /// front, a column with every entry at most this is a zero pivot (the
  /// matrix is singular). Absolute, as MA57's CNTL(2) (1e-20): Ipopt's KKT
  /// matrices mix entries of 1e-10 and 1e+10 legitimately (barrier terms),
  /// so a threshold relative to the largest entry would call regular
  /// matrices singular.
  double zero_pivot_tolerance = 1e-20;
  /// Factorize S A S with S a positive diagonal equilibration (symmetric
  /// Ruiz iterations: every row's largest entry near 1), solve through it.
  /// The inertia is A's (congruence); the threshold test becomes scale
  /// free: Ipopt's matrices mix entries of 1e-8 and 1e+8, and unscaled, a
  /// threshold of 1e-4 delays 2786 pivots of the nominal's last matrix at
  /// 155 nodes (36 Mflop).
  bool scaling = true;
  /// Threads of the numeric phase: disjoint subtrees of fronts are
  /// eliminated at once (subtree_partition.hpp), the fronts above them
  /// after. The factors, the inertia and every solve are the same bits for
  /// any number (each front's arithmetic is), so this is a speed setting
  /// only; 1 where other processes keep the cores busy (a study's workers).
  int threads = 1;
  SymbolicOptions symbolic;

  bool IsValid(std::string* why) const;
};

struct Inertia {
  int positive = 0, negative = 0, zero = 0;
  bool operator==(const Inertia&) const = default;
};

/// What the last factorization did.
struct FactorizationSummary {
  double flops = 0;               // actual, delays included
  double predicted_flops = 0;     // from the analysis, no delays
  long long factor_nonzeros = 0;  // of L (strictly lower) plus D
  int fronts = 0, largest_front = 0;
  int delayed_pivots = 0;         // columns passed to a parent front
  int two_by_two = 0;             // 2x2 pivots
  Inertia inertia;
  double analysis_seconds = 0, factor_seconds = 0;
  /// The analysis came from the factorization's cache (analysis_cache.hpp).
  bool analysis_reused = false;

  std::string Report() const;
};

class LdltFactorization {
 public:
  /// Symbolic phase; false (with why) on invalid options or pattern. An
  /// identical earlier analysis in the cache (SetAnalysisCache) is reused;
  /// the zero-diagonal pairs are always chosen anew from `pattern`'s values.
  bool Analyze(const SparseSymmetric& pattern, const LdltOptions& options, std::string* why);
  /// Numeric phase on values of the analyzed pattern (CSC order). False if
  /// not analyzed or the values are not finite; a singular matrix is a
  /// success with Inertia().zero > 0.
  bool Factorize(const std::vector<double>& values);
  /// Solves A x = b in place (b on entry). Zero pivots give 0 components.
  void Solve(Eigen::VectorXd* x) const;
  void Solve(double* x) const;
  /// Where later Analyze calls look for, and keep, their analyses (none:
  /// each is done afresh). The cache must outlive those calls.
  void SetAnalysisCache(AnalysisCache* cache) { cache_ = cache; }
  /// Threads to factorize with (not owned; must outlive the calls): its
  /// helpers plus the caller, instead of LdltOptions::threads and threads
  /// of this object's own. Taken at the next Analyze. Null: its own.
  void SetWorkers(WorkerThreads* workers) { external_workers_ = workers; }
  /// The pivot threshold of the next factorizations (Ipopt raises it).
  void SetPivotThreshold(double u) { options_.pivot_threshold = u; }

  Inertia GetInertia() const { return summary_.inertia; }
  const FactorizationSummary& Summary() const { return summary_; }
  const SymbolicAnalysis& Symbolic() const { return symbolic_; }
  /// How the fronts are split over LdltOptions::threads.
  const SubtreePartition& Partition() const { return partition_; }
  int Dimension() const { return symbolic_.n; }

 private:
  LdltOptions options_;
  AnalysisCache* cache_ = nullptr;
  SymbolicAnalysis symbolic_;
  bool AnalyzeSymbolic(const SparseSymmetric& pattern, const ZeroDiagonalPairing& pairing,
                       std::string* why);
  bool analyzed_ = false, factored_ = false, analysis_reused_ = false;
  FactorizationSummary summary_;

  // Where the fronts of each part (a thread's subtrees; the last part: the
  // fronts above them) keep their factors: each front's rows (new
  // numbering) in pivot order, then its contribution block's; its L
  // columns (front rows x pivots, by columns); its pivot kinds; its
  // contribution block until the parent is assembled. And the part's
  // scratch, so that parts run on their own threads.
  struct Part {
    std::vector<double> l, cb, work;
    std::vector<int> rows, map, order, front_rows, local;
    std::vector<PivotKind> kinds;  // per front row, indexed as rows
    size_t l_used = 0, rows_used = 0, cb_top = 0;
    int index = 0;
  };
  std::vector<Part> parts_;
  SubtreePartition partition_;
  std::unique_ptr<WorkerThreads> own_workers_;
  WorkerThreads* external_workers_ = nullptr;
  WorkerThreads* workers_ = nullptr;  // the ones the partition was made for
  // Per front: its part, row count, pivots, and offsets in its part.
  std::vector<int> front_part_, front_m_, pivots_;
  std::vector<size_t> rows_off_, l_off_, cb_offset_;
  std::vector<FrontResult> results_;  // summed in front order after the parts
  std::vector<double> scale_, scaled_;  // S (original numbering) and S A S's values
  std::vector<int> pattern_col_ptr_, pattern_row_;  // the analyzed pattern (CSC)
  void Equilibrate(const std::vector<double>& values);
  void FactorOne(int f, Part* part);
  // Where front f's factors are: its rows, pivot kinds and L columns.
  struct FrontFactors {
    int m, pivots;
    const int* rows;
    const PivotKind* kinds;
    const double* l;
  };
  FrontFactors Factors(int f) const {
    const Part& part = parts_[front_part_[f]];
    return {front_m_[f], pivots_[f], part.rows.data() + rows_off_[f],
            part.kinds.data() + rows_off_[f], part.l.data() + l_off_[f]};
  }
  int FrontRows(int f, Part* part) const;
  void AssembleFront(int f, int nd, double* a, Part* part) const;
  // Workspace.
  mutable std::vector<double> solve_work_, front_work_;
};

/// Iterative refinement: x = A^-1 b from `f` (a factorization of `a`), then
/// x += A^-1 (b - A x) until the relative residual ||b - A x||_inf /
/// (||A||_inf ||x||_inf + ||b||_inf) is at most `tolerance` or `max_steps`
/// corrections are spent. Returns the final relative residual.
double SolveRefined(const SparseSymmetric& a, const LdltFactorization& f, const Eigen::VectorXd& b,
                    Eigen::VectorXd* x, double tolerance = 1e-14, int max_steps = 10);

}  // namespace cavopt::kkt
