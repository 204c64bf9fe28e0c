#include "kkt/analysis_cache.hpp"

namespace cavopt::kkt {

namespace {
bool SameOptions(const SymbolicOptions& x, const SymbolicOptions& y) {
  return x.ordering == y.ordering && x.amalgamation == y.amalgamation &&
         x.pair_zero_diagonals == y.pair_zero_diagonals &&
         x.zero_diagonal_ratio == y.zero_diagonal_ratio;
}
}  // namespace

bool AnalysisCache::Analyze(const SparseSymmetric& a, const SymbolicOptions& options,
                            const ZeroDiagonalPairing& pairing, SymbolicAnalysis* out, bool* hit,
                            std::string* why) {
  *hit = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->col_ptr == a.col_ptr && it->row_idx == a.row_idx &&
          SameOptions(it->options, options) && it->pairing == pairing) {
        entries_.splice(entries_.begin(), entries_, it);
        *out = entries_.front().analysis;
        *hit = true;
        return true;
      }
  }
  // Analyzed outside the lock: another thread's lookups need not wait.
  if (!SymbolicAnalysis::Analyze(a, options, pairing, out, why)) return false;
  const std::lock_guard<std::mutex> lock(mutex_);
  entries_.push_front(Entry{a.col_ptr, a.row_idx, options, pairing, *out});
  if (static_cast<int>(entries_.size()) > capacity_) entries_.pop_back();
  return true;
}

std::optional<ZeroDiagonalPairing> AnalysisCache::Pairs(const SparseSymmetric& a,
                                                        const SymbolicOptions& options) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const Entry& e : entries_)
    if (e.col_ptr == a.col_ptr && e.row_idx == a.row_idx && SameOptions(e.options, options))
      return e.pairing;
  return std::nullopt;
}

int AnalysisCache::Size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(entries_.size());
}

}  // namespace cavopt::kkt
