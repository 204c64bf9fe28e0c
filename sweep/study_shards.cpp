#include "sweep/study_shards.hpp"

#include <algorithm>

namespace cavopt {

std::map<int64_t, int> AssignShards(const std::vector<PlannedJob>& plan, int count) {
  std::map<int64_t, int> shard_of;
  if (count < 1) return shard_of;
  std::vector<double> load(size_t(count), 0.0);
  double total = 0.0;
  for (const PlannedJob& j : plan) total += std::max(0.0, j.est_finish - j.est_start);
  const double share = total / count;
  for (const PlannedJob& j : plan) {
    const double cost = std::max(0.0, j.est_finish - j.est_start);
    int shard = 0;
    if (j.seed && shard_of.count(*j.seed) && load[size_t(shard_of[*j.seed] - 1)] + cost <= share * (1 + 1e-9)) {
      shard = shard_of[*j.seed] - 1;
    } else {
      shard = int(std::min_element(load.begin(), load.end()) - load.begin());
    }
    load[size_t(shard)] += cost;
    shard_of[j.job_id] = shard + 1;
  }
  return shard_of;
}

std::map<int64_t, int> FirstSolveWaves(const std::vector<PlannedJob>& plan,
                                       const std::map<int64_t, int>& shard_of) {
  std::map<int64_t, int> wave;
  for (const PlannedJob& j : plan) {  // a seed comes before its dependants in plan order
    int w = 1;
    if (j.seed && wave.count(*j.seed))
      w = wave[*j.seed] + (shard_of.at(*j.seed) != shard_of.at(j.job_id) ? 1 : 0);
    wave[j.job_id] = w;
  }
  return wave;
}

}  // namespace cavopt
