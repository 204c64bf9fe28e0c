// The one BLAS-3 operation of the front kernel, C -= A B^T, by the system
// BLAS (Debian's is OpenBLAS, with run-time chosen AVX2/AVX-512 kernels;
// the build's own Eigen code is compiled for SSE2 only) when the product
// is large enough to repay the call, by Eigen otherwise.
#pragma once

namespace cavopt::kkt {

/// C (m x n, leading dimension ldc) -= A (m x k, lda) B^T (B: n x k, ldb);
/// all column-major. Entries are computed in a fixed order for given sizes
/// (deterministic).
void GemmMinusAbt(int m, int n, int k, const double* a, int lda, const double* b, int ldb,
                  double* c, int ldc);

/// The lower trapezoid of C (m x n, m >= n: rows i >= j of column j) -= A
/// B^T, by column panels of GemmMinusAbt (each panel also updates the upper
/// part of its diagonal block: storage the caller ignores).
void GemmMinusAbtLower(int m, int n, int k, const double* a, int lda, const double* b, int ldb,
                       double* c, int ldc);

}  // namespace cavopt::kkt
