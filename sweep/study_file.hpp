// Study files (TOML): a name, a base case, sweep blocks. Parsed and checked
// completely before anything runs; every problem is reported at once with
// file, line and key.
//
//   [study]
//   name = "qmin"                   # letters, digits, _ and -
//   description = "Effect of q_min (thesis §5.3)"
//   seeding = "nearest"             # or "cold": every case from the program's own guess
//   extra_starts = ["guess"]        # round 1 starts besides the planned neighbour (default none):
//                                   # guess, bank_low, bank_high, reversal_early, reversal_late
//   polish_passes = 8               # rounds of re-solving from neighbours' solutions (0 = off)
//   polish_optima = 1               # polish from this many of each neighbour's lowest distinct optima
//   seed_limit_path = false         # a seed over the case's heat-load limit is tightened to it stepwise
//   plan_width = 2                  # the pool the seeds are planned for (wider: shorter
//                                   # warm-start chains, for a cluster; sweep/study_shards.hpp)
//   seed_perturbation = 0.0         # relative perturbation of every seed (a robustness check)
//   watchdog_factor = 3             # a polishing start ends (watchdog) past this many times
//                                   # the iterations of its case's first solve (0 = off)
//   include = ["weights.toml"]      # other study files (relative to this one) whose
//                                   # cases join this study's, each keeping its own
//                                   # base and seeding and registered under its name
//
//   [base]                          # any case parameter; omitted = the spec's nominal
//   nodes = 100
//   k3 = 0.1
//
//   [[sweep]]
//   kind = "grid"                   # cartesian product of the listed values
//   q_min_kpa = [11.97, 23.94, 35.91, 47.88]
//
//   [[sweep]]
//   kind = "one_at_a_time"          # each parameter over its values, the others at base
//   k1 = [0.1, 1, 10, 100]
//   k2 = [0.1, 1, 10, 100]
//   nodes = [50, 100]               # in any block: crossed with all of its cases
//
//   [[sweep]]
//   kind = "list"                   # explicit cases, each a table of overrides
//   cases = [ { k1 = 10 }, { q_min_kpa = 20.0, heat_load_max_mj_m2 = 1500 } ]
//
//   [[search]]                      # a design search or a feasibility frontier
//   ...                             # (sweep/study_search.hpp)
#pragma once

#include <string>
#include <vector>

#include "case/case_spec.hpp"
#include "sweep/study_search.hpp"

namespace cavopt {

/// The bounds every study file is held to, so that no input can exhaust
/// memory or time: checked before parsing (size, kind of file, nesting) or
/// before expanding (cases), each with its number in the message.
struct StudyLimits {
  static constexpr size_t kMaxFileBytes = 1 << 20;  // 1 MiB per study file
  static constexpr int kMaxNesting = 32;            // arrays and inline tables
  /// toml11 scans a value's whole line for each value it reads, so a long
  /// line costs its length squared; lists can be split over lines.
  static constexpr size_t kMaxLineBytes = 8192;
  static constexpr size_t kMaxCases = 50000;        // entries of a study, includes too
  static constexpr size_t kMaxNameLength = 64;      // study.name
  static constexpr int kMaxIncludeDepth = 16;
};

/// One problem in a study file.
struct StudyError {
  std::string file;
  int line = 0;  // 0 when the file could not be read at all
  std::string key;
  std::string message;
  std::string ToString() const;  // "file:line: key: message"
};

/// One case of the expansion, with where in the file it came from.
struct StudyCase {
  CaseSpec spec;
  int line = 0;  // the sweep block's line (the [base] line for the base case)
  bool cold = false;  // from a study with seeding = "cold"
  /// The extra starts its study file asks for (SearchPolicy::extra_starts;
  /// a case of several files has them all).
  std::vector<std::string> extra_starts;
};

enum class SeedingMode { kNearest, kCold };

/// How hard a study searches for each case's optimum (issue 13), from the
/// [study] table. The top-level file's policy governs the run; an included
/// file's extra_starts are added for its own cases (so the weights study
/// can ask for the start that finds its k3 = 100 optimum).
/// Round 1 solves each case from its planned neighbour and from each of
/// `extra_starts` (the program's guess and its variants, core/initial_guess.hpp);
/// each later round (at most `polish_passes`) re-solves every case from each
/// neighbour's solution it has not started from yet, and keeps what is better.
struct SearchPolicy {
  /// Defaults by measurement on studies/thesis.toml (2 workers; issue 13's
  /// notes): the guess start cost 258 worker-s there and improved one case
  /// (1.8 %); issue 34 made it a default all the same (guess_start, below).
  /// Polishing reaches its fixed point
  /// there in 7 passes (all 27 polished cases): after 3, four heat-limited
  /// cases still had untried neighbour solutions; passes 4-6 lowered them
  /// by 4-22 % (Q_max = 1400: 0.00918 -> 0.00721) for ~60 s of wall time,
  /// and the 7th found nothing. 8 leaves a pass to spare.
  std::vector<std::string> extra_starts = {};
  /// Every case on a fixed mesh also starts from the program's own guess
  /// (issue 34): on an 8-case q_min grid at N = 30 the planned chain alone
  /// ends on an optimum family 20-24 % above the one a guess start finds
  /// (J 0.0081224 against 0.0065358 at 11.97 kPa), and which family a run
  /// reached hung on whether a worker crashed. On studies/thesis.toml it
  /// costs 27 % more worker time (759 against 598 worker-s, one sitting)
  /// and lowers one case (Q_max = 2000: 0.0046574 -> 0.0045717), none
  /// higher. Not on adaptive meshes: on studies/thesis_adaptive.toml the
  /// guess starts' round-1 optima sent polishing to worse fixed points, 8
  /// heat-limited cases 1.5-11.1 % higher (polishing is greedy: more starts
  /// can end higher); `extra_starts = ["guess"]` asks for it there. A
  /// cold-planned case's first start is this start already. Study key
  /// `guess_start` (false = the planned chain and `extra_starts` only, the
  /// policy before issue 34); read from the top study file only.
  bool guess_start = true;
  int polish_passes = 8;
  /// A polishing round starts each case from this many of each neighbour's
  /// lowest distinct optima (its solution, then the optima of its other
  /// converged attempts, distinct to 1e-6 relative), each at most once; 1 =
  /// its solution only (the policy before). Measured on
  /// studies/thesis_adaptive.toml with linear_solver = "cavopt" (2 workers,
  /// one run after the other): 3 took 384 attempts and 437 s against 137
  /// and 279 s, and moved Q_max = 1900 from 0.5 % above docs/results.md's J
  /// to 0.38 % below, 1300-1400 below it, 1600-1700 still 0.10-0.28 % above.
  /// Not yet a default: every default change moves the heat-limited cases
  /// to other fixed points (issue 34), and the study has not been rerun
  /// with MUMPS and 3.
  int polish_optima = 1;
  /// Every seeded start whose seed's heat load is over its case's limit
  /// goes by the seed limit path (core/limit_path.hpp,
  /// LimitPath::Options::from_seeds, where it is measured). Off by default.
  bool seed_limit_path = false;
  /// Databases whose stored solutions of the same problems (CaseSpec::
  /// ProblemHash: every key but the mesh's and the solver's equal) become
  /// extra round-1 starts (start "imported"), copied into the run's database
  /// with their origin (imported_point), so that a known optimum survives a
  /// code, solver or mesh change (issue 34). Paths as the study names them,
  /// relative to its folder, resolved; a missing file is skipped with a
  /// warning. Read from the top study file only. An adaptive case also
  /// imports, from the run's own database, the solutions of its problem on
  /// other meshes (sweep/imported_starts.hpp).
  std::vector<std::string> seeds_from = {};
  /// The seeds are planned for a pool this wide, whatever runs them (so
  /// they depend on the study file alone). A wider plan has shorter
  /// warm-start chains and more cold starts: what a cluster needs
  /// (`cavopt plan --shards` shows the waves it takes).
  int plan_width = 2;
  /// Neighbours of a case for polishing: the nearest case on each side
  /// along each swept axis, and the cases at its least distance and those
  /// within `neighbour_reach` times it (PolishNeighbours).
  double neighbour_reach = 1.5;
  int max_neighbours = 4;
  /// Every seed's primal point multiplied by (1 + e u), u in [-1, 1] fixed
  /// per variable: a check that the chosen optima do not hang on rounding.
  double seed_perturbation = 0.0;
  /// The watchdog of polishing starts (issue 32): one ends, recorded as
  /// ended by the watchdog, once its Ipopt calls pass this many times the
  /// iterations of its case's first solve, and at least
  /// `watchdog_floor_iterations` (a case whose first solve took 20
  /// iterations may still need 100 from a neighbour's point); its case keeps
  /// the solution it had. 0 = off. The floor is no study key (tests lower it).
  double watchdog_factor = 3.0;
  int watchdog_floor_iterations = 100;
  bool IsValid(std::string* why) const;
};

struct StudyDefinition {
  std::string name, description;
  std::string file_path, file_text;
  SeedingMode seeding = SeedingMode::kNearest;
  SearchPolicy search;
  CaseSpec base;
  /// The expansion in file order, duplicates included (the thesis's weight
  /// study has 12 entries and 10 distinct cases).
  std::vector<StudyCase> entries;
  /// The distinct cases in first-appearance order.
  std::vector<StudyCase> DistinctCases() const;
  /// The included studies (already expanded into `entries` too).
  std::vector<StudyDefinition> included;
  /// The [[search]] blocks (sweep/study_search.hpp), this file's and its
  /// included files', each name once; their cases are added as the run
  /// goes on (sweep/design_case_source.hpp).
  std::vector<StudySearch> searches;
};

/// Parses, validates and expands a study file and the files it includes. On
/// any error returns false with every error found in *errors (and *study
/// untouched).
bool LoadStudyFile(const std::string& path, StudyDefinition* study,
                   std::vector<StudyError>* errors);
/// The same from text (`path` only names it in messages).
bool ParseStudyText(const std::string& text, const std::string& path, StudyDefinition* study,
                    std::vector<StudyError>* errors);

}  // namespace cavopt
