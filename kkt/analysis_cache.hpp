// Symbolic analyses kept across factorization objects, so that the expensive
// part (AMD, elimination tree, fronts, entry map) is done once per sparsity
// pattern: Ipopt creates a new linear-solver object, and so a new analysis,
// for every OptimizeTNLP (each refinement pass, polishing start or guidance
// re-solve on the same mesh).
//
// The cache is an object its owner passes down (IpoptSolver::Options
// holds one per case solve or flight): no state outlives it. A hit returns
// exactly what a fresh analysis would (the key is the pattern, the options
// and the zero-diagonal pairs, which the caller recomputes from the new
// values, and the rest of the analysis depends on nothing else), so a cache
// changes timing only, never a result. Thread-safe: a mutex guards it.
#pragma once

#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "kkt/sparse_symmetric.hpp"
#include "kkt/symbolic_analysis.hpp"

namespace cavopt::kkt {

/// How many analyses a cache keeps by default (least recently used dropped).
inline constexpr int kAnalysisCacheSize = 4;

/// Whether a cache hit needs the zero-diagonal pairs the new values choose
/// (exact: a hit is what a fresh analysis gives), or keeps a cached
/// analysis's pairs while they still hold for the new values
/// (SymbolicAnalysis::PairsStillHold). The pairs follow the largest
/// entries, which move from matrix to matrix, so with exact pairs the
/// guidance re-solves of one mesh missed every time (each of the 78 of an
/// unperturbed flight on 10 segments analyzed afresh, issue 35).
enum class PairReuse { kExact, kWhileTheyHold };

class AnalysisCache {
 public:
  explicit AnalysisCache(int capacity = kAnalysisCacheSize, PairReuse reuse = PairReuse::kExact)
      : capacity_(capacity), reuse_(reuse) {}
  AnalysisCache(const AnalysisCache&) = delete;
  AnalysisCache& operator=(const AnalysisCache&) = delete;

  /// SymbolicAnalysis::Analyze(a, options, pairing, out, why), from the
  /// cache when the same pattern (a.col_ptr, a.row_idx), options and pairing
  /// were analyzed before (then `*hit` is true). False (with why) as Analyze.
  bool Analyze(const SparseSymmetric& a, const SymbolicOptions& options,
               const ZeroDiagonalPairing& pairing, SymbolicAnalysis* out, bool* hit,
               std::string* why);
  int Size() const;
  PairReuse Reuse() const { return reuse_; }
  /// The pairs of the most recently used analysis of this pattern and these
  /// options, if the cache keeps one.
  std::optional<ZeroDiagonalPairing> Pairs(const SparseSymmetric& a,
                                           const SymbolicOptions& options) const;

 private:
  struct Entry {
    std::vector<int> col_ptr, row_idx;
    SymbolicOptions options;
    ZeroDiagonalPairing pairing;
    SymbolicAnalysis analysis;
  };
  const int capacity_;
  const PairReuse reuse_;
  mutable std::mutex mutex_;
  std::list<Entry> entries_;  // most recently used first
};

}  // namespace cavopt::kkt
