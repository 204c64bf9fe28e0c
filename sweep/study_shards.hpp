// How a study is cut into shards (issue 14): `cavopt run --shard I/N` solves
// shard I's share of the study's next *wave*, into its own database (a copy
// of the merged results so far); `cavopt merge` brings the shards together,
// and the next wave starts from the merged database.
//
// The seeds are the study's plan (sweep/study_plan.hpp), the same as a local
// run's, so a sharded study gives the local run's answers. A wave is what can
// run from the merged results: each shard runs every start of its cases that
// is ready and placed in this wave, and goes on along its own warm-start
// chains (a case's seed solved by the same shard in the same wave); a case
// whose seed another shard solves waits for a later wave. Polishing rounds
// are a wave each (every start of a round seeds from the previous round's
// solutions), their starts dealt out to the shards in turn.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "sweep/seed_planner.hpp"

namespace cavopt {

/// A wave's own cost in the plan's units (a short warm solve at N = 100,
/// about 1.5 s here): two scheduler passes and a merge, ~6 s on the test cluster.
inline constexpr double kWaveCost = 4.0;

/// Where a case's first solve runs: its shard (1..count) and its wave.
struct ShardPlace {
  int shard = 1, wave = 1;
  bool operator==(const ShardPlace&) const = default;
};

/// The place of each case's first solve, from the plan in plan order: a
/// case stays in its seed's shard and wave (the shard goes on along its
/// chain) while the shard holds at most a share of that wave's work, else it
/// goes to the next wave, on that wave's lightest shard. A wave lasts as
/// long as its busiest shard's work (the plan's estimates) plus `wave_cost`
/// (the scheduler's latency and the merge, in the same units); the share,
/// a shard's part of all the work spread over k waves, is the k (1..16)
/// whose waves end soonest. At run time a first solve waits for its wave:
/// until every case of the waves before it has had its first solve.
std::map<int64_t, ShardPlace> AssignShards(const std::vector<PlannedJob>& plan, int count,
                                           double wave_cost = kWaveCost);

}  // namespace cavopt
