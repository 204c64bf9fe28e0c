// Benchmarks of issue 32: our KKT factorization (kkt/) beside MUMPS.
// One factorization of a real KKT matrix, the last one Ipopt passed in a
// cold solve of the nominal on 155 nodes in 22 segments and on one global
// segment of 100 nodes, factorized by ours and by MUMPS called directly
// with Ipopt's settings and the ordering CaseSolver gives that mesh; and a
// cold solve of the nominal on 81 nodes in 10 segments with each. Medians
// over the repetitions: cavopt_bench --benchmark_filter=Kkt. Flops and
// delayed pivots (deterministic) are counters beside the times.
#include <benchmark/benchmark.h>
#include <dmumps_c.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bench/mumps_counter.hpp"
#include "core/case_solver.hpp"
#include "core/kkt_linear_solver.hpp"
#include "kkt/analysis_cache.hpp"
#include "kkt/hsl_ma57_interface.hpp"

namespace cavopt {
namespace {

// The matrix Ipopt factorized last in a cold nominal solve with our solver
// on `nodes` nodes in `segments` segments (captured by an outer
// Ma57Context). Cached: the solve takes seconds, every benchmark reads it.
const kkt::SparseSymmetric& CapturedKkt(int nodes, int segments) {
  static std::map<std::pair<int, int>, kkt::SparseSymmetric> cache;  // bench-local memo
  auto it = cache.find({nodes, segments});
  if (it != cache.end()) return it->second;
  kkt::Ma57Context context(IpoptSolver::Options{}.kkt);
  context.keep_last_matrix = true;
  CaseSolver::Options o;
  o.mesh.segments = segments;
  o.ipopt.linear_solver = kKktLinearSolver;
  SolveCase(o, CavParameters::Nominal(), nodes);
  return cache[{nodes, segments}] = context.LastMatrix();
}

// MUMPS on one matrix, as Ipopt 3.11 drives it (symmetric indefinite,
// ICNTL(6) = 7, ICNTL(8) = 77, pivot threshold 1e-6, a workspace margin of
// 100 %), with the ordering ICNTL(7) CaseSolver gives the mesh (QAMD on
// segmented meshes, PORD on a global segment).
class DirectMumps {
 public:
  DirectMumps(const kkt::SparseSymmetric& a, int ordering) {
    for (int j = 0; j < a.n; ++j)
      for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
        irn_.push_back(a.row_idx[p] + 1);
        jcn_.push_back(j + 1);
      }
    values_ = a.values;
    id_.job = -1;
    id_.par = 1;
    id_.sym = 2;
    id_.comm_fortran = -987654;  // MPI_COMM_WORLD of the sequential library
    dmumps_c(&id_);
    id_.icntl[0] = id_.icntl[1] = id_.icntl[2] = -1;
    id_.icntl[3] = 0;
    id_.icntl[5] = 7;
    id_.icntl[6] = ordering;
    id_.icntl[7] = 77;
    id_.icntl[9] = 0;
    id_.icntl[12] = 1;
    id_.icntl[13] = 100;  // Ipopt starts at 10 % and doubles after INFO(1) = -9
    id_.cntl[0] = 1e-6;
    id_.n = a.n;
    id_.nnz = static_cast<MUMPS_INT8>(irn_.size());
    id_.irn = irn_.data();
    id_.jcn = jcn_.data();
    id_.a = values_.data();
    id_.job = 1;
    dmumps_c(&id_);
  }
  ~DirectMumps() {
    id_.job = -2;
    dmumps_c(&id_);
  }
  DirectMumps(const DirectMumps&) = delete;
  DirectMumps& operator=(const DirectMumps&) = delete;
  bool Factorize() {
    id_.job = 2;
    dmumps_c(&id_);
    return id_.infog[0] >= 0;
  }
  const DMUMPS_STRUC_C& Id() const { return id_; }

 private:
  DMUMPS_STRUC_C id_{};
  std::vector<int> irn_, jcn_;
  std::vector<double> values_;
};

// One factorization of the captured matrix of `nodes` in `segments`.
// state.range(0): 0 = ours, 1 = MUMPS; range(1): ours' pivot threshold
// 10^-arg (0: IpoptSolver's); range(2): ours' threads.
void FactorizationBenchmark(benchmark::State& state, int nodes, int segments) {
  const kkt::SparseSymmetric& a = CapturedKkt(nodes, segments);
  state.counters["n"] = a.n;
  state.counters["nonzeros"] = a.NumNonZeros();
  if (state.range(0) == 0) {
    kkt::LdltFactorization f;
    kkt::LdltOptions o = IpoptSolver::Options{}.kkt;
    if (state.range(1) > 0) o.pivot_threshold = std::pow(10.0, -static_cast<double>(state.range(1)));
    o.threads = static_cast<int>(std::max<int64_t>(1, state.range(2)));
    state.counters["threads"] = o.threads;
    state.counters["pivot_threshold"] = o.pivot_threshold;
    std::string why;
    // No cache: ms_analysis is a full analysis, not a cache hit.
    if (!f.Analyze(a, o, &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
    for (auto _ : state)
      if (!f.Factorize(a.values)) {
        state.SkipWithError("factorization failed");
        break;
      }
    const kkt::FactorizationSummary& s = f.Summary();
    state.counters["flops"] = s.flops;
    state.counters["factor_nonzeros"] = static_cast<double>(s.factor_nonzeros);
    state.counters["negative"] = s.inertia.negative;
    state.counters["delayed"] = s.delayed_pivots;
    state.counters["two_by_two"] = s.two_by_two;
    state.counters["largest_front"] = s.largest_front;
    state.counters["ms_analysis"] = 1e3 * s.analysis_seconds;
    state.counters["predicted_speedup"] = f.Partition().PredictedSpeedup();
    state.counters["top_share"] = f.Partition().top_flops / std::max(1.0, f.Partition().total_flops);
  } else {
    const CaseSolver::Options co;
    DirectMumps m(a, segments > 1 ? co.segmented_mumps_pivot_order : co.ipopt.mumps_pivot_order);
    for (auto _ : state)
      if (!m.Factorize()) {
        state.SkipWithError(("MUMPS INFOG(1) = " + std::to_string(m.Id().infog[0])).c_str());
        break;
      }
    state.counters["flops"] = m.Id().rinfog[2];                  // RINFOG(3)
    state.counters["factor_nonzeros"] = m.Id().infog[28];        // INFOG(29)
    state.counters["negative"] = m.Id().infog[11];               // INFOG(12)
    state.counters["delayed"] = m.Id().infog[12];                // INFOG(13)
    state.counters["largest_front"] = m.Id().infog[4];           // INFOG(5)
  }
}

void BM_KktFactorization155Nodes22Segments(benchmark::State& state) {
  FactorizationBenchmark(state, 155, 22);
}
void BM_KktFactorizationGlobal100Nodes(benchmark::State& state) {
  FactorizationBenchmark(state, 100, 1);
}

// What ours did over a whole solve (every rung and pass), from the context
// the solve ran in, as the MUMPS counters report MUMPS's.
void ReportOurCounts(const kkt::Ma57Counts& c, benchmark::State& state) {
  if (c.factorizations == 0) return;
  state.counters["factorizations"] = c.factorizations;
  state.counters["ms_per_factorization"] = 1e3 * c.factor_seconds / c.factorizations;
  state.counters["analyses"] = c.analyses;
  state.counters["reused_analyses"] = c.reused_analyses;
  state.counters["ms_analysis"] = 1e3 * c.analysis_seconds;
  state.counters["mflop_per_factorization"] = 1e-6 * c.flops / c.factorizations;
  state.counters["delayed_per_factorization"] =
      static_cast<double>(c.delayed_pivots) / c.factorizations;
}

// A cold nominal solve on 81 nodes in 10 segments (its ladder included):
// iterations, J, and for either factorization its factorizations, their
// mean time and its analyses over the whole solve. Arg: 0 = ours, 1 = MUMPS.
void BM_KktColdNominal81Nodes10Segments(benchmark::State& state) {
  CaseSolver::Options o;
  o.mesh.segments = 10;
  const bool ours = state.range(0) == 0;
  o.ipopt.linear_solver = ours ? kKktLinearSolver : "mumps";
  CaseResult r;
  kkt::Ma57Counts counts;
  for (auto _ : state) {
    ResetMumpsCounts();
    kkt::AnalysisCache cache;  // a cold solve: nothing analyzed before
    kkt::Ma57Context context(o.ipopt.kkt, &cache);  // collects this solve's counts
    r = SolveCase(o, CavParameters::Nominal(), 81);
    counts = context.Counts();
    if (!r.Converged()) state.SkipWithError("cold solve did not converge");
  }
  state.counters["ipopt_iterations"] = r.TotalIterations();
  state.counters["final_iterations"] = r.summary.iterations;
  state.counters["J"] = r.metrics.cost_J;
  if (ours) ReportOurCounts(counts, state);
  MumpsCounts c;
  if (ReadMumpsCounts(&c) && c.factorizations > 0) {
    state.counters["factorizations"] = c.factorizations;
    state.counters["ms_per_factorization"] = 1e3 * c.factorization_seconds / c.factorizations;
    state.counters["analyses"] = c.analyses;
    state.counters["ms_analysis"] = 1e3 * c.analysis_seconds;
  }
}

// Run with --benchmark_enable_random_interleaving=true so that ours and
// MUMPS see the same machine load (this machine is shared).
BENCHMARK(BM_KktFactorization155Nodes22Segments)->ArgNames({"mumps", "threshold_exp", "threads"})
    ->Args({0, 0, 1})->Args({0, 0, 2})->Args({1, 0, 1})->Args({0, 6, 1})->Args({0, 8, 1})
    ->Unit(benchmark::kMillisecond)->Repetitions(5);
BENCHMARK(BM_KktFactorizationGlobal100Nodes)->ArgNames({"mumps", "threshold_exp", "threads"})
    ->Args({0, 0, 1})->Args({0, 0, 2})->Args({1, 0, 1})->Unit(benchmark::kMillisecond)->Repetitions(5);
BENCHMARK(BM_KktColdNominal81Nodes10Segments)->ArgName("mumps")->Arg(0)->Arg(1)
    ->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

}  // namespace
}  // namespace cavopt
