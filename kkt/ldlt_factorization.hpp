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
// on the values alone (BLAS with one thread).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "kkt/analysis_cache.hpp"
#include "kkt/dense_ldlt.hpp"
#include "kkt/sparse_symmetric.hpp"
#include "kkt/symbolic_analysis.hpp"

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
  /// The pivot threshold of the next factorizations (Ipopt raises it).
  void SetPivotThreshold(double u) { options_.pivot_threshold = u; }

  Inertia GetInertia() const { return summary_.inertia; }
  const FactorizationSummary& Summary() const { return summary_; }
  const SymbolicAnalysis& Symbolic() const { return symbolic_; }
  int Dimension() const { return symbolic_.n; }

 private:
  LdltOptions options_;
  AnalysisCache* cache_ = nullptr;
  SymbolicAnalysis symbolic_;
  bool AnalyzeSymbolic(const SparseSymmetric& pattern, const ZeroDiagonalPairing& pairing,
                       std::string* why);
  bool analyzed_ = false, factored_ = false, analysis_reused_ = false;
  FactorizationSummary summary_;

  // The factors, front by front: its rows (new numbering) in pivot order,
  // then its contribution block's; L's columns (front rows x pivots, by
  // columns); pivot kinds.
  std::vector<int> rows_ptr_, rows_;
  std::vector<long long> l_ptr_;
  std::vector<double> l_;
  std::vector<int> pivots_;          // per front
  std::vector<PivotKind> kinds_;     // per front row, rows_ptr_ indexed
  std::vector<double> scale_, scaled_;  // S (original numbering) and S A S's values
  std::vector<int> pattern_col_ptr_, pattern_row_;  // the analyzed pattern (CSC)
  void Equilibrate(const std::vector<double>& values);
  int FrontRows(int f);
  void AssembleFront(int f, int nd, double* a);
  // Workspace.
  std::vector<double> cb_stack_, work_;
  std::vector<long long> cb_offset_;  // per front: its contribution block in cb_stack_
  std::vector<int> map_, order_, front_rows_, local_;
  mutable std::vector<double> solve_work_;
};

/// Iterative refinement: x = A^-1 b from `f` (a factorization of `a`), then
/// x += A^-1 (b - A x) until the relative residual ||b - A x||_inf /
/// (||A||_inf ||x||_inf + ||b||_inf) is at most `tolerance` or `max_steps`
/// corrections are spent. Returns the final relative residual.
double SolveRefined(const SparseSymmetric& a, const LdltFactorization& f, const Eigen::VectorXd& b,
                    Eigen::VectorXd* x, double tolerance = 1e-14, int max_steps = 10);

}  // namespace cavopt::kkt
