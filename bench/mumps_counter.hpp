// What MUMPS does inside one benchmarked solve: the benchmark program wraps
// MUMPS's C entry point (dmumps_c), which Ipopt calls through the dynamic
// linker, and counts the analyses, factorizations and solves it forwards,
// with their wall time. Measurement only: every call is passed on unchanged.
// The counts are the one process-wide state of the benchmark program, as
// the interposed entry point has nowhere else to keep them; read them from
// one thread.
#pragma once

namespace cavopt {

struct MumpsCounts {
  int analyses = 0, factorizations = 0, failed_factorizations = 0, solves = 0;
  double analysis_seconds = 0, factorization_seconds = 0, solve_seconds = 0;
  int largest_front = 0;  // INFOG(5) of the factorizations
};

/// The counts since the last reset; false if MUMPS was not reached through
/// the wrapper (then they stay zero).
bool ReadMumpsCounts(MumpsCounts* out);
void ResetMumpsCounts();

}  // namespace cavopt
