#include <algorithm>
#include <limits>

#include "sweep/polish_history.hpp"
#include "sweep/sweep_run.hpp"

namespace cavopt::sweep_run {

// Polishing: the next round's starts, from each neighbour's solution as it
// was at the end of this round, where the case has not started from that
// solution before. False when there is none (a fixed point) or the passes
// are spent.
bool Sweep::NextRound() {
  if (round_ >= 1 + study_.search.polish_passes) return false;
  const int as_of = round_;
  std::map<int64_t, std::optional<int>> version;
  for (int64_t id : order_) version[id] = writer_.SolutionVersion(id, as_of);
  const AttemptIndex attempts = IndexAttempts(reader_);
  std::vector<Task> tasks;
  const int optima_per_neighbour = study_.search.polish_optima;
  for (int64_t id : order_) {
    if (!jobs_.at(id).polishable) continue;
    for (int64_t n : neighbours_[id]) {
      const std::optional<int> v = version[n];
      if (!v) continue;
      for (int a : DistinctOptima(attempts, n, *v, as_of, optima_per_neighbour))
        if (!TriedFrom(attempts, id, n, a)) tasks.push_back({id, as_of + 1, kPolish, n, a, true});
    }
  }
  if (tasks.empty()) return false;
  round_ = as_of + 1;
  for (Task& t : tasks) {
    ++jobs_.at(t.job_id).outstanding;
    queue_.push_back(std::move(t));
  }
  Log("round " + std::to_string(round_) + " (polishing): " + std::to_string(tasks.size()) +
      " start(s) from neighbours' solutions");
  return true;
}

// A sharded run: round 1's starts belong to their case's shard (chains stay
// in one shard), a polishing round's are dealt out in turn.
int Sweep::ShardOf(const Task& t, int index_in_round) const {
  if (t.round == 1) return place_.at(t.job_id).shard;
  return index_in_round % o_.shard_count + 1;
}

// A sharded run (sweep/study_shards.hpp): the next wave's starts, and of
// them this shard's. A round whose starts are all made gives way to the next.
void Sweep::SelectWave() {
  if (queue_.empty()) NextRound();
  s_.wave_starts.assign(size_t(o_.shard_count), 0);
  s_.starts_left = static_cast<int>(queue_.size());
  // The wave of the first solves: the earliest of those still to end.
  int wave = std::numeric_limits<int>::max();
  for (const auto& [id, j] : jobs_)
    if (!j.first.Ended() && place_.count(id)) wave = std::min(wave, place_.at(id).wave);
  std::deque<Task> mine;
  int index = 0;
  for (Task& t : queue_) {
    const int shard = ShardOf(t, index++);
    const bool now = t.round > 1 || place_.at(t.job_id).wave <= wave;
    if (now && Ready(t) && !t.dropped) ++s_.wave_starts[size_t(shard - 1)];
    if (now && shard == o_.shard_index) {
      mine.push_back(std::move(t));
    } else {
      --jobs_.at(t.job_id).outstanding;
    }
  }
  queue_ = std::move(mine);
  if (o_.wave_dry_run) return;
  Log("shard " + std::to_string(o_.shard_index) + "/" + std::to_string(o_.shard_count) + ": " +
      std::to_string(s_.wave_starts[size_t(o_.shard_index - 1)]) + " start(s) ready in round " +
      std::to_string(round_) + ", " + std::to_string(queue_.size()) + " of its own in all");
}

bool Sweep::Ready(Task& t) {
  if (t.seed_chosen) return true;
  JobState& j = jobs_.at(t.job_id);
  SeedContext context;
  context.is_done = [&](int64_t id) {
    const auto it = jobs_.find(id);
    return it != jobs_.end() && it->second.first.Solved();
  };
  context.is_failed = [&](int64_t id) {
    const auto it = jobs_.find(id);
    return it == jobs_.end() || (it->second.first.Ended() && !it->second.first.Solved());
  };
  std::optional<int64_t> seed;
  if (!kinds_.For(j.input.spec).ChooseSeed(j.input.spec, j.history, context, &seed)) return false;
  // From the seed's best round-1 solution: wait until its starts have ended
  // (a case added with it); then it is the same on a resumed run.
  const bool best = j.seeds_from_best && t.round == 1 && seed && jobs_.count(*seed);
  if (best && jobs_.at(*seed).outstanding > 0) return false;
  t.seed = seed;
  t.seed_chosen = true;
  // The planned seed failed, and the job has its cold guess start anyway:
  // the first solve is that start (the same solve need not run twice).
  if (!seed && j.planned_seed && j.first.ExpectsGuess()) t.dropped = true;
  // The solution the seed's first solve found (a plan of a guided mission).
  if (seed && jobs_.count(*seed)) t.seed_attempt = jobs_.at(*seed).first.Solution();
  if (best) t.seed_attempt = writer_.SolutionVersion(*seed, 1);
  return true;
}

// After the last round: each case's polishing verdict, the run's figures.
void Sweep::Conclude() {
  int fixed = 0, improved = 0;
  double largest = 0.0;
  std::map<int64_t, std::optional<int>> version;  // each job's final solution
  for (int64_t id : order_) version[id] = writer_.SolutionVersion(id);
  const AttemptIndex attempts = IndexAttempts(reader_);
  for (int64_t id : order_) {
    const JobState& j = jobs_.at(id);
    if (!j.polishable) {
      writer_.SetOptimumCheck(id, OptimumCheck::kNotPolished);
      continue;
    }
    bool at_fixed_point = true;
    for (int64_t n : neighbours_[id])
      if (const auto v = version.at(n); v && !TriedFrom(attempts, id, n, *v)) at_fixed_point = false;
    writer_.SetOptimumCheck(id, at_fixed_point ? OptimumCheck::kFixedPoint : OptimumCheck::kPassLimit);
    fixed += at_fixed_point;
    // What polishing bought: the best J of the first solves against the final one.
    Statement q = reader_.db().Prepare(
        "SELECT (SELECT min(cost_J) FROM attempt WHERE job_id = ? AND converged = 1 AND"
        "        coalesce(round, 0) <= 1), (SELECT cost_J FROM solution WHERE job_id = ? AND converged = 1)");
    q.Bind(1, id).Bind(2, id);
    if (q.Step() && !q.IsNull(0) && !q.IsNull(1) && q.Double(1) < q.Double(0) * (1 - 1e-9)) {
      ++improved;
      largest = std::max(largest, 1.0 - q.Double(1) / q.Double(0));
    }
  }
  s_.rounds = round_;
  s_.fixed_point_cases = fixed;
  s_.polish_improved = improved;
  s_.polish_largest_gain = largest;
}

}  // namespace cavopt::sweep_run
