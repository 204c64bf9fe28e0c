#include "sweep/study_shards.hpp"

#include <algorithm>

namespace cavopt {

namespace {

struct Assignment {
  std::map<int64_t, ShardPlace> place;
  double length = 0;  // the waves' busiest shards plus a wave_cost each
};

// Chains stay in their seed's shard and wave while the shard holds at most
// `target` of that wave; past that a case goes to the next wave's lightest shard.
Assignment Assign(const std::vector<PlannedJob>& plan, int count, double target, double wave_cost) {
  Assignment a;
  std::vector<std::vector<double>> load;  // [wave - 1][shard - 1]: estimated work
  auto wave = [&](int w) -> std::vector<double>& {
    while (static_cast<int>(load.size()) < w) load.emplace_back(size_t(count), 0.0);
    return load[size_t(w - 1)];
  };
  auto lightest = [&](int w, int except) {
    int best = -1;
    for (int i = 1; i <= count; ++i)
      if (i != except && (best < 0 || wave(w)[size_t(i - 1)] < wave(w)[size_t(best - 1)])) best = i;
    return best;
  };
  for (const PlannedJob& j : plan) {
    const double cost = std::max(0.0, j.est_finish - j.est_start);
    int w = 1, shard = 0;
    if (!j.seed || !a.place.count(*j.seed)) {
      shard = lightest(1, 0);
    } else {
      w = a.place.at(*j.seed).wave;
      shard = a.place.at(*j.seed).shard;
      if (wave(w)[size_t(shard - 1)] + cost > target * (1 + 1e-9)) {
        w = w + 1;
        shard = lightest(w, 0);
      }
    }
    wave(w)[size_t(shard - 1)] += cost;
    a.place[j.job_id] = {shard, w};
  }
  for (const auto& l : load) a.length += *std::max_element(l.begin(), l.end()) + wave_cost;
  return a;
}

}  // namespace

std::map<int64_t, ShardPlace> AssignShards(const std::vector<PlannedJob>& plan, int count, double wave_cost) {
  if (count < 1) return {};
  double total = 0.0;
  for (const PlannedJob& j : plan) total += std::max(0.0, j.est_finish - j.est_start);
  // A shard's share of a wave: all its work in one wave (k = 1), or split
  // over k waves; the k whose waves end soonest.
  Assignment best;
  for (int k = 1; k <= 16; ++k) {
    Assignment a = Assign(plan, count, total / count / k, wave_cost);
    if (k == 1 || a.length < best.length - 1e-9) best = std::move(a);
  }
  return best.place;
}

}  // namespace cavopt
