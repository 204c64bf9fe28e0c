// The cases of a study with [[search]] blocks (issue 36) or adaptive
// [[sweep]]s (issue 38, design/adaptive_sampler.hpp): the study's own
// list, then, each time the run's first solves drain, the points its
// searches ask for next. Each search is replayed against the store
// (design/optimize_search.hpp, design/frontier_search.hpp), so it is a
// function of the evaluations stored: a resumed run replays it, re-solves
// nothing, and goes on from where it was.
//
//   DesignCaseSource source(study);
//   RunSweep(options, source, "design.db");   // cases added until every search ends
//
// An evaluation is the case's first solve: its planned start from the
// nearest solved case (an optimize search's: from that case's best start,
// SeedsFromBestStart), and the study's extra starts (the program's guess on
// a fixed mesh). Its result: solved (converged; verified and certified as
// the case asks), infeasible (no start converged and every start that ended
// was ended by Ipopt's infeasibility detection, Infeasible_Problem_Detected,
// or by the heat check's verdict: the warm start from a feasible neighbour
// and the cold guess alike; or a target's closest approach showed it out of
// reach: UnsolvedResult), or failed (anything else: an iteration or time
// limit, a restoration or numerical failure, a crash). The cases the
// searches add are not polished: polishing after the search would change
// the values it was steered by, and
// a resumed search would take another path. An adaptive sweep's are,
// after it has ended: the run asks sources for cases only before its first
// polishing round, and a resumed run resumes at the round it was in, so
// the sweep reads first solves alone and inserts the same points whatever
// polishing does next. Its stored steps are the points as it read them;
// their cases' solutions, the polished curve. (A point that is also one of
// the study's own cases is polished as a study case: a search resumed after
// that polishing would read the polished value there. None of
// studies/design.toml's searches hits its grid exactly.)
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "design/frontier_search.hpp"
#include "design/optimize_search.hpp"
#include "results_schema/search_records.hpp"
#include "sweep/case_source.hpp"
#include "sweep/job_kind.hpp"

namespace cavopt {

/// A search replayed against the stored evaluations.
struct SearchReplay {
  design::OptimizeOutcome optimize;  // kind optimize
  design::FrontierOutcome frontier;  // kind frontier
  design::AdaptiveOutcome adaptive;  // kind adaptive
  std::vector<CaseSpec> missing;     // the cases to solve next
  bool Finished() const { return missing.empty(); }
  SearchRecord record;               // as the store holds it (study_id left 0)
};

/// A footprint's reachable target is one the vehicle flies to: a case that
/// converged but whose RK4 check (verify = true) misses its target by more
/// than this is not shown reachable. Why: on the adaptive mesh from 81
/// nodes, targets 8900 km away converged while their refinement passes hit
/// the iteration cap, and RK4 missed them by 85 and 167 km.
inline constexpr double kFootprintMaxMissM = 1000.0;

/// A footprint's view of an evaluation: solved, but missed by RK4 by more
/// than `max_miss_m`, it is kFailed (not classified unreachable either),
/// its reason the miss. An unverified case (no e_pos) stays solved.
design::Evaluation AsReached(design::Evaluation e, double max_miss_m);

/// How a case no start solved counts (its round-1 attempts; running or
/// interrupted ones are skipped): kInfeasible if a start's closest approach
/// showed its target out of reach (the reach check), or if every start ended
/// infeasible (Ipopt's infeasibility detection, or the heat check's verdict)
/// and none came within reach of its limit by a closest approach; kFailed
/// otherwise.
design::Evaluation::Result UnsolvedResult(const std::vector<AttemptRecord>& attempts);

/// Evaluations read from the store, each once (a case's first solve is
/// final by the time a search reads it).
class StoredEvaluations {
 public:
  explicit StoredEvaluations(const ResultsReader& reader) : reader_(reader) {}
  /// The evaluation of job `id` for a search over `variables`.
  const design::Evaluation& Of(int64_t id, const std::vector<std::string>& variables);
  /// Of, as a footprint sees it (AsReached with kFootprintMaxMissM).
  const design::Evaluation& Reached(int64_t id, const std::vector<std::string>& variables);

 private:
  design::Evaluation Read(int64_t id, const std::vector<std::string>& variables) const;
  const ResultsReader& reader_;
  JobKinds kinds_;  // which jobs are guided flights
  std::map<std::pair<int64_t, std::vector<std::string>>, design::Evaluation> cache_, reached_;
};

/// `job_of` maps a case hash to the run's job of that case (cases the run
/// does not have are missing).
SearchReplay ReplaySearch(const StudySearch& search, StoredEvaluations& stored,
                          const std::map<std::string, int64_t>& job_of);

class DesignCaseSource : public CaseSource {
 public:
  explicit DesignCaseSource(const StudyDefinition& study);
  const StudyDefinition& Study() const override { return study_; }
  std::vector<StudyCase> Initial() const override { return study_.DistinctCases(); }
  std::vector<CaseSpec> More(const CaseSourceView& view) override;
  /// The study's own cases and an adaptive sweep's are polished as the
  /// study asks; a search's not.
  bool Polishes(const CaseSpec& spec) const override;
  /// A search's case makes its search's extra starts (StudySearch::extra_starts).
  std::vector<std::string> ExtraStarts(const CaseSpec& spec) const override;
  /// A footprint's probes and an adaptive sweep's points (each round's lie
  /// in different intervals, each with its two solved ends nearby). A
  /// footprint's probes: those of one wave lie on different rays, each
  /// with its ray's solved end nearby. Planned together, the 15000 km probe
  /// of one ray seeded the next ray's, and when it failed that one started
  /// cold and failed too (the first wave of studies/footprint.toml: 30 of
  /// its 32 far probes started cold, one was classified by the reach check).
  bool SeedsFromSolvedOnly(const CaseSpec& spec) const override;
  /// An optimize search's evaluations: each starts warm from its seed's
  /// reported answer, the best of the seed's starts, so that the warm chain
  /// follows the lowest optima its cold starts find. From the seed's first
  /// solve, on studies/design.toml, 13 of the gradient search's 23
  /// evaluations reported a cold start's optimum while the next one started
  /// from the warm start's higher one: J read 0.0100, 0.0105 and 0.0116 at
  /// Q_max 1326.11, 1326.33 and 1326.26 MJ/m^2.
  bool SeedsFromBestStart(const CaseSpec& spec) const override;
  /// A footprint's probes when it asks (start_on_seed_mesh; issue 37): a far
  /// target's flight is thousands of seconds long and the 81-node starting
  /// mesh does not hold it, while the reached neighbour's refined mesh does.
  /// Measured on the rays -12 and 20 degrees (nominal entry, 16
  /// evaluations): both far ends 8852 km instead of 6612 and 5850 km, J
  /// 0.0045-0.0049 instead of 0.015-0.046 near the edge, every case within
  /// the mesh tolerance, 101 s against 346 s.
  bool StartsOnSeedMesh(const CaseSpec& spec) const override;
  /// An optimize search's evaluation: the solved case of lowest J among
  /// those tighter or equal in every bound and equal in all else
  /// (case/case_bounds.hpp; ties: the lower job id), whose solution meets
  /// every constraint of the evaluation, so that J as the search reads it
  /// falls as its bounds loosen. From the nearest case, on
  /// studies/design.toml COBYLA read J = 0.01006 at Q_max = 1346.4 MJ/m^2
  /// (seeded from 1350) where CCSA had 0.00907 at 1339.3, and ended at
  /// 1364.6, outside the reference grid's bracket (1320, 1330]. None
  /// (no such case): the nearest.
  std::optional<int64_t> PlannedSeed(const CaseSpec& spec, const CaseSourceView& view) const override;
  /// Every search's rows as of the last More.
  void Record(ResultsWriter& writer, int64_t study_id) override;

 private:
  const StudyDefinition& study_;
  JobKinds kinds_;                 // which cases are optimizations
  std::set<std::string> initial_;  // case hashes of the study's own list
  std::vector<SearchRecord> last_;
  std::unique_ptr<StoredEvaluations> stored_;  // of the run's store
  const ResultsReader* stored_reader_ = nullptr;
};

}  // namespace cavopt
