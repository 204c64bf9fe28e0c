// One footprint ray (issue 37), end to end: a study of one ray straight
// ahead (N = 30, 250 km brackets, range 300-12000 km) run into a fresh
// database by the built program's workers, against its baseline in the
// same run, one solve of the ray's reference case (the thesis's target) the
// same way. The ratio is the ray's cost in reference solves; the number of
// cases it solved is reported as a counter.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <unistd.h>

#include "results_schema/results_reader.hpp"
#include "sweep/sweep_runner.hpp"

namespace {

constexpr const char* kBase = R"([study]
name = "bench"
[base]
nodes = 30
max_iterations = 300
)";

cavopt::StudyDefinition Parse(const std::string& text) {
  cavopt::StudyDefinition s;
  std::vector<cavopt::StudyError> errors;
  if (!cavopt::ParseStudyText(text, "bench.toml", &s, &errors)) throw std::runtime_error(errors[0].ToString());
  return s;
}

void RunInto(const cavopt::StudyDefinition& study, int workers, benchmark::State& state) {
  const std::string db = "/tmp/cavopt_footprint_bench_" + std::to_string(getpid()) + ".db";
  cavopt::SweepRunner::Options o;
  o.worker_binary = CAVOPT_BINARY;
  o.workers = workers;
  int64_t cases = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix);
    state.ResumeTiming();
    cavopt::RunSweep(o, study, db);
    state.PauseTiming();
    cases = static_cast<int64_t>(cavopt::ResultsReader(db).SelectJobs({}).size());
    state.ResumeTiming();
  }
  state.counters["cases"] = static_cast<double>(cases);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix);
  std::filesystem::remove_all(db + ".logs");
}

void BM_FootprintRay(benchmark::State& state) {
  RunInto(Parse(std::string(kBase) + R"([[search]]
name = "ray"
kind = "footprint"
azimuths_deg = [0]
range_km = { min = 300, max = 12000, tolerance = 250 }
)"), static_cast<int>(state.range(0)), state);
}
BENCHMARK(BM_FootprintRay)->ArgName("workers")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

void BM_FootprintReferenceCase(benchmark::State& state) {
  RunInto(Parse(std::string(kBase) + "[[sweep]]\nkind = \"list\"\ncases = [ { target_downrange_km = 2799.689 } ]\n"),
          1, state);
}
BENCHMARK(BM_FootprintReferenceCase)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

}  // namespace
