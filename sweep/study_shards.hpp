// How a study is cut into shards (issue 14): `cavopt run --shard I/N` solves
// shard I's share of the study's next *wave*, into its own database (a copy
// of the merged results so far); `cavopt merge` brings the shards together,
// and the next wave starts from the merged database.
//
// The seeds are the study's plan (sweep/study_plan.hpp), the same as a local
// run's, so a sharded study gives the local run's answers. A wave is what can
// run from the merged results: each shard runs every start of its cases that
// is ready, and goes on along its own warm-start chains (a case's seed solved
// by the same shard in the same wave); a case whose seed another shard solves
// waits for the next wave. Polishing rounds are a wave each (every start of a
// round seeds from the previous round's solutions).
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "sweep/seed_planner.hpp"

namespace cavopt {

/// The shard (1..count) of each case's first solve, from the plan in plan
/// order: a case stays in its seed's shard while that shard holds no more
/// than its share of the plan's estimated work, else it goes to the least
/// loaded shard (lowest number on a tie) and waits a wave for its seed.
std::map<int64_t, int> AssignShards(const std::vector<PlannedJob>& plan, int count);

/// The wave (1, 2, ...) in which each case's first solve can run under that
/// assignment: its seed's wave, plus one where the seed is in another shard.
std::map<int64_t, int> FirstSolveWaves(const std::vector<PlannedJob>& plan,
                                       const std::map<int64_t, int>& shard_of);

}  // namespace cavopt
