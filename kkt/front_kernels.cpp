#include "kkt/front_kernels.hpp"

#include <cmath>
#include <cstring>

namespace cavopt::kkt {

#define CAVOPT_KKT_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))

CAVOPT_KKT_CLONES void AxpyMinus(int n, double s, const double* x, double* y) {
  for (int i = 0; i < n; ++i) y[i] -= s * x[i];
}

CAVOPT_KKT_CLONES void Axpy2Minus(int n, double s1, const double* x1, double s2,
                                  const double* x2, double* y) {
  for (int i = 0; i < n; ++i) y[i] -= s1 * x1[i] + s2 * x2[i];
}

CAVOPT_KKT_CLONES void Scale(int n, double s, double* x) {
  for (int i = 0; i < n; ++i) x[i] *= s;
}

CAVOPT_KKT_CLONES double AbsMax(int n, const double* x) {
  // Four lanes of GCC vector extensions and plain comparisons (fmax is a
  // libm call, and a scalar max reduction does not vectorize); the maximum
  // does not depend on the order.
  typedef double V4 __attribute__((vector_size(32)));
  V4 acc = {0, 0, 0, 0};
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    V4 v;
    std::memcpy(&v, x + i, sizeof v);
    v = v < 0 ? -v : v;
    acc = v > acc ? v : acc;
  }
  double m = 0;
  for (int l = 0; l < 4; ++l) m = acc[l] > m ? acc[l] : m;
  for (; i < n; ++i) {
    const double v = std::fabs(x[i]);
    m = v > m ? v : m;
  }
  return m;
}

#undef CAVOPT_KKT_CLONES

}  // namespace cavopt::kkt
