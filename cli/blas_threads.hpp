// One BLAS thread per process. OpenBLAS's pthread build spins its threads
// between calls; with two solver processes on two cores (the sweep's default)
// that only steals time, and for a single N = 100 solve it measured no faster.
// Weak symbol: if the BLAS behind libblas.so.3 is not OpenBLAS, nothing happens.
#pragma once

extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace cavopt {
inline void UseOneBlasThread() {
  if (openblas_set_num_threads) openblas_set_num_threads(1);
}
}  // namespace cavopt
