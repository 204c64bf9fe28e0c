// The BLAS-1 loops of the front kernel's pivot steps (rank-1 and rank-2
// column updates, column maxima), compiled twice: for x86-64-v3 (AVX2,
// FMA) and for the baseline, the CPU choosing at load time (GCC's
// target_clones). The build compiles everything else for SSE2 only, and
// these loops are most of the time spent on the small fronts of a
// segmented mesh. Each result is a fixed function of the inputs on a
// given CPU (deterministic), though the two clones may round differently.
#pragma once

namespace cavopt::kkt {

/// y[i] -= s * x[i], i < n.
void AxpyMinus(int n, double s, const double* x, double* y);
/// y[i] -= s1 * x1[i] + s2 * x2[i], i < n.
void Axpy2Minus(int n, double s1, const double* x1, double s2, const double* x2, double* y);
/// x[i] *= s, i < n.
void Scale(int n, double s, double* x);
/// max |x[i]|, i < n (0 for n <= 0).
double AbsMax(int n, const double* x);

}  // namespace cavopt::kkt
