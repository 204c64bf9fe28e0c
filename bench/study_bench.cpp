// Study-file parsing against its size: a one_at_a_time list of N values,
// 100 values a line (issue 18: one line of 80,000 values took 43 s, since
// toml11 scans a value's whole line for each value; lines are now bounded
// and the per-value line lookups O(log n)). Linear: time per value constant.
#include <benchmark/benchmark.h>

#include <string>

#include "sweep/study_file.hpp"

namespace {

void BM_ParseStudyList(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::string text = "[study]\nname = \"long\"\n[[sweep]]\nkind = \"one_at_a_time\"\nk1 = [";
  for (int i = 0; i < n; ++i) text += std::string(i ? "," : "") + (i % 100 == 99 ? "1\n" : "1");
  text += "]\n";
  for (auto _ : state) {
    cavopt::StudyDefinition s;
    std::vector<cavopt::StudyError> errors;
    benchmark::DoNotOptimize(cavopt::ParseStudyText(text, "bench.toml", &s, &errors));
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_ParseStudyList)->Arg(10000)->Arg(40000)->Arg(160000)->Unit(benchmark::kMillisecond);

}  // namespace
