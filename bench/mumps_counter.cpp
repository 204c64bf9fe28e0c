#include "bench/mumps_counter.hpp"

#include <dlfcn.h>
#include <dmumps_c.h>

#include <algorithm>
#include <chrono>

namespace cavopt {
namespace {
MumpsCounts& Counts() {
  static MumpsCounts counts;
  return counts;
}
bool& Reached() {
  static bool reached = false;
  return reached;
}
}  // namespace

bool ReadMumpsCounts(MumpsCounts* out) {
  *out = Counts();
  return Reached();
}
void ResetMumpsCounts() { Counts() = MumpsCounts{}; }

}  // namespace cavopt

// The wrapper: found before libdmumps_seq's own definition because the
// executable comes first in the lookup order; the real one is the next.
extern "C" void dmumps_c(DMUMPS_STRUC_C* id) {
  using Entry = void (*)(DMUMPS_STRUC_C*);
  static const Entry real = reinterpret_cast<Entry>(dlsym(RTLD_NEXT, "dmumps_c"));
  cavopt::Reached() = true;
  const int job = id->job;
  const auto t0 = std::chrono::steady_clock::now();
  real(id);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cavopt::MumpsCounts& c = cavopt::Counts();
  if (job == 1) {
    ++c.analyses;
    c.analysis_seconds += s;
  } else if (job == 2) {
    ++c.factorizations;
    c.factorization_seconds += s;
    if (id->infog[0] < 0) ++c.failed_factorizations;
    c.largest_front = std::max(c.largest_front, id->infog[4]);
  } else if (job == 3) {
    ++c.solves;
    c.solve_seconds += s;
  }
}
