// Benchmarks of issue 2. Run with repetitions and read the medians:
//   scripts/bench.sh   (5 repetitions, aggregates only)
// Each solve's Ipopt iterations are reported as a counter.
#include <benchmark/benchmark.h>

#include <chrono>
#include <optional>
#include <stop_token>

#include "cli/blas_threads.hpp"
#include "core/guidance_simulation.hpp"
#include "core/rk4_propagator.hpp"
#include "core/case_solver.hpp"
#include "core/cav_transcription.hpp"
#include "core/cost_sensitivity.hpp"
#include "core/deadline_runner.hpp"
#include "core/solution_certificate.hpp"
#include "bench/guidance_leg.hpp"

namespace cavopt {
namespace {

// Cold: guess generation, the 25 -> 50 -> 100 continuation and the final solve.
void BM_ColdSolveN100(benchmark::State& state) {
  const CavParameters p;
  int iterations = 0;
  for (auto _ : state) {
    const CaseResult r = SolveCase(CaseSolver::Options{}, p, 100);
    if (!r.Converged()) state.SkipWithError("cold solve did not converge");
    iterations = r.TotalIterations();
  }
  state.counters["ipopt_iterations"] = iterations;
}

// Warm: q_min 11.97 -> 23.94 kPa at the same node count, seeded with the
// nominal solution's primal and dual values.
void WarmQmin(benchmark::State& state, int nodes) {
  const CavParameters p;
  const CaseResult base = SolveCase(CaseSolver::Options{}, p, nodes);
  if (!base.Converged()) {
    state.SkipWithError("seed solve did not converge");
    return;
  }
  const CaseSeed seed = base.AsSeed(p);
  CavParameters q = p;
  q.q_min = 23940.0;
  int iterations = 0;
  for (auto _ : state) {
    const CaseResult r = SolveCase(CaseSolver::Options{}, q, nodes, &seed);
    if (!r.Converged()) state.SkipWithError("warm solve did not converge");
    iterations = r.summary.iterations;
  }
  state.counters["ipopt_iterations"] = iterations;
}
void BM_WarmQminN100(benchmark::State& state) { WarmQmin(state, 100); }
void BM_WarmQminN50(benchmark::State& state) { WarmQmin(state, 50); }

// Warm re-solve of the same N = 50 case from its own solution (the guidance
// loop's situation when nothing has changed).
void BM_WarmResolveSameN50(benchmark::State& state) {
  const CavParameters p;
  const CaseResult base = SolveCase(CaseSolver::Options{}, p, 50);
  const CaseSeed seed = base.AsSeed(p);
  int iterations = 0;
  for (auto _ : state) {
    const CaseResult r = SolveCase(CaseSolver::Options{}, p, 50, &seed);
    iterations = r.summary.iterations;
  }
  state.counters["ipopt_iterations"] = iterations;
}

// Function evaluations at N = 100: they should be a small part of a solve.
void BM_JacobianN100(benchmark::State& state) {
  const CavParameters p;
  const CavTranscription t(p, 99);
  const CaseResult base = SolveCase(CaseSolver::Options{}, p, 25);
  const CavTranscription t25(p, 24);
  const Eigen::VectorXd z = t.Sample(t25.Decode(base.summary.x));
  std::vector<double> v(t.JacobianPattern().NumNonZeros());
  for (auto _ : state) {
    t.JacobianValues(z, v.data());
    benchmark::DoNotOptimize(v.data());
  }
}
void BM_HessianN100(benchmark::State& state) {
  const CavParameters p;
  const CavTranscription t(p, 99);
  const Eigen::VectorXd z = t.Sample(GenerateInitialGuess(p, GuessOptions{}).trajectory);
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(t.NumConstraints());
  std::vector<double> v(t.HessianPattern().NumNonZeros());
  for (auto _ : state) {
    t.HessianValues(z, 1.0, lambda, v.data());
    benchmark::DoNotOptimize(v.data());
  }
}

// One guidance cycle at N = 50 (spec §10): fly the nominal plan 10 s through
// a +5 % dense atmosphere, then re-solve from the true state as the guidance
// loop does (remaining plan and multipliers as the warm start). Arg 1 runs
// the re-solve as the loop does, on DeadlineRunner's thread (a far deadline):
// what the thread costs.
void BM_GuidanceCycleN50(benchmark::State& state) {
  const bool on_thread = state.range(0) != 0;
  CaseSolver::Options o;
  o.ipopt.tolerance = 1e-6;
  const std::optional<GuidanceLeg> cycle = MakeGuidanceLeg(o, 50);
  if (!cycle) {
    state.SkipWithError("plan did not converge");
    return;
  }
  int iterations = 0;
  DeadlineRunner runner;
  for (auto _ : state) {
    const CaseSeed seed = cycle->Seed();
    const auto solve = [&](std::stop_token) { return SolveCase(o, cycle->next, 50, &seed); };
    const CaseResult r =
        on_thread ? runner.Run(std::chrono::steady_clock::now() + std::chrono::hours(1), solve).value
                  : solve(std::stop_token());
    if (!r.Converged()) state.SkipWithError("re-solve did not converge");
    iterations = r.summary.iterations;
  }
  state.counters["ipopt_iterations"] = iterations;
}

// The nominal case solved cold at Arg nodes; none (and the benchmark
// skipped) if it does not converge.
std::optional<CaseResult> SolvedNominal(benchmark::State& state, const CavParameters& p) {
  CaseResult r = SolveCase(CaseSolver::Options{}, p, static_cast<int>(state.range(0)));
  if (r.Converged()) return r;
  state.SkipWithError("solve did not converge");
  return std::nullopt;
}

// The certificate and the sensitivities of a solved case (issue 15), what
// every SolveCase adds to its solve: Arg = nodes.
void BM_CertificateAndSensitivities(benchmark::State& state) {
  const CavParameters p;
  const std::optional<CaseResult> solved = SolvedNominal(state, p);
  if (!solved) return;
  const CaseResult& r = *solved;
  const CavTranscription nlp(p, r.mesh);
  const StartPoint point{r.summary.x, r.summary.lambda, r.summary.z_lo, r.summary.z_up};
  for (auto _ : state) {
    benchmark::DoNotOptimize(CertifySolution({}, nlp, point));
    benchmark::DoNotOptimize(CostSensitivities(nlp, point));
  }
}
BENCHMARK(BM_CertificateAndSensitivities)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

// The RK4 check of spec §8 (h = 1 ms, to impact) of a solved case, what a
// worker adds to a start whose solution it stores: Arg = nodes.
void BM_VerifyByPropagation(benchmark::State& state) {
  const CavParameters p;
  const std::optional<CaseResult> solved = SolvedNominal(state, p);
  if (!solved) return;
  for (auto _ : state)
    benchmark::DoNotOptimize(VerifyByPropagation(p, *solved->trajectory, PropagationOptions{}));
}
BENCHMARK(BM_VerifyByPropagation)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK(BM_ColdSolveN100)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_WarmQminN100)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_WarmQminN50)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_WarmResolveSameN50)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_JacobianN100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HessianN100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GuidanceCycleN50)
    ->ArgName("deadline_thread")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace
}  // namespace cavopt

int main(int argc, char** argv) {
  cavopt::UseOneBlasThread();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
