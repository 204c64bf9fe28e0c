// Starts from solutions stored elsewhere (issue 34): a case of a run (of a
// kind that seeds from neighbours: an optimization) also
// starts from each stored solution of the same problem (CaseSpec::
// ProblemHash: every key but the mesh's and the solver's equal) found
//   * in each database its study names (`seeds_from`), whatever the mesh and
//     solver it was solved with (the same case solved by an earlier cavopt
//     or with MUMPS included), and
//   * for an adaptive case, in the run's own database, on another mesh (the
//     global segment's optimum), from jobs that are no case of this run (so
//     that what one run of a study does never depends on how far an
//     interrupted run of it got).
// Each such solution is copied into the run's database once (imported_point,
// keyed by its source attempt's uid) and the case gets one round-1 start
// "imported" from it (attempt.seed_import), unless its study starts it cold.
// Sources are read once, when the run begins; a missing seeds_from file is
// skipped with a warning.
//
//   ImportedStarts imports(study.search.seeds_from, reader, run_jobs,
//                          /*other_meshes=*/true, &warnings);
//   for (const std::string& uid : imports.For(spec, writer)) QueueImportedStart(uid);
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "case/case_spec.hpp"
#include "results_schema/results_reader.hpp"
#include "results_schema/results_writer.hpp"
#include "sweep/job_kind.hpp"

namespace cavopt {

class ImportedStarts {
 public:
  /// Reads the sources' optimizations: each of `seeds_from` (absolute
  /// paths; one that is the run's own database counts as it), and with
  /// `other_meshes` (not in a cold study) `own`, the run's database, for
  /// adaptive cases; in the run's own database the jobs of `run_jobs` are
  /// left out. Throws std::runtime_error naming the file for a seeds_from
  /// database that exists but cannot be read (an older schema names
  /// `cavopt migrate`).
  ImportedStarts(const std::vector<std::string>& seeds_from, const ResultsReader& own,
                 const std::set<int64_t>& run_jobs, bool other_meshes,
                 std::vector<std::string>* warnings);

  /// The imported solutions `spec` starts from, in source order (seeds_from
  /// in the study's order, then the run's own database), then job order:
  /// each copied into `writer`'s database if it is not there yet.
  std::vector<std::string> For(const CaseSpec& spec, ResultsWriter& writer) const;

 private:
  struct Source {
    std::string path;
    bool own = false;            // the run's database (its cases' jobs left out)
    bool adaptive_only = false;  // unnamed, the run's own: for adaptive cases
    std::unique_ptr<ResultsReader> reader;  // none for the run's own
    std::multimap<std::string, int64_t> jobs;  // problem hash -> job, in job order
  };
  const ResultsReader& ReaderOf(const Source& s) const { return s.reader ? *s.reader : own_; }

  const ResultsReader& own_;
  const JobKinds kinds_;  // a kind whose cases seed from neighbours takes imported starts
  std::vector<Source> sources_;
};

}  // namespace cavopt
