// Symbolic analyses kept across factorization objects on one thread, so
// that the expensive part (AMD, elimination tree, fronts, entry map) is done
// once per sparsity pattern: Ipopt creates a new linear-solver object, and
// so a new analysis, for every OptimizeTNLP (each refinement pass,
// polishing start or guidance re-solve on the same mesh).
//
// Why a thread's cache and no caller-held handle: a hit returns exactly what
// a fresh analysis would (the key is the pattern, the options and the
// zero-diagonal pairs, which the caller recomputes from the new values, and
// the rest of the analysis depends on nothing else), so the cache changes
// timing only, never a result: a solve does not depend on what the thread
// solved before.
#pragma once

#include <string>

#include "kkt/sparse_symmetric.hpp"
#include "kkt/symbolic_analysis.hpp"

namespace cavopt::kkt {

/// How many analyses a thread keeps (least recently used dropped).
inline constexpr int kAnalysisCacheSize = 4;

/// SymbolicAnalysis::Analyze(a, options, pairing, out, why), from this
/// thread's cache when the same pattern (a.col_ptr, a.row_idx), options and
/// pairing were analyzed before (then `*hit` is true). False (with why) as
/// Analyze.
bool CachedAnalysis(const SparseSymmetric& a, const SymbolicOptions& options,
                    const ZeroDiagonalPairing& pairing, SymbolicAnalysis* out, bool* hit,
                    std::string* why);

/// Empties this thread's cache (tests).
void ClearAnalysisCache();

}  // namespace cavopt::kkt
