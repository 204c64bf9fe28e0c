#include "kkt/subtree_partition.hpp"

#include <algorithm>

namespace cavopt::kkt {

double SubtreePartition::PredictedSpeedup() const {
  const double t = largest_thread_flops + top_flops;
  return t > 0 ? total_flops / t : 1.0;
}

namespace {

// The largest load of `threads` bins when `roots` are dealt largest first,
// each to the least loaded bin; `roots` comes back in that order (ties: the
// lower front first: deterministic).
double Deal(std::vector<int>* roots, const std::vector<double>& load, int threads) {
  std::sort(roots->begin(), roots->end(), [&](int a, int b) {
    return load[a] != load[b] ? load[a] > load[b] : a < b;
  });
  std::vector<double> sum(threads, 0.0);
  for (int r : *roots) *std::min_element(sum.begin(), sum.end()) += load[r];
  return *std::max_element(sum.begin(), sum.end());
}

}  // namespace

SubtreePartition PartitionSubtrees(const SymbolicAnalysis& s, int threads, double min_gain) {
  const int nf = s.NumFronts();
  SubtreePartition p;
  threads = std::max(1, threads);
  std::vector<double> own(nf), load(nf);
  p.subtree_size.assign(nf, 1);
  for (int f = 0; f < nf; ++f) {  // children precede parents
    own[f] = FrontFlops(s.Columns(f) + s.StructSize(f), s.Columns(f));
    load[f] = own[f];
    for (int c = s.child_ptr[f]; c < s.child_ptr[f + 1]; ++c) {
      load[f] += load[s.children[c]];
      p.subtree_size[f] += p.subtree_size[s.children[c]];
    }
    p.total_flops += own[f];
  }
  // Candidates: subtree roots; `top`: the flops of the fronts taken out of them.
  std::vector<int> candidates, best_roots;
  for (int f = 0; f < nf; ++f)
    if (s.parent[f] == -1) candidates.push_back(f);
  double top = 0;
  double best = p.total_flops, best_largest = 0, best_top_flops = p.total_flops;
  if (threads > 1) {
    for (int step = 0; step < nf && !candidates.empty(); ++step) {
      const double largest = Deal(&candidates, load, threads);
      if (largest + top < best) {
        best = largest + top;
        best_roots = candidates;
        best_largest = largest;
        best_top_flops = top;
      }
      // Expand the heaviest candidate (first after Deal): it goes to the
      // top, its children in.
      const int h = candidates.front();
      candidates.erase(candidates.begin());
      top += own[h];
      for (int c = s.child_ptr[h]; c < s.child_ptr[h + 1]; ++c) candidates.push_back(s.children[c]);
      if (top >= best) break;  // the top alone is slower than the best split
    }
  }
  p.threads = threads;
  if (threads == 1 || best > (1.0 - min_gain) * p.total_flops) {  // sequential
    for (int f = 0; f < nf; ++f) p.top.push_back(f);
    p.top_flops = p.total_flops;
    return p;
  }
  p.roots = best_roots;
  std::vector<char> in_subtree(nf, 0);
  for (int r : p.roots)
    for (int f = r - p.subtree_size[r] + 1; f <= r; ++f) in_subtree[f] = 1;
  for (int f = 0; f < nf; ++f)
    if (!in_subtree[f]) p.top.push_back(f);
  p.largest_thread_flops = best_largest;
  p.top_flops = best_top_flops;
  return p;
}

}  // namespace cavopt::kkt
