#include "kkt/analysis_cache.hpp"

#include <list>

namespace cavopt::kkt {

namespace {

struct Entry {
  std::vector<int> col_ptr, row_idx;
  SymbolicOptions options;
  ZeroDiagonalPairing pairing;
  SymbolicAnalysis analysis;
};

bool SameOptions(const SymbolicOptions& x, const SymbolicOptions& y) {
  return x.ordering == y.ordering && x.amalgamation == y.amalgamation &&
         x.pair_zero_diagonals == y.pair_zero_diagonals &&
         x.zero_diagonal_ratio == y.zero_diagonal_ratio;
}

// Most recently used first.
thread_local std::list<Entry> cache;

}  // namespace

bool CachedAnalysis(const SparseSymmetric& a, const SymbolicOptions& options,
                    const ZeroDiagonalPairing& pairing, SymbolicAnalysis* out, bool* hit,
                    std::string* why) {
  *hit = false;
  for (auto it = cache.begin(); it != cache.end(); ++it)
    if (it->col_ptr == a.col_ptr && it->row_idx == a.row_idx && SameOptions(it->options, options) &&
        it->pairing == pairing) {
      cache.splice(cache.begin(), cache, it);
      *out = cache.front().analysis;
      *hit = true;
      return true;
    }
  if (!SymbolicAnalysis::Analyze(a, options, pairing, out, why)) return false;
  cache.push_front(Entry{a.col_ptr, a.row_idx, options, pairing, *out});
  if (static_cast<int>(cache.size()) > kAnalysisCacheSize) cache.pop_back();
  return true;
}

void ClearAnalysisCache() { cache.clear(); }

}  // namespace cavopt::kkt
