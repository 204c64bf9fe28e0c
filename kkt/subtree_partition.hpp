// Which fronts of a multifrontal factorization can be factorized at the same
// time: disjoint subtrees of the assembly tree share no front and no
// contribution block, so each thread eliminates its own subtrees, and the
// fronts above them (the "top": on a segmented mesh, the chain of
// separators between segments and the root with the final-time border)
// follow on one thread once every subtree is done.
//
// The split is proportional mapping in its simplest form: start from the
// roots, deal the subtrees to the threads largest first (each to the least
// loaded, as threads taking the next subtree when free do), and while the
// heaviest subtree holds back the estimate max(thread load) + top load,
// replace it by its children (it moves to the top). Loads are the analysis's predicted flops (delays unknown). Every
// front's arithmetic is the same on any thread, in the same order, so a
// factorization's result does not depend on the number of threads.
#pragma once

#include <vector>

#include "kkt/symbolic_analysis.hpp"

namespace cavopt::kkt {

struct SubtreePartition {
  int threads = 1;
  /// The roots of the subtrees eliminated in parallel, heaviest first: each
  /// thread takes the next one left when it is free (so the split adapts to
  /// the delays, which the analysis cannot predict). The fronts of the
  /// subtree of root r are [r - subtree_size[r] + 1, r] (a subtree is
  /// contiguous in postorder).
  std::vector<int> roots;
  /// The fronts in no subtree, in postorder: eliminated after the subtrees.
  std::vector<int> top;
  /// Number of fronts in the subtree of each front (itself included).
  std::vector<int> subtree_size;
  /// Predicted flops: the most loaded thread's (dealt largest first, as the
  /// threads take them), the top's, and the total.
  double largest_thread_flops = 0, top_flops = 0, total_flops = 0;

  /// Predicted speed-up over one thread (flops only): total / (largest + top).
  double PredictedSpeedup() const;
};

/// The split of `s`'s fronts over `threads` (>= 1) threads. With one thread,
/// or when no split is predicted to gain `min_gain` (a fraction of the
/// sequential flops) the whole tree is the top (no roots): a sequential
/// factorization.
SubtreePartition PartitionSubtrees(const SymbolicAnalysis& s, int threads, double min_gain = 0.1);

}  // namespace cavopt::kkt
