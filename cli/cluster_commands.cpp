#include "cli/cluster_commands.hpp"

#include <iostream>
#include <memory>

#include "results_schema/database_merge.hpp"
#include "sweep/slurm_submit.hpp"
#include "sweep/study_file.hpp"

namespace cavopt {

namespace {

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

int Merge(const MergeArgs& a) {
  try {
    const DatabaseMerge::Summary s = MergeShards(DatabaseMerge::Options{}, a.out, a.shards);
    std::cout << s.Report() << "  database         " << a.out << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cavopt merge: " << e.what() << "\n";
    return 2;
  }
}

struct SubmitArgs {
  std::string study, db;
  SlurmSubmit::Options options;
};

int Submit(SubmitArgs& a) {
  StudyDefinition s;
  std::vector<StudyError> errors;
  if (!LoadStudyFile(a.study, &s, &errors)) {
    for (const StudyError& e : errors) std::cerr << e.ToString() << "\n";
    std::cerr << errors.size() << " error(s) in " << a.study << "; nothing was submitted\n";
    return 2;
  }
  std::string why;
  if (!a.options.IsValid(&why)) {
    std::cerr << "cavopt submit: " << why << "\n";
    return 2;
  }
  a.options.log = &std::cerr;
  try {
    const SlurmSubmit::Summary sum = SubmitStudy(a.options, a.study, s, a.db);
    std::cout << sum.Report();
    if (sum.outcome == SlurmSubmit::Outcome::kSubmitted)
      std::cout << "  progress: cavopt status --db " << a.db << "\n";
    return sum.outcome == SlurmSubmit::Outcome::kAlreadyQueued ? 3 : 0;
  } catch (const std::exception& e) {
    std::cerr << "cavopt submit: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void AddClusterCommands(CLI::App& app, int* exit_code) {
  auto ma = std::make_shared<MergeArgs>();
  CLI::App* m = app.add_subcommand(
      "merge", "Merge shard databases of one study into one (idempotent; the better solution of a case wins)");
  m->add_option("out", ma->out, "Merged database (created if missing)")->required();
  m->add_option("shards", ma->shards, "Shard databases")->required();
  m->callback([ma, exit_code] { *exit_code = Merge(*ma); });

  auto sa = std::make_shared<SubmitArgs>();
  CLI::App* s = app.add_subcommand(
      "submit", "Run a study on a Slurm cluster: job arrays of shards, one wave at a time, merged into --db");
  s->add_option("study", sa->study, "Study file (TOML), on a file system the nodes see")->required();
  s->add_option("--db", sa->db, "Merged results database (on a file system the nodes see)")->required();
  s->add_option("--tasks", sa->options.tasks, "Shards: array tasks per wave, at most")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  s->add_option("--workers-per-task", sa->options.workers_per_task, "Worker processes (CPUs) per task")
      ->check(CLI::Range(1, 256))->capture_default_str();
  s->add_option("--partition", sa->options.partition, "Slurm partition");
  s->add_option("--time", sa->options.time, "Time limit per task (Slurm's format, e.g. 2:00:00)");
  s->add_flag("--dry-run", sa->options.dry_run, "Print the next wave's batch scripts; submit and write nothing");
  s->callback([sa, exit_code] { *exit_code = Submit(*sa); });
}

}  // namespace cavopt
