// `cavopt report` against the number of cases: a database of N solved cases
// (one M = 50 solution stored under N values of q_min, so every case has
// its 50 nodes and sensitivities) written as one page. Reading the
// database, building the data document and writing the page; the plotting
// library is read each time, as the command does.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "core/case_solver.hpp"
#include "report/html_report.hpp"
#include "results_schema/results_writer.hpp"

namespace {

const cavopt::CaseResult& NominalM50() {
  static const cavopt::CaseResult r = [] {
    cavopt::CaseSpec spec;
    std::string why;
    spec.Set("nodes", int64_t{50}, &why);
    return cavopt::SolveCase(spec.SolverOptions(), spec.Parameters(), spec.Nodes());
  }();
  return r;
}

// One database per size, made once and kept for the process; removed at exit.
struct Databases {
  std::map<int, std::string> paths;
  ~Databases() {
    for (const auto& [cases, path] : paths) {
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
    }
  }
};

std::string DatabaseOf(int cases) {
  static Databases made_once;
  std::map<int, std::string>& made = made_once.paths;
  auto it = made.find(cases);
  if (it != made.end()) return it->second;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("cavopt-report-bench-" + std::to_string(::getpid()) + "-" +
                             std::to_string(cases) + ".db")).string();
  std::filesystem::remove(path);
  cavopt::ResultsWriter w(path);
  const int64_t study = w.AddStudy({"bench", "report benchmark", "", "[study]\nname = \"bench\"\n"});
  for (int i = 0; i < cases; ++i) {
    cavopt::CaseSpec spec;
    std::string why;
    spec.Set("nodes", int64_t{50}, &why);
    spec.Set("q_min_kpa", 11.97 + 0.01 * i, &why);
    const int64_t job = w.AddJob(spec);
    w.LinkJob(study, job, i);
    w.RecordResult(job, spec, NominalM50());
  }
  w.Checkpoint();
  return made[cases] = path;
}

void BM_WriteReport(benchmark::State& state) {
  const int cases = static_cast<int>(state.range(0));
  if (!NominalM50().Converged()) {
    state.SkipWithError("the M = 50 nominal case did not converge");
    return;
  }
  const std::string db = DatabaseOf(cases);
  cavopt::ReportOptions options;
  if (!std::filesystem::exists(options.plotting_library)) {
    state.SkipWithError("plotly.js is not installed (scripts/install-deps.sh)");
    return;
  }
  size_t bytes = 0;
  for (auto _ : state) {
    std::ostringstream page;
    cavopt::ReportSummary summary;
    cavopt::WriteReport(options, db, page, &summary);
    bytes = summary.bytes;
  }
  state.counters["page_MB"] = static_cast<double>(bytes) / 1e6;
  state.SetItemsProcessed(state.iterations() * cases);
}
BENCHMARK(BM_WriteReport)->Arg(30)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
