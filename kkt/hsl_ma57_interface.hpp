// Our LDL^T behind the five MA57 entry points that Ipopt 3.11's MA57
// interface calls (Ipopt/src/Algorithm/LinearSolvers/IpMa57TSolverInterface.cpp,
// reached through the run-time loader's LSL_setMA57 in HSLLoader.h), so that
// Debian's libipopt uses it with `linear_solver ma57` and no rebuild.
// Plain C signatures (FORTRAN_INTEGER_TYPE is int in Debian's build); no
// Ipopt types. core/kkt_linear_solver.* registers them.
//
// The contract, as Ipopt 3.11.9 uses it (read there, not copied):
// * ma57id(cntl[5], icntl[20]) once per linear-solver object (InitializeImpl);
//   Ipopt then overwrites ICNTL(1,2,4,5,6,7,11,12,15,16) and CNTL(1) = its
//   ma57_pivtol (default 1e-8; IncreaseQuality raises it to pivtol^0.75,
//   up to ma57_pivtolmax 1e-4, and factorizes again).
// * ma57ad(n, ne, irn, jcn, lkeep, keep, iwork, icntl, info[40], rinfo[20])
//   (ours keeps the pattern; the symbolic phase runs at the first ma57bd,
//   whose values choose the zero-diagonal pairs)
//   once per structure (InitializeStructure: every OptimizeTNLP, and the
//   restoration phase's own solver object): 1-based triplets of one
//   triangle, duplicates to be summed; LKEEP = 5n + ne + max(n, ne) + 42,
//   KEEP zeroed by Ipopt and kept by it between calls, IWORK 5n. Ipopt
//   reads only INFO(1) (< 0: prints an error) and INFO(9), INFO(10): it
//   allocates FACT of INFO(9) * ma57_pre_alloc (1.05) doubles and IFACT of
//   INFO(10) * 1.05 ints, and passes both to every later call.
// * ma57bd(n, ne, a, fact, lfact, ifact, lifact, lkeep, keep, iwork, icntl,
//   cntl, info, rinfo) for each new matrix (values in the triplet order):
//   Ipopt takes INFO(24) as the number of negative eigenvalues (compared
//   with the number of constraints for its inertia test), INFO(1) = 0
//   success, 4 singular (rank INFO(25); Ipopt then perturbs), -3 / -4 not
//   enough FACT / IFACT (it grows them to INFO(17) / INFO(18) with ma57ed
//   and calls again), any other nonzero INFO(1): fatal.
// * ma57cd(job = 1, n, fact, lfact, ifact, lifact, nrhs, rhs, lrhs = n,
//   work, lwork = n nrhs, iwork, icntl, info): solves in place; Ipopt does
//   its own iterative refinement around it.
// * ma57ed(...) only after -3 / -4 from ma57bd, which we never return.
//
// Where the state lives: the factorization objects, their workspace and a
// pointer to the caller's analysis cache belong to the Ma57Context that the
// caller installs for the duration of its Ipopt call (a thread_local
// pointer, restored on destruction, so each thread and each nested solve
// has its own; worker threads run Ipopt too). That pointer is the one piece
// of per-thread state, forced by the callbacks, which carry no user data. ma57ad creates
// one object per Ipopt linear-solver object and writes its index and the
// context's identity into KEEP; ma57bd copies them into IFACT (Ipopt keeps
// both arrays per object), where ma57cd, which gets no KEEP, finds them.
// Without a context every entry point fails with INFO(1) < 0 and Ipopt
// stops with an error in the step computation: nothing is shared between
// solves.
//
// Pivot threshold: LdltOptions::pivot_threshold is a floor, scaled by the
// square root of Ipopt's raises of CNTL(1) above its initial 1e-8 (its
// IncreaseQuality: 1e-8, 1e-6, 3.2e-5, 1e-4 give the floor times 1, 10,
// 56, 100, capped at 0.5), so that each raise Ipopt asks for changes the
// factors (under a plain max with the floor the three raises would
// refactorize to identical ones). The inertia is that of D whatever the
// threshold (congruence); a small threshold risks growth, which the
// refinement below removes.
//
// Solves (ma57cd) are refined on the factorized matrix to a relative
// residual of 1e-15 (at most 4 steps): Ipopt's own refinement stops at a
// ratio of 1e-10, and the first solve of a threshold-pivoted factorization
// can be far from it.
#pragma once

#include <memory>
#include <vector>

#include "kkt/ldlt_factorization.hpp"

namespace cavopt::kkt {

/// What the entry points did within one context.
struct Ma57Counts {
  int analyses = 0, factorizations = 0, singular = 0, solves = 0, failures = 0;
  /// Analyses taken from the context's cache (same pattern and pairs as an
  /// earlier one: analysis_cache.hpp).
  int reused_analyses = 0;
  double analysis_seconds = 0, factor_seconds = 0, solve_seconds = 0;
  double flops = 0;            // all factorizations
  int delayed_pivots = 0;      // all factorizations
  FactorizationSummary last;   // of the last factorization
};

/// The state of the MA57 entry points on this thread while it lives (RAII;
/// nests: the previous context is restored on destruction).
class Ma57Context {
 public:
  /// `cache` (may be null: every analysis done afresh) must outlive the
  /// context; its owner shares it between calls on the same meshes.
  explicit Ma57Context(const LdltOptions& options = {}, AnalysisCache* cache = nullptr);
  ~Ma57Context();
  Ma57Context(const Ma57Context&) = delete;
  Ma57Context& operator=(const Ma57Context&) = delete;

  const Ma57Counts& Counts() const { return counts_; }
  /// The matrix of the last factorization (for benchmarks and tests), if
  /// `keep_last_matrix` was set before it.
  bool keep_last_matrix = false;
  const SparseSymmetric& LastMatrix() const { return last_matrix_; }

  static Ma57Context* Current();

  /// Fault injection (tests of the fallback): the n-th factorization from
  /// now and every later one fail as one of non-finite values does
  /// (INFO(1) = -1, counted in Counts().failures); 0 plants nothing.
  void PlantFailure(int nth) { planted_failure_ = nth; }
  /// Whether the factorization starting now is a planted failure.
  bool PlantedFailureNow() {
    if (planted_failure_ <= 0) return false;
    if (planted_failure_ == 1) return true;  // stays 1: every later one fails too
    --planted_failure_;
    return false;
  }

  struct Instance {
    LdltFactorization factorization;
    SparseSymmetric matrix;     // its pattern, values of the last ma57bd
    std::vector<int> position;  // triplet -> matrix.values index
    bool analyzed = false;      // at the first ma57bd, with its values
    double norm = 0;            // ||matrix||_inf (both triangles), of the last ma57bd
    Eigen::VectorXd b, x, ax, r, previous;  // ma57cd's refinement workspace
  };
  Instance* Create();
  Instance* Find(int index);
  const LdltOptions& Options() const { return options_; }
  Ma57Counts* MutableCounts() { return &counts_; }
  /// Threads the factorizations of this context use (not owned; null:
  /// LdltOptions::threads of their own), from the next analysis on.
  void SetWorkers(WorkerThreads* workers) { workers_ = workers; }
  WorkerThreads* Workers() const { return workers_; }
  void KeepMatrix(const SparseSymmetric& a) {
    if (keep_last_matrix) last_matrix_ = a;
  }

 private:
  LdltOptions options_;
  AnalysisCache* cache_;
  std::vector<std::unique_ptr<Instance>> instances_;
  Ma57Counts counts_;
  SparseSymmetric last_matrix_;
  WorkerThreads* workers_ = nullptr;
  int planted_failure_ = 0;
  Ma57Context* previous_;
};

// The entry points, with the argument lists of HSLLoader.h's ma57*_t.
void Ma57id(double* cntl, int* icntl);
void Ma57ad(int* n, int* ne, const int* irn, const int* jcn, int* lkeep, int* keep, int* iwork,
            int* icntl, int* info, double* rinfo);
void Ma57bd(int* n, int* ne, double* a, double* fact, int* lfact, int* ifact, int* lifact,
            int* lkeep, int* keep, int* iwork, int* icntl, double* cntl, int* info, double* rinfo);
void Ma57cd(int* job, int* n, double* fact, int* lfact, int* ifact, int* lifact, int* nrhs,
            double* rhs, int* lrhs, double* work, int* lwork, int* iwork, int* icntl, int* info);
void Ma57ed(int* n, int* ic, int* keep, double* fact, int* lfact, double* newfac, int* lnew,
            int* ifact, int* lifact, int* newifc, int* linew, int* info);

}  // namespace cavopt::kkt
