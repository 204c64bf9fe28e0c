// Benchmarks of issue 12 (segmented and adaptive meshes). Medians over
// repetitions: scripts/bench.sh --benchmark_filter=Mesh. Each solve benchmark
// runs with MUMPS (linear_solver:0) and with our factorization
// (linear_solver:1) side by side, with what each did: factorizations, their
// time, analyses, and (ours) the calls that fell back to MUMPS (issue 32).
#include <benchmark/benchmark.h>

#include <chrono>

#include "bench/guidance_leg.hpp"
#include "bench/mumps_counter.hpp"
#include "core/case_solver.hpp"
#include "core/continuation.hpp"
#include "core/rk4_propagator.hpp"

namespace cavopt {
namespace {

// The benchmark's linear solver: arg `linear_solver` 0 = MUMPS, 1 = ours.
std::string LinearSolver(const benchmark::State& state, int arg) {
  return state.range(arg) != 0 ? "cavopt" : "mumps";
}

// The benchmark's threads per solve (IpoptSolver::Options::threads): arg
// `threads`, absent = 1.
int Threads(const benchmark::State& state, int arg) {
  return state.range(arg) > 0 ? static_cast<int>(state.range(arg)) : 1;
}

// The adaptive start of studies/thesis_adaptive.toml: 81 nodes in 10 segments.
CaseSolver::Options AdaptiveOptions(const std::string& linear_solver = "mumps", int threads = 1) {
  CaseSolver::Options o;
  o.ipopt.linear_solver = linear_solver;
  o.ipopt.threads = threads;
  o.mesh.kind = MeshOptions::Kind::kAdaptive;
  o.mesh.segments = 10;
  return o;
}

// What MUMPS did in the last timed solve (mumps_counter.hpp), per Ipopt
// iteration, and the share of `seconds` it spent factorizing.
void MumpsCounters(benchmark::State& state, int iterations, double seconds) {
  MumpsCounts c;
  if (!ReadMumpsCounts(&c) || iterations < 1 || c.factorizations < 1) return;
  state.counters["factorizations_per_it"] = double(c.factorizations) / iterations;
  state.counters["ms_per_factorization"] = 1e3 * c.factorization_seconds / c.factorizations;
  state.counters["factorizing_share"] = c.factorization_seconds / seconds;
  state.counters["solves_per_it"] = double(c.solves) / iterations;
  state.counters["analyses"] = c.analyses;
  state.counters["ms_analysing"] = 1e3 * c.analysis_seconds;
  state.counters["failed_factorizations"] = c.failed_factorizations;  // INFO(1) = -9: more memory
  state.counters["largest_front"] = c.largest_front;
}

// What the linear solver did in the last timed solves: MUMPS's counts
// (mumps_counter.hpp) or ours's (the results' stage records), per Ipopt
// iteration, with the calls of ours that fell back to MUMPS.
void LinearSolverCounters(benchmark::State& state, const std::vector<const CaseResult*>& results,
                          int iterations, double seconds) {
  const bool ours = !results.empty() && results.back()->given.linear_solver == "cavopt";
  if (!ours) {
    MumpsCounters(state, iterations, seconds);
    return;
  }
  int factorizations = 0, analyses = 0, fallbacks = 0;
  double factor_seconds = 0;
  for (const CaseResult* r : results) {
    factorizations += r->TotalFactorizations();
    analyses += r->TotalAnalyses();
    fallbacks += r->Fallbacks();
    factor_seconds += r->TotalFactorizationSeconds();
  }
  if (iterations < 1 || factorizations < 1) return;
  state.counters["factorizations_per_it"] = double(factorizations) / iterations;
  state.counters["ms_per_factorization"] = 1e3 * factor_seconds / factorizations;
  state.counters["factorizing_share"] = factor_seconds / seconds;
  state.counters["analyses"] = analyses;
  state.counters["fallbacks"] = fallbacks;
}

void Counters(benchmark::State& state, const CaseResult& r) {
  state.counters["ipopt_iterations"] = r.TotalIterations();
  state.counters["passes"] = static_cast<double>(r.passes.size());
  state.counters["nodes"] = r.nodes;
  state.counters["J"] = r.metrics.cost_J;
  state.counters["tolerance_met"] = r.mesh_tolerance_met;
}

// Cold nominal on an adaptive mesh: guess, the M = 25 rung, refinement to
// the default tolerance. The RK4 check runs once, outside the timing.
void BM_MeshColdNominalAdaptive(benchmark::State& state) {
  const CavParameters p;
  CaseResult r;
  for (auto _ : state) {
    ResetMumpsCounts();
    r = SolveCase(AdaptiveOptions(LinearSolver(state, 0), Threads(state, 1)), p, 81);
    if (!r.Converged()) state.SkipWithError("cold adaptive solve did not converge");
  }
  Counters(state, r);
  LinearSolverCounters(state, {&r}, r.TotalIterations(), r.total_seconds);
  if (r.trajectory)
    state.counters["e_pos_m"] = VerifyByPropagation(p, *r.trajectory, PropagationOptions{}).e_pos_m;
}

// What no refinement strategy can beat on this solver stack: the cold
// nominal case solved on its final adaptive mesh known in advance (the
// guess, the M = 25 rung, then one solve on that mesh, no refinement), the
// floor under BM_MeshColdNominalAdaptive. (From the guess straight onto the
// final mesh is slower and lands on another optimum: measured 2.7 s,
// 80 iterations, J 0.004697.)
void BM_MeshColdNominalOnItsFinalMesh(benchmark::State& state) {
  const CavParameters p;
  const std::string solver = LinearSolver(state, 0);
  const CaseResult adaptive = SolveCase(AdaptiveOptions(solver), p, 81);
  if (!adaptive.Converged()) {
    state.SkipWithError("adaptive solve did not converge");
    return;
  }
  CaseSolver::Options rung;
  rung.ladder = {};
  rung.ipopt.tolerance = rung.ladder_tolerance;
  rung.ipopt.linear_solver = solver;
  CaseSolver::Options on_mesh = AdaptiveOptions(solver);
  on_mesh.mesh.refinement.max_passes = 0;
  on_mesh.start_on_seed_mesh = true;
  const CavTranscription final_mesh(p, adaptive.mesh);
  CaseResult r, first;
  int iterations = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    ResetMumpsCounts();
    const auto t0 = std::chrono::steady_clock::now();
    first = SolveCase(rung, p, 25);
    const CavTranscription from(p, first.mesh);
    const CaseSeed seed{p, adaptive.mesh, TransferSolution(from, first.AsSeed(p).point, final_mesh)};
    r = SolveCase(on_mesh, p, adaptive.nodes, &seed);
    if (!first.Converged() || !r.Converged()) state.SkipWithError("a solve did not converge");
    iterations = first.TotalIterations() + r.TotalIterations();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  Counters(state, r);
  state.counters["ipopt_iterations"] = iterations;
  LinearSolverCounters(state, {&first, &r}, iterations, seconds);
  state.counters["J_adaptive"] = adaptive.metrics.cost_J;
}

// Warm: the neighbouring case of the q_min study (11.97 -> 23.94 kPa) from
// the nominal adaptive solution. Arg 0: refined from the case's own starting
// mesh (a study's first solve); 1: from the seed's mesh (start_on_seed_mesh,
// a polishing start).
void BM_MeshWarmNeighbourAdaptive(benchmark::State& state) {
  const CavParameters p;
  const std::string solver = LinearSolver(state, 1);
  const CaseResult base = SolveCase(AdaptiveOptions(solver), p, 81);
  if (!base.Converged()) {
    state.SkipWithError("seed solve did not converge");
    return;
  }
  const CaseSeed seed = base.AsSeed(p);
  CavParameters q = p;
  q.q_min = 23940.0;
  CaseSolver::Options o = AdaptiveOptions(solver, Threads(state, 2));
  o.start_on_seed_mesh = state.range(0) != 0;
  CaseResult r;
  for (auto _ : state) {
    ResetMumpsCounts();
    r = SolveCase(o, q, 81, &seed);
    if (!r.Converged()) state.SkipWithError("warm solve did not converge");
  }
  Counters(state, r);
  LinearSolverCounters(state, {&r}, r.TotalIterations(), r.total_seconds);
}

// The floor under BM_MeshWarmNeighbourAdaptive: the same warm solve on the
// neighbour's final adaptive mesh known in advance (one solve, no
// refinement).
void BM_MeshWarmNeighbourOnItsFinalMesh(benchmark::State& state) {
  const CavParameters p;
  const std::string solver = LinearSolver(state, 0);
  const CaseResult base = SolveCase(AdaptiveOptions(solver), p, 81);
  CavParameters q = p;
  q.q_min = 23940.0;
  CaseSolver::Options o = AdaptiveOptions(solver);
  o.start_on_seed_mesh = true;
  const CaseSeed seed = base.AsSeed(p);
  const CaseResult refined = SolveCase(o, q, 81, &seed);
  if (!base.Converged() || !refined.Converged()) {
    state.SkipWithError("seed or neighbour solve did not converge");
    return;
  }
  const CavTranscription from(p, base.mesh), to(q, refined.mesh);
  const CaseSeed on_final{q, refined.mesh, TransferSolution(from, seed.point, to)};
  o.mesh.refinement.max_passes = 0;
  o.ipopt.threads = Threads(state, 1);
  CaseResult r;
  for (auto _ : state) {
    ResetMumpsCounts();
    r = SolveCase(o, q, 81, &on_final);
    if (!r.Converged()) state.SkipWithError("warm solve did not converge");
  }
  Counters(state, r);
  LinearSolverCounters(state, {&r}, r.TotalIterations(), r.total_seconds);
}

// One closed-loop re-solve as the guidance loop makes it, on K segments of
// 51 nodes in all (K = 1: the thesis's global segment; K = 0: the studies'
// loop, the plan adaptive from 10 segments of 51 nodes and the re-solve on
// the rest of its mesh), at the guidance study's tolerance (1e-6): a 10 s
// leg through a +5 % dense atmosphere, then the re-solve from the remaining
// plan and its multipliers, with the loop's barrier or Ipopt's adaptive one.
void BM_MeshGuidanceResolve(benchmark::State& state) {
  const int segments = static_cast<int>(state.range(0));
  const bool carried = segments == 0;
  CaseSolver::Options o;
  o.ipopt.linear_solver = LinearSolver(state, 1);
  o.ipopt.tolerance = 1e-6;
  o.ipopt.threads = Threads(state, 3);
  // One cache for the re-solves, as a flight has (SimulateGuidance): the
  // structure and its pairs kept from re-solve to re-solve (ours; MUMPS
  // analyzes anew).
  o.ipopt.kkt_analysis_cache =
      std::make_shared<kkt::AnalysisCache>(kkt::kAnalysisCacheSize, kkt::PairReuse::kWhileTheyHold);
  o.mesh.segments = carried ? 10 : segments;
  const int nodes = 51;
  CaseSolver::Options plan_options = o;
  if (carried) plan_options.mesh.kind = MeshOptions::Kind::kAdaptive;
  // Arg 2: 1 = the barrier of the loop's re-solves (GuidanceSimulation's
  // default, monotone from 1e-7), 0 = Ipopt's adaptive one, the baseline.
  if (state.range(2) != 0) {
    o.ipopt.mu_strategy = GuidanceSimulation::Options{}.resolve_mu_strategy;
    o.ipopt.warm_start_mu_init = GuidanceSimulation::Options{}.resolve_mu_init;
  } else {
    o.ipopt.mu_strategy = "adaptive";
  }
  const std::optional<GuidanceLeg> cycle = MakeGuidanceLeg(plan_options, nodes);
  if (!cycle) {
    state.SkipWithError("plan did not converge");
    return;
  }
  if (carried) {
    o.mesh.given = RemainingMesh(cycle->plan.mesh, 10.0 / cycle->plan.trajectory->FinalTime());
    if (o.mesh.given->degrees() != cycle->plan.mesh.degrees()) {  // the plan's multipliers would not fit
      state.SkipWithError("the re-solve's mesh shed a segment of the plan's");
      return;
    }
  }
  int iterations = 0;
  double seconds = 0.0;
  CaseResult r;
  for (auto _ : state) {
    const CaseSeed seed = cycle->Seed(o.mesh.given);
    ResetMumpsCounts();
    r = SolveCase(o, cycle->next, nodes, &seed);
    if (!r.Converged()) state.SkipWithError("re-solve did not converge");
    iterations = r.summary.iterations;
    seconds = r.total_seconds;
  }
  state.counters["ipopt_iterations"] = iterations;
  LinearSolverCounters(state, {&r}, iterations, seconds);
}

// Cost of one Ipopt iteration against the total node count, averaged over
// a whole warm solve as a study makes it: the neighbouring case q_min =
// 13 kPa from the M = 50 nominal solution (primal and duals) interpolated
// onto the mesh. Arg 0: the node count; arg 1: 0 = one global segment, else
// segments of degree 10. (The first iterations from a cold point cost several
// factorizations each, Ipopt's inertia correction, and would dominate a
// short fixed-iteration count.)
void BM_MeshIterationCost(benchmark::State& state) {
  const int nodes = static_cast<int>(state.range(0));
  const bool segmented = state.range(1) != 0;
  const CavParameters p;
  const std::string solver = LinearSolver(state, 2);
  static const CaseResult kBase = SolveCase(CaseSolver::Options{}, CavParameters{}, 50);
  const Mesh mesh = segmented ? Mesh::Uniform((nodes - 1) / 10, nodes, true) : Mesh::Single(nodes - 1);
  const CaseSeed seed{p, kBase.mesh, kBase.AsSeed(p).point};
  CavParameters q = p;
  q.q_min = 13000.0;
  CaseSolver::Options o;
  o.mesh.segments = mesh.NumSegments();
  o.ipopt.linear_solver = solver;
  double per_iteration = 0.0;
  int iterations = 0;
  for (auto _ : state) {
    const CaseResult r = SolveCase(o, q, nodes, &seed);
    if (!r.Converged()) state.SkipWithError("warm solve did not converge");
    iterations = std::max(1, r.summary.iterations);
    per_iteration = r.summary.solve_seconds / iterations;
    state.SetIterationTime(per_iteration);
  }
  state.counters["ms_per_iteration"] = 1e3 * per_iteration;
  state.counters["ipopt_iterations"] = iterations;
}

// `threads`: of the timed solve (1 when absent); the answers are the same bits.
BENCHMARK(BM_MeshColdNominalAdaptive)->ArgNames({"linear_solver", "threads"})
    ->Args({0, 1})->Args({1, 1})->Args({0, 2})->Args({1, 2})
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_MeshColdNominalOnItsFinalMesh)->ArgName("linear_solver")->Arg(0)->Arg(1)
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_MeshWarmNeighbourOnItsFinalMesh)->ArgNames({"linear_solver", "threads"})
    ->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_MeshWarmNeighbourAdaptive)->ArgNames({"on_seed_mesh", "linear_solver", "threads"})
    ->ArgsProduct({{0, 1}, {0, 1}, {1, 2}})->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_MeshGuidanceResolve)->ArgNames({"segments", "linear_solver", "loop_barrier", "threads"})
    ->ArgsProduct({{0, 1, 5, 10}, {0, 1}, {0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_MeshIterationCost)
    ->ArgNames({"nodes", "segmented", "linear_solver"})
    ->ArgsProduct({{51, 101, 151, 201, 301, 401}, {1}, {0, 1}})
    ->ArgsProduct({{51, 101, 151, 201}, {0}, {0, 1}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cavopt
