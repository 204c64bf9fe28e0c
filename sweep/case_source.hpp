// Where a run's cases come from. The run starts with a source's initial
// cases, planned together (sweep/study_plan.hpp), and asks it for more each
// time its first solves have drained (the pool idle, nothing queued, before
// polishing starts), so that cases can depend on earlier results (a search
// over parameters, adaptive sampling). An added case is registered as a job
// of the study (linked after the study's own cases), planned from its
// nearest solved neighbour (PlanSeeds), solved and polished like the others;
// a resumed run reads it back from the job table.
//
//   StudyCaseSource source(study);               // the study file's fixed list
//   SweepRunner::Summary s = RunSweep(options, source, "results.db");
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "case/case_spec.hpp"
#include "results_schema/results_reader.hpp"
#include "sweep/study_file.hpp"

namespace cavopt {

class ResultsWriter;

/// What a source sees of the run when asked for more: the run's cases so far
/// (the initial ones and those added, on a resumed run those of earlier runs
/// too), and the store, read-only, for their results.
class CaseSourceView {
 public:
  struct Case {
    int64_t job_id = 0;
    CaseSpec spec;
    bool solved = false;  // its first solve ended with a solution
  };
  CaseSourceView(const ResultsReader& results, std::vector<Case> cases);

  const std::vector<Case>& Cases() const { return cases_; }
  /// Whether the run has this case (by its case hash) already.
  bool Has(const CaseSpec& spec) const;
  const ResultsReader& Results() const { return results_; }

 private:
  const ResultsReader& results_;
  std::vector<Case> cases_;
  std::set<std::string> hashes_;  // of cases_
};

class CaseSource {
 public:
  virtual ~CaseSource() = default;
  /// The study the cases belong to: its name and file (the registration),
  /// base, search policy and the studies it includes.
  virtual const StudyDefinition& Study() const = 0;
  /// The cases the run starts with; the same on every run of the study (a
  /// resumed run plans them again, in case-hash order).
  virtual std::vector<StudyCase> Initial() const = 0;
  /// Cases to add now (empty: none). Called whenever the first solves have
  /// drained, until it returns none; a case the run has already is ignored,
  /// so a source may decide from the view alone. An added case follows its
  /// study's seeding and extra starts.
  virtual std::vector<CaseSpec> More(const CaseSourceView& view) = 0;
  /// Whether the run polishes this case (as its study asks); a source whose
  /// decisions read its cases' first solves says no for those it added.
  virtual bool Polishes(const CaseSpec&) const { return true; }
  /// The round-1 starts an added case makes besides its study's
  /// (SearchPolicy::extra_starts), by start name.
  virtual std::vector<std::string> ExtraStarts(const CaseSpec&) const { return {}; }
  /// Whether an added case is seeded only from the run's solved cases, not
  /// from another case added with it (whose solve may fail, leaving this
  /// one to start cold from the program's guess).
  virtual bool SeedsFromSolvedOnly(const CaseSpec&) const { return false; }
  /// Whether an added case's warm start is from its seed's best round-1
  /// solution (the one the seed reports) instead of its seed's first solve
  /// (the planned start, or its cold fallback), once all the seed's round-1
  /// starts have ended.
  virtual bool SeedsFromBestStart(const CaseSpec&) const { return false; }
  /// Whether an added adaptive case's seeded round-1 starts refine from the
  /// seed's own mesh, as polishing starts do, instead of from the case's
  /// starting mesh (CaseSolver::Options::start_on_seed_mesh).
  virtual bool StartsOnSeedMesh(const CaseSpec&) const { return false; }
  /// An added case's planned seed when the source chooses it, one of the
  /// view's solved cases; none: the seed planner's (the nearest solved case).
  virtual std::optional<int64_t> PlannedSeed(const CaseSpec&, const CaseSourceView&) const {
    return std::nullopt;
  }
  /// After each More: the source's own rows written (a design search's
  /// path), so that the store says where it stands.
  virtual void Record(ResultsWriter&, int64_t /*study_id*/) {}
};

/// The study file's cases, all at once: nothing is added later.
class StudyCaseSource : public CaseSource {
 public:
  explicit StudyCaseSource(const StudyDefinition& study) : study_(study) {}
  const StudyDefinition& Study() const override { return study_; }
  std::vector<StudyCase> Initial() const override { return study_.DistinctCases(); }
  std::vector<CaseSpec> More(const CaseSourceView&) override { return {}; }

 private:
  const StudyDefinition& study_;
};

/// A case added to a study by an earlier run: its job and the seed it was
/// planned from (none: cold).
struct AddedCase {
  int64_t job_id = 0;
  std::optional<int64_t> planned_seed;
};

/// The cases added to study `study_id` by earlier runs: those linked at
/// `first_position` (the number of its initial cases) and after, in the
/// order they were added.
std::vector<AddedCase> StoredAddedCases(const ResultsReader& reader, int64_t study_id,
                                        int first_position);

}  // namespace cavopt
