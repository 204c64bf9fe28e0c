#include "cli/blas_kernel.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

// Weak: with another BLAS behind libblas.so.3 these are null.
extern "C" char* openblas_get_corename(void) __attribute__((weak));

namespace cavopt {

const char* BlasKernelName() { return openblas_get_corename ? openblas_get_corename() : ""; }

void PinBlasKernel(char** argv) {
#if defined(__x86_64__)
  if (!openblas_get_corename) return;
  const char* wanted = std::getenv("CAVOPT_BLAS_KERNEL");
  const std::string kernel = wanted && *wanted ? wanted : "Haswell";
  if (kernel == "auto") return;
  // Haswell's kernels need AVX2 and FMA; without them, OpenBLAS's own choice.
  if (kernel == "Haswell" && !(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")))
    return;
  // One BLAS thread from the start, too: UseOneBlasThread sets it only
  // after OpenBLAS has started its own threads, which spin ~0.1 s of a
  // core at every start, and each attempt of a study is a process. A
  // value the user set stays; the workers inherit both.
  const char* now = std::getenv("OPENBLAS_CORETYPE");
  if (now && kernel == now && std::getenv("OPENBLAS_NUM_THREADS")) return;  // loaded so already
  if (setenv("OPENBLAS_CORETYPE", kernel.c_str(), 1) != 0) return;
  if (setenv("OPENBLAS_NUM_THREADS", "1", 0) != 0) return;
  execv("/proc/self/exe", argv);
  std::fprintf(stderr, "cavopt: could not re-execute to pin the BLAS kernel (%s): %s\n",
               kernel.c_str(), std::strerror(errno));
#else
  (void)argv;
#endif
}

}  // namespace cavopt
