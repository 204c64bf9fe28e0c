// Continuation in a binding limit (issue 34): a case started from the
// program's guess whose solve at its heat-load limit fails
// (`cavopt solve --nodes 100 --heat-load-max-mj-m2 1100` ended
// Infeasible_Problem_Detected at the M = 25 rung, though the thesis study
// reaches that case by its chain from the unlimited case) is solved again:
// the ladder is climbed without the limit, and on the case's first mesh the
// limit is tightened from the unlimited solution's heat load to the case's
// in geometric steps, each warm-started from the last; a step that fails is
// retried with its step halved. "Infeasible" is reported only when the path
// itself fails, with the last limit it reached in the message.
//
// Only as a fallback: taken for every heat-limited guess start, the path
// reached other optima than the direct solves, and through polishing the
// thesis study ended 2.9-10.9 % higher at 1100-1400 MJ/m^2 (the path's
// optima there are not the chain's).
//
// From a seed (Options::from_seeds, study key seed_limit_path): a seed whose
// heat load is over the case's limit is tightened from that load in the
// same steps, with no unlimited solve first.
#pragma once

#include <string>

namespace cavopt {

struct LimitPath {
  struct Options {
    /// Off: a failed solve at the limit is final (the behaviour before
    /// issue 34).
    bool enabled = true;
    /// Each step tightens the limit to no less than this fraction of the
    /// last one reached. Measured on `--nodes 100 --k3 0.1` at 1100 MJ/m^2
    /// (a loaded machine): 0.85 took 5 steps, 89 s, and ended at J =
    /// 0.0692; 0.93 took 11 steps, 52 s (smaller steps converge faster),
    /// and ended at 0.06135, 2.9 % above the thesis study's 0.059619.
    double step_ratio = 0.93;
    /// A failed step is retried with its logarithmic step halved, at most
    /// this many times in a row.
    int max_halvings = 4;
    /// A seeded start whose seed's heat load exceeds the case's limit (a
    /// neighbour with a looser limit) tightens the limit from the seed's
    /// load to the case's in the same steps, each warm from the last,
    /// instead of one solve at the case's limit. Off by default: measured
    /// on the adaptive thesis study (every seeded start of a study, the
    /// study key `seed_limit_path`), it lowered Q_max = 1100-1400 by 0.001-
    /// 0.114 % and raised 1600-1900 by 0.015-0.31 % with MUMPS (raised
    /// 0.5-0.9 % with ours); the search is greedy, and which fixed point it
    /// reaches moves with every start.
    bool from_seeds = false;
    bool IsValid(std::string* why) const;
  };
};

/// A heat-load limit [J/m^2] as people read it: "1100.0 MJ/m^2".
std::string FormatHeatLoadLimit(double q_j_m2);

}  // namespace cavopt
