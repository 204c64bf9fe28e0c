#include "kkt/blas_update.hpp"

#include <Eigen/Core>
#include <algorithm>

extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n,
                       const int* k, const double* alpha, const double* a, const int* lda,
                       const double* b, const int* ldb, const double* beta, double* c,
                       const int* ldc);

namespace cavopt::kkt {

namespace {
// Below this many multiply-adds Eigen's inlined product is faster than a
// BLAS call (the KKT fronts of the CAV at 155 nodes in 22 segments: 512 to
// 8192 within 5 % of each other, 32768 10 % slower). 2048 moved the cold
// nominal (BM_KktColdNominal81Nodes10Segments) to another local optimum,
// J 6.051e-3 instead of MUMPS's 5.875e-3, by rounding alone: Ipopt's path
// on this problem is chaotic in the last bits of its steps.
constexpr double kBlasMinWork = 8192;
// Column panel width of the trapezoidal update.
constexpr int kPanel = 48;
}  // namespace

void GemmMinusAbt(int m, int n, int k, const double* a, int lda, const double* b, int ldb,
                  double* c, int ldc) {
  if (m <= 0 || n <= 0 || k <= 0) return;
  if (static_cast<double>(m) * n * k >= kBlasMinWork) {
    const double minus_one = -1.0, one = 1.0;
    dgemm_("N", "T", &m, &n, &k, &minus_one, a, &lda, b, &ldb, &one, c, &ldc);
    return;
  }
  using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  Block cm(c, m, n, Eigen::OuterStride<>(ldc));
  cm.noalias() -= ConstBlock(a, m, k, Eigen::OuterStride<>(lda)) *
                  ConstBlock(b, n, k, Eigen::OuterStride<>(ldb)).transpose();
}

void GemmMinusAbtLower(int m, int n, int k, const double* a, int lda, const double* b, int ldb,
                       double* c, int ldc) {
  for (int j0 = 0; j0 < n; j0 += kPanel) {
    const int w = std::min(kPanel, n - j0);
    GemmMinusAbt(m - j0, w, k, a + j0, lda, b + j0, ldb, c + j0 + static_cast<long>(j0) * ldc,
                 ldc);
  }
}

}  // namespace cavopt::kkt
